#include "backend/smoother/rotation_manifold.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/rotation.h"

namespace mimic::backend::smoother {
namespace {

Eigen::Quaterniond Load(const double* q_wxyz) {
  return core::QuatFromWxyz(Eigen::Map<const Eigen::Vector4d>(q_wxyz));
}

}  // namespace

bool WorldRotationManifold::Plus(const double* q_wxyz, const double* theta_W,
                                 double* q_plus_wxyz) const {
  const Eigen::Quaterniond q_plus =
      core::QuatFromRotationVector(Eigen::Map<const Eigen::Vector3d>(theta_W)) * Load(q_wxyz);
  Eigen::Map<Eigen::Vector4d>{q_plus_wxyz} = core::QuatToWxyz(q_plus.normalized());
  return true;
}

// At θ = 0: d(q(θ) ⊗ q)/dθ = R(q) · d q(θ)/dθ = R(q) [0; I/2] (R the right-product matrix).
bool WorldRotationManifold::PlusJacobian(const double* q_wxyz, double* jacobian_4x3) const {
  Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobian_4x3);
  J = core::QuatRightMatrix(Load(q_wxyz)) *
      core::dQuatFromRotationVector_dTheta(Eigen::Vector3d::Zero());
  return true;
}

bool WorldRotationManifold::Minus(const double* q2_wxyz, const double* q1_wxyz,
                                  double* theta_W) const {
  Eigen::Map<Eigen::Vector3d>{theta_W} =
      core::RotationVectorFromQuat(Load(q2_wxyz) * Load(q1_wxyz).conjugate());
  return true;
}

// At q₂ = q₁ = q: θ ≈ 2 vec(q₂ ⊗ q⁻¹) = 2 · rows x, y, z of R(q⁻¹) · q₂, the left inverse of
// PlusJacobian on the tangent space.
bool WorldRotationManifold::MinusJacobian(const double* q_wxyz, double* jacobian_3x4) const {
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> J(jacobian_3x4);
  J = 2.0 * core::QuatRightMatrix(Load(q_wxyz).conjugate()).bottomRows<3>();
  return true;
}

}  // namespace mimic::backend::smoother
