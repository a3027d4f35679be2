#include "backend/ekf_predict.h"

#include <glog/logging.h>

#include <cmath>

#include "backend/motion_model.h"
#include "core/rotation.h"

namespace mimic::backend {

using L = InterfaceLayout;

EkfStatus Predict(const ProcessNoiseOptions& noise, double dt_s, EkfState* state) {
  CHECK(state != nullptr);
  if (!std::isfinite(dt_s) || dt_s < 0.0) return EkfStatus::kInvalidTimeStep;
  if (dt_s == 0.0) return EkfStatus::kOk;

  const InterfaceVector x_I = state->interface_vector();
  InterfaceVector x_I_new = ArmestoPropagate(x_I, ProcessNoiseVector::Zero(), dt_s);
  InterfaceMatrix F;
  InterfaceNoiseJacobian G;
  ArmestoJacobians(x_I, dt_s, &F, &G);

  const Eigen::Vector4d q_new = x_I_new.segment<4>(L::kOrientation);
  if (!x_I_new.allFinite() || !(q_new.norm() > 0.0)) return EkfStatus::kNonFiniteResult;
  const Eigen::Matrix4d T_q = core::NormalizationJacobian(q_new);
  x_I_new.segment<4>(L::kOrientation) = core::NormalizeWxyz(q_new);
  F.middleRows<4>(L::kOrientation) = (T_q * F.middleRows<4>(L::kOrientation)).eval();
  G.middleRows<4>(L::kOrientation) = (T_q * G.middleRows<4>(L::kOrientation)).eval();

  const InterfaceMatrix Q_II = G * ProcessNoiseCovariance(noise, dt_s) * G.transpose();
  if (!F.allFinite() || !Q_II.allFinite()) return EkfStatus::kNonFiniteResult;
  state->PropagateInterface(x_I_new, F, Q_II);
  state->AddPointFeatureNoise(noise.sigma_point_drift_m_per_sqrt_s *
                              noise.sigma_point_drift_m_per_sqrt_s * dt_s);
  return EkfStatus::kOk;
}

}  // namespace mimic::backend
