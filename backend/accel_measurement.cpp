#include "backend/accel_measurement.h"

#include <glog/logging.h>

#include "core/rotation.h"

namespace mimic::backend {

Eigen::Vector3d GravityInWorld(double gravity_mps2) {
  return -gravity_mps2 * Eigen::Vector3d::UnitY();
}

Eigen::Vector3d WorldAccelFromSpecificForce(const Eigen::Quaterniond& q_WO,
                                            const Eigen::Quaterniond& q_OS,
                                            const Eigen::Vector3d& f_S_mps2, double gravity_mps2) {
  // Eigen's quaternion-vector product assumes unit quaternions; q_WO (a fixed alignment) and
  // q_OS (the sensor's output) are.
  return (q_WO * q_OS) * f_S_mps2 + GravityInWorld(gravity_mps2);
}

Eigen::Vector3d PredictAcceleration(const Eigen::Vector3d& a_W_mps2, const Eigen::Vector3d& b_W_mps2,
                                    Eigen::Matrix3d* H_a, Eigen::Matrix3d* H_b) {
  if (H_a != nullptr) H_a->setIdentity();
  if (H_b != nullptr) H_b->setIdentity();
  return a_W_mps2 + b_W_mps2;
}

Eigen::Vector3d PredictAlignedAcceleration(const Eigen::Vector3d& a_W_mps2,
                                           const Eigen::Vector3d& b_W_mps2,
                                           const Eigen::Vector3d& dtheta_WO_rad, double gravity_mps2,
                                           Eigen::Matrix3d* H_a, Eigen::Matrix3d* H_b,
                                           Eigen::Matrix3d* H_dtheta) {
  const Eigen::Vector3d g_W = GravityInWorld(gravity_mps2);
  const Eigen::Vector3d s_W_mps2 = a_W_mps2 + b_W_mps2 - g_W;
  const Eigen::Vector4d q_correction = core::QuatToWxyz(core::QuatFromRotationVector(dtheta_WO_rad));
  const Eigen::Matrix3d R_correction = core::RotationMatrixFromWxyz(q_correction);
  if (H_a != nullptr) *H_a = R_correction.transpose();
  if (H_b != nullptr) *H_b = R_correction.transpose();
  if (H_dtheta != nullptr) {
    *H_dtheta = core::dRotateInverse_dWxyz(q_correction, s_W_mps2) *
                core::dQuatFromRotationVector_dTheta(dtheta_WO_rad);
  }
  return R_correction.transpose() * s_W_mps2 + g_W;
}

void AppendAccelerationMeasurement(const EkfState& state, const Eigen::Vector3d& a_W_measured_mps2,
                                   double sigma_mps2, MeasurementStack* stack,
                                   const SensorAlignment* alignment, double gravity_mps2) {
  CHECK(stack != nullptr);
  const Eigen::Matrix3d R = sigma_mps2 * sigma_mps2 * Eigen::Matrix3d::Identity();
  Eigen::Matrix3d H_a, H_b;
  if (alignment == nullptr) {
    const Eigen::Vector3d h =
        PredictAcceleration(state.Value(state.a_W()), state.Value(state.b_W()), &H_a, &H_b);
    stack->Append(a_W_measured_mps2, h, R, {{&state.a_W(), H_a}, {&state.b_W(), H_b}});
    return;
  }
  Eigen::Matrix3d H_dtheta;
  const Eigen::Vector3d h =
      PredictAlignedAcceleration(state.Value(state.a_W()), state.Value(state.b_W()),
                                 state.Value(*alignment), gravity_mps2, &H_a, &H_b, &H_dtheta);
  stack->Append(a_W_measured_mps2, h, R,
                {{&state.a_W(), H_a}, {&state.b_W(), H_b}, {alignment, H_dtheta}});
}

}  // namespace mimic::backend
