#pragma once
// Runs backend::Estimator over a whole dataset and compares each camera frame's pose with the
// dataset's ground truth: the loop the estimator's accuracy tests share.

#include <algorithm>
#include <limits>

#include <Eigen/Cholesky>
#include <memory>
#include <vector>

#include "backend/estimator.h"
#include "core/camera.h"
#include "core/dataset.h"
#include "core/rotation.h"
#include "core/sensor_stream.h"
#include "core/trajectory.h"

namespace mimic::test {

struct FrameError {
  core::Timestamp_ns t_ns = 0;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int features_measured = 0;
  bool known_measured = false;  // some known feature measured in this frame
  bool healthy = true;
  // e^T P^-1 e of the position and of the orientation (rotation vector dθ^W with
  // q_true = q(dθ) ⊗ q_est); NaN where P is not positive definite (the exact start).
  double position_nees = 0.0;
  double orientation_nees = 0.0;
};

// eᵀ P⁻¹ e, or NaN when P is not positive definite.
inline double Nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return e.dot(llt.solve(e));
}

struct EstimatorRun {
  std::vector<FrameError> frames;
  int rejected_updates = 0;
  int map_points = 0;
  core::Trajectory trajectory;                  // the pose of I in W per camera frame
  std::vector<backend::MapPointReport> map;    // the map at the end

  // The largest errors over the frames with t in [from_ns, to_ns].
  double MaxPositionError_m(core::Timestamp_ns from_ns, core::Timestamp_ns to_ns) const {
    double e = 0.0;
    for (const FrameError& f : frames) {
      if (f.t_ns >= from_ns && f.t_ns <= to_ns) e = std::max(e, f.position_error_m);
    }
    return e;
  }
  double MaxOrientationError_rad(core::Timestamp_ns from_ns, core::Timestamp_ns to_ns) const {
    double e = 0.0;
    for (const FrameError& f : frames) {
      if (f.t_ns >= from_ns && f.t_ns <= to_ns) e = std::max(e, f.orientation_error_rad);
    }
    return e;
  }
};

// The ground-truth pose at t_ns, interpolated between its neighbours (core::InterpolatePose):
// ground truth is at 200 Hz and frames at 30 Hz, and at the shake's 9 rad/s the nearest
// sample, up to 2.5 ms away, is already 1.3 degrees off. Outside its span, the nearest end.
inline core::StampedPose GroundTruthAt(const core::Trajectory& truth, core::Timestamp_ns t_ns) {
  if (const auto pose = core::InterpolatePose(truth, t_ns)) return *pose;
  return t_ns < truth.front().t_ns ? truth.front() : truth.back();
}
inline core::StampedPose GroundTruthAt(const core::Dataset& dataset, core::Timestamp_ns t_ns) {
  return GroundTruthAt(core::PosesOf(dataset.ground_truth), t_ns);
}

// The dataset needs ground truth and, when the filter uses them, orient0 and imu0.
inline EstimatorRun RunEstimator(const core::Dataset& dataset, const backend::FilterOptions& filter,
                                 const frontend::FrontendOptions& frontend) {
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(dataset.camera);
  backend::Estimator estimator(filter, frontend, *camera, filter.q_IS);
  core::SensorStream stream = core::SensorStream::FromDataset(dataset);
  const core::Trajectory ground_truth = core::PosesOf(dataset.ground_truth);
  EstimatorRun run;
  core::SensorSample sample;
  while (stream.Next(&sample)) {
    const auto result = estimator.AddSample(sample);
    if (!result) continue;
    const core::StampedPose truth = GroundTruthAt(ground_truth, result->t_ns);
    FrameError f;
    f.t_ns = result->t_ns;
    f.position_error_m = (result->p_WI_m - truth.p_RB).norm();
    f.orientation_error_rad = result->q_WI.angularDistance(truth.q_RB);
    f.features_measured = result->features_measured;
    f.known_measured = std::any_of(
        result->features.begin(), result->features.end(), [](const backend::FeatureReport& r) {
          return r.known && r.status == backend::FeatureTrackStatus::kMeasured;
        });
    f.healthy = result->health.ok();
    f.position_nees = Nees(truth.p_RB - result->p_WI_m, result->P_p_W_m2);
    f.orientation_nees = Nees(core::RotationVectorFromQuat(truth.q_RB * result->q_WI.conjugate()),
                              result->P_theta_W_rad2);
    run.frames.push_back(f);
    core::StampedPose pose;
    pose.t_ns = result->t_ns;
    pose.p_RB = result->p_WI_m;
    pose.q_RB = result->q_WI;
    run.trajectory.push_back(pose);
  }
  run.rejected_updates = estimator.rejected_updates();
  run.map = estimator.MapPoints();
  run.map_points = static_cast<int>(run.map.size());
  return run;
}

}  // namespace mimic::test
