#include "backend/gyro_measurement.h"

#include <glog/logging.h>

#include "core/rotation.h"

namespace mimic::backend {

Eigen::Vector3d InterfaceRateFromGyro(const Eigen::Quaterniond& q_IS, const Eigen::Vector3d& w_S_radps) {
  return q_IS.normalized() * w_S_radps;
}

Eigen::Vector3d PredictInterfaceRate(const Eigen::Vector4d& q_WI_wxyz, const Eigen::Vector3d& w_W_radps,
                                     Eigen::Matrix<double, 3, 4>* H_q, Eigen::Matrix3d* H_w) {
  // The quadratic-form rotation, as the image model uses, so that H_q is its exact derivative.
  const Eigen::Matrix3d R_WI = core::RotationMatrixFromWxyz(q_WI_wxyz);
  if (H_q != nullptr) *H_q = core::dRotateInverse_dWxyz(q_WI_wxyz, w_W_radps);
  if (H_w != nullptr) *H_w = R_WI.transpose();
  return R_WI.transpose() * w_W_radps;
}

void AppendGyroMeasurement(const EkfState& state, const Eigen::Vector3d& w_I_measured_radps,
                           double sigma_radps, MeasurementStack* stack) {
  CHECK(stack != nullptr);
  Eigen::Matrix<double, 3, 4> H_q;
  Eigen::Matrix3d H_w;
  const Eigen::Vector3d h =
      PredictInterfaceRate(state.Value(state.q_WI()), state.Value(state.w_W()), &H_q, &H_w);
  stack->Append(w_I_measured_radps, h, sigma_radps * sigma_radps * Eigen::Matrix3d::Identity(),
                {{&state.q_WI(), H_q}, {&state.w_W(), H_w}});
}

}  // namespace mimic::backend
