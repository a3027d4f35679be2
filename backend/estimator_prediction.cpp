// Estimator::PredictPose: the pose ahead of the filter's state, for commanding the robot with
// the pose at the moment the command is sent (docs/teleop.md, "Command at send time").
//
// The prediction runs on a copy of the interface block (and of the orientation sensor's
// alignment δθ, when the state has one) with its covariance: the orientation and inertial
// measurements involve nothing else, so the interface's marginal is updated by them as the
// whole state would be, up to the interface–alignment cross-covariance, which the copy drops
// (δθ enters as independent with its own covariance). The map is not needed and not copied,
// which keeps this O(19²) per sample instead of O(n²) of the whole state.

#include <glog/logging.h>

#include "backend/accel_measurement.h"
#include "backend/ekf_predict.h"
#include "backend/ekf_update.h"
#include "backend/estimator.h"
#include "backend/gyro_measurement.h"
#include "backend/orientation_measurement.h"
#include "backend/orientation_noise.h"
#include "core/rotation.h"
#include "core/time.h"

namespace mimic::backend {

namespace {

// The copy the prediction runs on: the interface block and, when there is one, δθ.
struct PredictionState {
  PredictionState(const EkfState& state, const SensorAlignment* alignment)
      : ekf(state.interface_state(), state.interface_covariance()) {
    if (alignment != nullptr) {
      dtheta = ekf.AddSensorAlignment(state.Value(*alignment), state.Covariance(*alignment));
    }
  }
  EkfState ekf;
  std::shared_ptr<SensorAlignment> dtheta;
  core::Timestamp_ns t_ns = 0;

  bool PredictTo(const ProcessNoiseOptions& noise, core::Timestamp_ns to_ns) {
    const double dt_s = core::NanosecondsToSeconds(to_ns - t_ns);
    if (Predict(noise, dt_s, &ekf) != EkfStatus::kOk) return false;
    t_ns = to_ns;
    return true;
  }
  // An update that fails leaves the copy as it was; the prediction goes on without it.
  bool Apply(const MeasurementStack& stack) { return Update(stack, &ekf).status == EkfStatus::kOk; }
};

}  // namespace

std::optional<PredictedPose> Estimator::PredictPose(const std::vector<core::SensorSample>& ahead,
                                                    core::Timestamp_ns t_ns) const {
  if (!state_ || t_ns < t_state_ns_) return std::nullopt;
  PredictionState copy(*state_, alignment_.get());
  copy.t_ns = t_state_ns_;
  OrientationTracker q_OS_now = q_OS_now_;
  bool has_orientation = latest_orientation_.has_value();
  const bool use_accel = filter_.sensors.use_accelerometer;
  const bool use_gyro = filter_.sensors.use_gyroscope;
  PredictedPose pose;
  for (const core::SensorSample& sample : ahead) {
    const core::Timestamp_ns s_ns = core::TimestampOf(sample);
    if (s_ns <= copy.t_ns || s_ns > t_ns) continue;
    MeasurementStack stack;
    if (const auto* q = std::get_if<core::OrientationSample>(&sample)) {
      q_OS_now.AddReading(*q);
      has_orientation = true;
      // Within the alignment window a reading refines R^WO instead (not a prediction's job).
      if (!aligned_ || s_ns <= alignment_end_ns_ || !filter_.sensors.use_orientation) continue;
      if (!copy.PredictTo(filter_.process, s_ns)) return std::nullopt;
      const Eigen::Quaterniond z = OrientationFromSensor(q_WO_, q->q_OS, q_IS_);
      AppendOrientationMeasurement(copy.ekf, z, OrientationMeasurementCovariance(filter_.measurement, z),
                                   &stack, copy.dtheta.get());
    } else if (const auto* imu = std::get_if<core::InertialSample>(&sample)) {
      if (!has_orientation) continue;
      q_OS_now.AddRate(imu->t_ns, imu->w_S_radps);
      if (!aligned_ || !(use_accel || use_gyro)) continue;
      if (!copy.PredictTo(filter_.process, s_ns)) return std::nullopt;
      if (use_accel) {
        const Eigen::Vector3d a_W_measured_mps2 =
            WorldAccelFromSpecificForce(q_WO_, q_OS_now.q_OS(), imu->f_S_mps2, filter_.gravity_mps2);
        AppendAccelerationMeasurement(copy.ekf, a_W_measured_mps2, filter_.measurement.sigma_accel_mps2,
                                      &stack, copy.dtheta.get(), filter_.gravity_mps2);
      }
      if (use_gyro) {
        AppendGyroMeasurement(copy.ekf, InterfaceRateFromGyro(q_IS_, imu->w_S_radps),
                              filter_.measurement.sigma_gyro_radps, &stack);
      }
    }
    if (!stack.empty() && copy.Apply(stack)) ++pose.samples_applied;
  }
  if (!copy.PredictTo(filter_.process, t_ns)) return std::nullopt;
  pose.t_ns = t_ns;
  pose.p_WI_m = copy.ekf.Value(copy.ekf.p_WI());
  pose.q_WI = core::QuatFromWxyz(copy.ekf.Value(copy.ekf.q_WI())).normalized();
  return pose;
}

}  // namespace mimic::backend
