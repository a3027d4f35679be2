#include "backend/orientation_measurement.h"

#include <glog/logging.h>

#include "core/rotation.h"

namespace mimic::backend {

Eigen::Vector4d FlipToHemisphere(const Eigen::Vector4d& q_measured_wxyz,
                                 const Eigen::Vector4d& q_state_wxyz) {
  return q_measured_wxyz.dot(q_state_wxyz) < 0.0 ? Eigen::Vector4d(-q_measured_wxyz)
                                                 : q_measured_wxyz;
}

Eigen::Quaterniond AlignSensorReference(const Eigen::Quaterniond& q_WI, const Eigen::Quaterniond& q_IS,
                                        const Eigen::Quaterniond& q_OS) {
  return q_WI * q_IS * q_OS.conjugate();
}

Eigen::Quaterniond OrientationFromSensor(const Eigen::Quaterniond& q_WO, const Eigen::Quaterniond& q_OS,
                                         const Eigen::Quaterniond& q_IS) {
  return q_WO * q_OS * q_IS.conjugate();
}

Eigen::Vector4d PredictOrientation(const Eigen::Vector4d& q_WI_wxyz, Eigen::Matrix4d* H_q) {
  if (H_q != nullptr) H_q->setIdentity();
  return q_WI_wxyz;
}

Eigen::Vector4d PredictAlignedOrientation(const Eigen::Vector4d& q_WI_wxyz,
                                          const Eigen::Vector3d& dtheta_WO_rad, Eigen::Matrix4d* H_q,
                                          Eigen::Matrix<double, 4, 3>* H_dtheta) {
  const Eigen::Quaterniond q_correction = core::QuatFromRotationVector(-dtheta_WO_rad);
  const Eigen::Quaterniond q_WI = core::QuatFromWxyz(q_WI_wxyz);  // not normalized: h is bilinear
  if (H_q != nullptr) *H_q = core::QuatLeftMatrix(q_correction);
  if (H_dtheta != nullptr) {
    *H_dtheta = -core::QuatRightMatrix(q_WI) * core::dQuatFromRotationVector_dTheta(-dtheta_WO_rad);
  }
  return core::QuatLeftMatrix(q_correction) * q_WI_wxyz;
}

void AppendOrientationMeasurement(const EkfState& state, const Eigen::Quaterniond& q_WI_measured,
                                  double sigma, MeasurementStack* stack,
                                  const SensorAlignment* alignment) {
  AppendOrientationMeasurement(state, q_WI_measured, sigma * sigma * Eigen::Matrix4d::Identity(),
                               stack, alignment);
}

void AppendOrientationMeasurement(const EkfState& state, const Eigen::Quaterniond& q_WI_measured,
                                  const Eigen::Matrix4d& R, MeasurementStack* stack,
                                  const SensorAlignment* alignment) {
  CHECK(stack != nullptr);
  const Eigen::Vector4d q_state = state.Value(state.q_WI());
  if (alignment == nullptr) {
    Eigen::Matrix4d H_q;
    const Eigen::Vector4d h = PredictOrientation(q_state, &H_q);
    stack->Append(FlipToHemisphere(core::QuatToWxyz(q_WI_measured), h), h, R, {{&state.q_WI(), H_q}});
    return;
  }
  Eigen::Matrix4d H_q;
  Eigen::Matrix<double, 4, 3> H_dtheta;
  const Eigen::Vector4d h = PredictAlignedOrientation(q_state, state.Value(*alignment), &H_q, &H_dtheta);
  stack->Append(FlipToHemisphere(core::QuatToWxyz(q_WI_measured), h), h, R,
                {{&state.q_WI(), H_q}, {alignment, H_dtheta}});
}

}  // namespace mimic::backend
