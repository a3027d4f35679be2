#pragma once
// A Gaussian prior that is linear in the tangent space of its blocks,
//   r(x) = r₀ + Σ_b J_b (x_b ⊟ x̄_b),
// with ⊟ the rotation manifold's Minus for orientation blocks and Bᵀ (x − x̄) otherwise, B the
// block's tangent basis (the identity, or the columns a SubsetManifold keeps). It carries what the keyframes that left the window knew (the Schur complement of
// their linearized residuals, marginalization.h) and the first keyframe's start prior.
// Its Jacobian is exact: for orientations d θ(q ⊗ q̄⁻¹)/dq is computed, not the identity.

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <vector>

namespace mimic::backend::smoother {

struct PriorBlock {
  double* parameters = nullptr;  // the block in the problem
  bool rotation = false;         // a (w, x, y, z) quaternion on WorldRotationManifold (else R^n)
  Eigen::VectorXd linearization_point;  // x̄ (ambient)
  // For a linear block: ambient x tangent, orthonormal columns; empty means the identity.
  Eigen::MatrixXd tangent_basis;
  int ambient_size() const { return rotation ? 4 : static_cast<int>(linearization_point.size()); }
  int tangent_size() const {
    if (rotation) return 3;
    return tangent_basis.size() > 0 ? static_cast<int>(tangent_basis.cols())
                                    : static_cast<int>(linearization_point.size());
  }
};

class LinearPriorCost final : public ceres::CostFunction {
 public:
  // J: rows = size of r₀, columns = the blocks' tangent sizes in order.
  LinearPriorCost(std::vector<PriorBlock> blocks, Eigen::MatrixXd J, Eigen::VectorXd r0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const std::vector<PriorBlock>& blocks() const { return blocks_; }
  // The parameter pointers in order, for Problem::AddResidualBlock.
  std::vector<double*> parameter_blocks() const;

  // A prior N(x̄, Σ) on the blocks, x̄ their current values: J = Σ^(−1/2), r₀ = 0. Σ in tangent
  // coordinates, positive definite.
  static LinearPriorCost* FromCovariance(std::vector<PriorBlock> blocks,
                                         const Eigen::MatrixXd& covariance);

 private:
  std::vector<PriorBlock> blocks_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd r0_;
};

// θ(q ⊗ q̄⁻¹) and its 3x4 derivative with respect to q (wxyz), exact.
Eigen::Vector3d RotationDifference(const double* q_wxyz, const Eigen::Vector4d& q_bar_wxyz,
                                   Eigen::Matrix<double, 3, 4>* J = nullptr);

}  // namespace mimic::backend::smoother
