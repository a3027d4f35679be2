#pragma once
// The smoother's factor graph on a ceres::Problem: keyframes (p_WI, q_WI, and with the
// accelerometer v_W, b_W), point features, the alignment correction δθ of R^WO, the camera's
// focal scale s (with the calibration's prior in the start prior, so that a wrong focal
// length shows as s away from 1: ConsistencyMonitor's calibration test), and the
// residuals of residuals.h between them, plus one LinearPriorCost (the first keyframe's start
// prior, later what marginalized keyframes left). The sliding window adds keyframes and
// marginalizes the oldest; mimic_refine adds every keyframe of a run and solves once.
//
// A point enters the problem once options.min_observations keyframes have matched it (fewer
// leave its depth unobserved); its earlier observations wait until then. It enters with a prior:
// the filter's estimate and covariance at its first keyframe in the window (AddPointPrior). Known features are
// constant blocks. Observations whose point is not in front of the camera at the current
// values are skipped (logged at VLOG 1): a reprojection must be evaluable at the start.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "backend/smoother/keyframe_input.h"
#include "backend/smoother/linear_prior.h"
#include "backend/smoother/rotation_manifold.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"

namespace mimic::backend::smoother {

struct KeyframeEstimate {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_W_mps2 = Eigen::Vector3d::Zero();
};

// Σ of squared whitened residuals (without the robust loss) and their count, per kind: χ²
// with about `residuals` degrees of freedom when the models and noises are right.
struct ResidualStatistics {
  double reprojection_chi2 = 0.0;
  int reprojection_residuals = 0;
  double orientation_chi2 = 0.0;
  int orientation_residuals = 0;
  double accel_chi2 = 0.0;
  int accel_residuals = 0;
  double gyro_chi2 = 0.0;
  int gyro_residuals = 0;
};

// What the problem says of one point after a solve (SmootherGraph::DiagnosePoints): how well
// its observations agree with it and how well they fix it.
struct PointDiagnostics {
  int id = 0;
  int observations = 0;  // its reprojection residuals
  // Over its reprojection residuals, whitened (in σ_px), without the robust loss: the RMS of
  // the residual components, and the largest residual norm.
  double rms_residual_sigma = 0.0;
  double max_residual_sigma = 0.0;
  double parallax_rad = 0.0;  // the widest angle between two observing keyframes' rays
  // Its marginal covariance in W given everything in the problem (poses, the other points,
  // the priors), linearized at the current values. Where the problem is rank-deficient (no
  // marginal exists), its covariance given the current poses instead (covariance_conditional:
  // smaller than the marginal, so a bound it exceeds the marginal exceeds too); nullopt when
  // even that is singular, or not asked for.
  std::optional<Eigen::Matrix3d> covariance_W_m2;
  bool covariance_conditional = false;
};

// How many residual blocks of each measurement kind the problem holds.
struct ResidualCounts {
  int reprojection = 0;
  int orientation = 0;
  int accel = 0;
  int gyro = 0;
};

class SmootherGraph {
 public:
  // `camera` must outlive the graph.
  SmootherGraph(const SmootherOptions& options, const core::CameraModel& camera);
  ~SmootherGraph();
  SmootherGraph(const SmootherGraph&) = delete;
  SmootherGraph& operator=(const SmootherGraph&) = delete;

  // Keyframes must come in time order.
  void AddKeyframe(const KeyframeInput& input);
  ceres::Solver::Summary Solve(const SolverOptions& solver,
                               ceres::IterationCallback* progress = nullptr);
  // Marginalizes the oldest keyframe, and the points no other residual constrains, into the
  // prior. Needs at least two keyframes.
  void MarginalizeOldest();

  int num_keyframes() const { return static_cast<int>(keyframes_.size()); }
  KeyframeEstimate Keyframe(int index) const;  // 0 = oldest
  std::vector<KeyframeEstimate> Keyframes() const;
  // The points in the problem (known ones included), id -> p_W.
  std::map<int, Eigen::Vector3d> Points() const;
  // The keyframes that see each point in the problem (its reprojection residuals).
  int ObservationCount(int point_id) const;
  Eigen::Vector3d alignment_rad() const;
  // The estimated scale s of the camera's focal lengths against the calibration's, f = s f̂
  // (1 while no image constrains it, and always 1 with smoother.sigma_focal_scale = 0).
  double focal_scale() const { return focal_scale_; }
  // The variance of s given everything the graph holds (the window, the prior of what left it,
  // the calibration's prior), linearized at the current values; nullopt when s is held, before
  // the first keyframe, or when the covariance cannot be computed (a rank-deficient problem:
  // Ceres logs it itself).
  std::optional<double> FocalScaleVariance();
  // The widest angle between two observing keyframes' rays to the point at the current values
  // [rad] (0 for a point seen once, or not in the problem): below a few degrees its depth is
  // not observed, and a solve moves it along the ray by the noise alone.
  double PointParallax(int point_id) const;
  // Every non-known point in the problem, in id order: its residuals, parallax and, with
  // `with_covariance`, marginal covariance (one ceres::Covariance computation for all; the
  // conditional ones when the problem is rank-deficient).
  std::vector<PointDiagnostics> DiagnosePoints(bool with_covariance);
  // Takes a non-known point out of the problem for good, with its residuals and prior (and
  // any observation added later): it no longer constrains the poses, and Points() no longer
  // holds it.
  void RemovePoint(int point_id);
  ResidualStatistics Statistics();
  ResidualCounts CountResiduals() const;
  int num_residual_blocks() const { return problem_.NumResidualBlocks(); }
  // The built problem and what each of its residual blocks is ("reprojection", "orientation",
  // "accelerometer", "gyroscope", "linear prior": the start prior or what marginalization left,
  // "point prior"), for checks over every residual (tests/problem_jacobian_check.h).
  const ceres::Problem& problem() const { return problem_; }
  const char* ResidualKindName(ceres::ResidualBlockId id) const;

 private:
  struct KeyframeNode;
  struct PointNode;
  enum class ResidualKind { kReprojection, kOrientation, kAccel, kGyro, kPrior, kPointPrior };

  void AddStartPrior(const KeyframeInput& input, KeyframeNode* node);
  void AddPoints(const KeyframeInput& input);
  void AddObservation(KeyframeNode* node, const FeatureObservation& observation);
  bool AddReprojection(KeyframeNode* node, PointNode* point, const Eigen::Vector2d& uv_px);
  void AddPointPrior(PointNode* point);
  void AddResidual(ResidualKind kind, ceres::CostFunction* cost, ceres::LossFunction* loss,
                   const std::vector<double*>& blocks);
  void SetPrior(std::unique_ptr<LinearPriorCost> prior);
  std::vector<ceres::ResidualBlockId> ReprojectionsOf(const PointNode& point) const;
  std::optional<Eigen::Matrix3d> ConditionalPointCovariance(const PointNode& point) const;

  SmootherOptions options_;
  const core::CameraModel& camera_;
  // The problem does not own its manifolds (they are members, declared before it so they
  // outlive it): the keyframes' rotations and the alignment's yaw-only subset.
  WorldRotationManifold rotation_manifold_;
  ceres::SubsetManifold yaw_only_manifold_;
  ceres::Problem problem_;
  std::deque<std::unique_ptr<KeyframeNode>> keyframes_;
  std::map<int, std::unique_ptr<PointNode>> points_;
  double alignment_rad_[3] = {0.0, 0.0, 0.0};
  double focal_scale_ = 1.0;
  bool alignment_in_problem_ = false;
  std::unordered_map<ceres::ResidualBlockId, ResidualKind> kinds_;
  ceres::ResidualBlockId prior_id_ = nullptr;
};

}  // namespace mimic::backend::smoother
