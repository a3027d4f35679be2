#include "backend/accel_measurement.h"

#include <glog/logging.h>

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

void AppendAccelerationMeasurement(const EkfState& state, const Eigen::Vector3d& a_W_measured_mps2,
                                   double sigma_mps2, MeasurementStack* stack) {
  CHECK(stack != nullptr);
  Eigen::Matrix3d H_a, H_b;
  const Eigen::Vector3d h =
      PredictAcceleration(state.Value(state.a_W()), state.Value(state.b_W()), &H_a, &H_b);
  stack->Append(a_W_measured_mps2, h, sigma_mps2 * sigma_mps2 * Eigen::Matrix3d::Identity(),
                {{&state.a_W(), H_a}, {&state.b_W(), H_b}});
}

}  // namespace mimic::backend
