#pragma once
// What the filter side hands the smoother for one keyframe (SmootherFeed builds it from the
// estimator's frame results and sensor samples; mimic_refine from a run folder and its
// dataset): the filter's estimate at that frame (initial values, and what the consistency
// monitor checks), the tracked patches, the orientation measurement, the accelerometer since
// the previous keyframe, and the filter's innovations since then.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "backend/frame_result.h"
#include "backend/smoother/accel_preintegration.h"
#include "backend/smoother/gyro_preintegration.h"
#include "core/time.h"

namespace mimic::backend::smoother {

struct FeatureObservation {
  int feature_id = 0;
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();  // the matched (measured) image position
};

// The filter's estimate of a point feature at the keyframe.
struct PointEstimate {
  int id = 0;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_p_W_m2 = Eigen::Matrix3d::Zero();
  bool known = false;  // held fixed (it defines W)
};

// The filter's estimate of the interface at the keyframe.
struct FilterEstimate {
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_W_mps2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_p_W_m2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d P_theta_W_rad2 = Eigen::Matrix3d::Zero();  // q_true = q(dθ^W) ⊗ q_est
  Eigen::Matrix3d P_p_theta_W = Eigen::Matrix3d::Zero();     // E[dp dθᵀ] (FrameResult's)
};

struct KeyframeInput {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  FilterEstimate filter;
  std::vector<PointEstimate> points;  // the filter's map at this frame
  std::vector<FeatureObservation> observations;
  // ẑ_WI = q̂^WO ⊗ q^OS ⊗ q^IS* at t_ns (none when the orientation sensor is off).
  std::optional<Eigen::Quaterniond> z_q_WI;
  // s^W samples covering (previous keyframe, t_ns]: the last one at or before the previous
  // keyframe first, so the integral can interpolate at both ends. Empty without accelerometer.
  std::vector<WorldAccelSample> accel;
  // The gyroscope's samples over the same span, the same way. Empty without gyroscope.
  std::vector<RateSample> gyro;
  // The filter's NIS per stream since the previous keyframe.
  InnovationTally innovations;
};

}  // namespace mimic::backend::smoother
