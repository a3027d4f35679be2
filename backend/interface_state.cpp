#include "backend/interface_state.h"

#include "core/rotation.h"

namespace mimic::backend {

using L = InterfaceLayout;

InterfaceVector InterfaceState::ToVector() const {
  InterfaceVector x;
  x.segment<3>(L::kPosition) = p_WI_m;
  x.segment<4>(L::kOrientation) = core::QuatToWxyz(q_WI);
  x.segment<3>(L::kVelocity) = v_W_mps;
  x.segment<3>(L::kAngularVelocity) = w_W_radps;
  x.segment<3>(L::kAcceleration) = a_W_mps2;
  x.segment<3>(L::kAccelBias) = b_W_mps2;
  return x;
}

InterfaceState InterfaceState::FromVector(const InterfaceVector& x_I) {
  InterfaceState s;
  s.p_WI_m = x_I.segment<3>(L::kPosition);
  s.q_WI = core::QuatFromWxyz(x_I.segment<4>(L::kOrientation));
  s.v_W_mps = x_I.segment<3>(L::kVelocity);
  s.w_W_radps = x_I.segment<3>(L::kAngularVelocity);
  s.a_W_mps2 = x_I.segment<3>(L::kAcceleration);
  s.b_W_mps2 = x_I.segment<3>(L::kAccelBias);
  return s;
}

InterfaceMatrix InterfaceCovariance(const Eigen::Quaterniond& q_WI, const InterfaceSigmas& sigmas) {
  InterfaceMatrix P = InterfaceMatrix::Zero();
  const auto variance = [](double sigma) { return sigma * sigma * Eigen::Matrix3d::Identity(); };
  P.block<3, 3>(L::kPosition, L::kPosition) = variance(sigmas.position_m);
  // dq(δθ)/dδθ at δθ = 0 is [0ᵀ; I/2] (core::dQuatFromRotationVector_dTheta), and
  // wxyz(q(δθ) ⊗ q̂) = QuatRightMatrix(q̂) · wxyz(q(δθ)).
  const Eigen::Matrix<double, 4, 3> J =
      core::QuatRightMatrix(q_WI) * core::dQuatFromRotationVector_dTheta(Eigen::Vector3d::Zero());
  P.block<4, 4>(L::kOrientation, L::kOrientation) =
      J * variance(sigmas.orientation_rad) * J.transpose();
  P.block<3, 3>(L::kVelocity, L::kVelocity) = variance(sigmas.velocity_mps);
  P.block<3, 3>(L::kAngularVelocity, L::kAngularVelocity) = variance(sigmas.angular_velocity_radps);
  P.block<3, 3>(L::kAcceleration, L::kAcceleration) = variance(sigmas.accel_mps2);
  P.block<3, 3>(L::kAccelBias, L::kAccelBias) = variance(sigmas.bias_mps2);
  return P;
}

}  // namespace mimic::backend
