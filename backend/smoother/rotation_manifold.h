#pragma once
// The rotation manifold of the smoother's orientations, in the filter's own convention so that
// the smoother's and the filter's errors and covariances compare directly: a unit quaternion
// q^WI stored (w, x, y, z) and perturbed on the left by a rotation vector in W,
//   q ⊞ θ^W = q(θ^W) ⊗ q,   q₂ ⊟ q₁ = θ(q₂ ⊗ q₁⁻¹),
// which is how FrameResult::P_theta_W_rad2 is defined (q_true = q(dθ^W) ⊗ q_est).
// (ceres::QuaternionManifold also multiplies on the left but its tangent is half the rotation
// vector, which would make every covariance off by a factor of 4.)

#include <ceres/manifold.h>
#include <ceres/rotation.h>

namespace mimic::backend::smoother {

// θ of a unit quaternion (w, x, y, z), the short way round: q and −q are one rotation, so the
// hemisphere with w >= 0 is taken (q is flipped in place). For doubles and Ceres Jets alike;
// the residuals and the linear prior take their rotation errors through it.
template <typename T>
void ShortRotationVector(T q[4], T theta[3]) {
  if (q[0] < T(0.0)) {
    for (int i = 0; i < 4; ++i) q[i] = -q[i];
  }
  ceres::QuaternionToAngleAxis(q, theta);
}

class WorldRotationManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* q_wxyz, const double* theta_W, double* q_plus_wxyz) const override;
  bool PlusJacobian(const double* q_wxyz, double* jacobian_4x3) const override;
  bool Minus(const double* q2_wxyz, const double* q1_wxyz, double* theta_W) const override;
  bool MinusJacobian(const double* q_wxyz, double* jacobian_3x4) const override;
};

}  // namespace mimic::backend::smoother
