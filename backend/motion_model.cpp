#include "backend/motion_model.h"

#include <glog/logging.h>

#include "core/rotation.h"

namespace mimic::backend {

namespace {

using L = InterfaceLayout;
using N = ProcessNoiseLayout;

// The Taylor coefficients of the constant-jerk integration: Δt²/2 and Δt³/6.
constexpr double kHalf = 0.5;
constexpr double kSixth = 1.0 / 6.0;

struct Unpacked {
  Eigen::Vector3d p, v, w, a, b;
  Eigen::Vector4d q;
};

Unpacked Unpack(const InterfaceVector& x) {
  return {x.segment<3>(L::kPosition),        x.segment<3>(L::kVelocity),
          x.segment<3>(L::kAngularVelocity), x.segment<3>(L::kAcceleration),
          x.segment<3>(L::kAccelBias),       x.segment<4>(L::kOrientation)};
}

}  // namespace

InterfaceVector ArmestoPropagate(const InterfaceVector& x_I, const ProcessNoiseVector& n,
                                 double dt_s) {
  const Unpacked s = Unpack(x_I);
  const Eigen::Vector3d j = n.segment<3>(N::kJerk);
  const Eigen::Vector3d alpha = n.segment<3>(N::kAngularAccel);
  const Eigen::Vector3d b_rate = n.segment<3>(N::kBiasRate);
  const double dt = dt_s;
  const double dt2 = kHalf * dt * dt;   // Δt²/2
  const double dt3 = kSixth * dt * dt * dt;  // Δt³/6

  const Eigen::Vector3d a_dot = j + alpha.cross(s.v) + s.w.cross(s.a);
  const Eigen::Vector3d theta = s.w * dt + dt2 * alpha;

  InterfaceVector out;
  out.segment<3>(L::kPosition) = s.p + s.v * dt + dt2 * s.a + dt3 * a_dot;
  out.segment<4>(L::kOrientation) =
      core::QuatLeftMatrix(core::QuatFromRotationVector(theta)) * s.q;
  out.segment<3>(L::kVelocity) = s.v + s.a * dt + dt2 * a_dot;
  out.segment<3>(L::kAngularVelocity) = s.w + alpha * dt;
  out.segment<3>(L::kAcceleration) = s.a + a_dot * dt;
  out.segment<3>(L::kAccelBias) = s.b + b_rate * dt;
  return out;
}

void ArmestoJacobians(const InterfaceVector& x_I, double dt_s, InterfaceMatrix* F,
                      InterfaceNoiseJacobian* G) {
  const Unpacked s = Unpack(x_I);
  const double dt = dt_s;
  const double dt2 = kHalf * dt * dt;
  const double dt3 = kSixth * dt * dt * dt;
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d theta = s.w * dt;  // at n = 0
  // ∂q'/∂θ = QuatRightMatrix(q) · ∂q(θ)/∂θ, since q' = q(θ) ⊗ q is linear in its left factor.
  const Eigen::Matrix<double, 4, 3> dq_dtheta =
      core::QuatRightMatrix(core::QuatFromWxyz(s.q)) * core::dQuatFromRotationVector_dTheta(theta);

  if (F != nullptr) {
    // a' = ω × a at n = 0: ∂a'/∂ω = −[a]×, ∂a'/∂a = [ω]×, ∂a'/∂v = [ᾱ]× = 0.
    const Eigen::Matrix3d da_dw = -core::Skew(s.a);
    const Eigen::Matrix3d da_da = core::Skew(s.w);
    InterfaceMatrix& f = *F;
    f.setZero();
    // p' = p + vΔt + Δt²/2 a + Δt³/6 a'
    f.block<3, 3>(L::kPosition, L::kPosition) = I3;
    f.block<3, 3>(L::kPosition, L::kVelocity) = dt * I3;
    f.block<3, 3>(L::kPosition, L::kAngularVelocity) = dt3 * da_dw;
    f.block<3, 3>(L::kPosition, L::kAcceleration) = dt2 * I3 + dt3 * da_da;
    // q' = q(ωΔt) ⊗ q
    f.block<4, 4>(L::kOrientation, L::kOrientation) =
        core::QuatLeftMatrix(core::QuatFromRotationVector(theta));
    f.block<4, 3>(L::kOrientation, L::kAngularVelocity) = dt * dq_dtheta;
    // v' = v + aΔt + Δt²/2 a'
    f.block<3, 3>(L::kVelocity, L::kVelocity) = I3;
    f.block<3, 3>(L::kVelocity, L::kAngularVelocity) = dt2 * da_dw;
    f.block<3, 3>(L::kVelocity, L::kAcceleration) = dt * I3 + dt2 * da_da;
    // ω' = ω
    f.block<3, 3>(L::kAngularVelocity, L::kAngularVelocity) = I3;
    // a'' = a + a'Δt
    f.block<3, 3>(L::kAcceleration, L::kAngularVelocity) = dt * da_dw;
    f.block<3, 3>(L::kAcceleration, L::kAcceleration) = I3 + dt * da_da;
    // b' = b
    f.block<3, 3>(L::kAccelBias, L::kAccelBias) = I3;
  }

  if (G != nullptr) {
    // ∂a'/∂j = I, ∂a'/∂ᾱ = −[v]× (ᾱ × v = −v × ᾱ); θ = ωΔt + Δt²/2 ᾱ.
    const Eigen::Matrix3d da_dalpha = -core::Skew(s.v);
    InterfaceNoiseJacobian& g = *G;
    g.setZero();
    g.block<3, 3>(L::kPosition, N::kJerk) = dt3 * I3;
    g.block<3, 3>(L::kPosition, N::kAngularAccel) = dt3 * da_dalpha;
    g.block<4, 3>(L::kOrientation, N::kAngularAccel) = dt2 * dq_dtheta;
    g.block<3, 3>(L::kVelocity, N::kJerk) = dt2 * I3;
    g.block<3, 3>(L::kVelocity, N::kAngularAccel) = dt2 * da_dalpha;
    g.block<3, 3>(L::kAngularVelocity, N::kAngularAccel) = dt * I3;
    g.block<3, 3>(L::kAcceleration, N::kJerk) = dt * I3;
    g.block<3, 3>(L::kAcceleration, N::kAngularAccel) = dt * da_dalpha;
    g.block<3, 3>(L::kAccelBias, N::kBiasRate) = dt * I3;
  }
}

ProcessNoiseMatrix ProcessNoiseCovariance(const ProcessNoiseOptions& options, double dt_s) {
  CHECK_GT(dt_s, 0.0);
  const double scale = options.nominal_period_s / dt_s;
  ProcessNoiseVector variances;
  variances.segment<3>(N::kJerk).setConstant(options.sigma_jerk_mps3 * options.sigma_jerk_mps3);
  variances.segment<3>(N::kAngularAccel)
      .setConstant(options.sigma_angular_accel_radps2 * options.sigma_angular_accel_radps2);
  variances.segment<3>(N::kBiasRate)
      .setConstant(options.sigma_bias_rate_mps3 * options.sigma_bias_rate_mps3);
  return (scale * variances).asDiagonal();
}

}  // namespace mimic::backend
