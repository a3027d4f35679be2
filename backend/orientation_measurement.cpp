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

void AppendOrientationMeasurement(const EkfState& state, const Eigen::Quaterniond& q_WI_measured,
                                  double sigma, MeasurementStack* stack) {
  CHECK(stack != nullptr);
  const Eigen::Vector4d q_state = state.Value(state.q_WI());
  Eigen::Matrix4d H_q;
  const Eigen::Vector4d h = PredictOrientation(q_state, &H_q);
  const Eigen::Vector4d z = FlipToHemisphere(core::QuatToWxyz(q_WI_measured), q_state);
  stack->Append(z, h, sigma * sigma * Eigen::Matrix4d::Identity(), {{&state.q_WI(), H_q}});
}

}  // namespace mimic::backend
