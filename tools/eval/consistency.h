#pragma once
// Filter consistency: the normalized estimation error squared (NEES) of the position and of
// the orientation per frame, against the two-sided chi-square bounds of a single frame.
//   position:    e = p_true - p_est,        NEES = e^T P_p^-1 e        (3 dof)
//   orientation: dθ = log(q_true ⊗ q_est^-1) (the rotation-vector error in W, as the
//                covariance in pose_covariance.csv is defined),  NEES = dθ^T P_θ^-1 dθ.
// A consistent filter's NEES follows chi-square(3): mean 3, and the fraction of frames inside
// the 95% bounds near 0.95. Consecutive frames are correlated, so the fraction is a guide,
// not a test at 95%.

#include <Eigen/Core>
#include <vector>

#include "core/alignment.h"
#include "core/time.h"
#include "core/trajectory.h"
#include "tools/common/run_folder.h"
#include "core/chi_square.h"
#include "tools/eval/statistics.h"

namespace mimic::tools::eval {

struct ConsistencyOptions {
  // Probability mass inside the per-frame bounds.
  double confidence = 0.95;
  // Largest time between a covariance row and the ground-truth pose it is compared with.
  core::Timestamp_ns max_ground_truth_difference_ns = 10'000'000;
  // Largest time between a covariance row and the estimated pose of the same frame (the run
  // writes both with the frame's stamp, so they agree to the nanosecond).
  core::Timestamp_ns max_estimate_difference_ns = 1'000;
};

struct NeesSample {
  core::Timestamp_ns t_ns = 0;
  double position = 0.0;
  double orientation = 0.0;
};

struct ConsistencyResult {
  std::vector<NeesSample> samples;
  core::ChiSquareInterval bounds;  // per frame, 3 dof
  ErrorStatistics position;     // of the NEES values
  ErrorStatistics orientation;
  double position_fraction_inside = 0.0;
  double orientation_fraction_inside = 0.0;
  std::size_t rows = 0;              // covariance rows in the run
  std::size_t skipped_unmatched = 0;  // no estimate or ground truth within tolerance
  std::size_t skipped_singular = 0;   // covariance not positive definite
};

// e^T P^-1 e; NaN when P is not positive definite.
double Nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& P);

// The rotation-vector error in W: log(q_true ⊗ q_est^-1).
Eigen::Vector3d OrientationError_W(const Eigen::Quaterniond& q_true, const Eigen::Quaterniond& q_est);

// `estimate` is the whole run trajectory in its own frame; `S_RE` the alignment onto the
// reference (identity for "none"), applied to the poses and covariances (P' = s^2 R P R^T,
// P_θ' = R P_θ R^T). Note that an alignment fitted to the same ground truth makes the NEES
// optimistic.
ConsistencyResult ComputeConsistency(const core::Trajectory& reference,
                                     const core::Trajectory& estimate,
                                     const std::vector<PoseCovariance>& covariances,
                                     const core::Similarity3& S_RE,
                                     const ConsistencyOptions& options);

}  // namespace mimic::tools::eval
