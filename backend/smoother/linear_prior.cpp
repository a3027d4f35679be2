#include "backend/smoother/linear_prior.h"
#include <Eigen/Cholesky>

#include <ceres/jet.h>
#include <ceres/rotation.h>
#include <glog/logging.h>
#include <utility>

#include "backend/smoother/rotation_manifold.h"

namespace mimic::backend::smoother {

Eigen::Vector3d RotationDifference(const double* q_wxyz, const Eigen::Vector4d& q_bar_wxyz,
                                   Eigen::Matrix<double, 3, 4>* J) {
  // The derivative goes through Ceres' Jets: the logarithm's closed-form Jacobian is long and
  // this is off the hot path (one evaluation per prior and iteration).
  using Jet = ceres::Jet<double, 4>;
  Jet q[4], q_bar_inv[4], e[4], theta[3];
  for (int i = 0; i < 4; ++i) q[i] = Jet(q_wxyz[i], i);
  q_bar_inv[0] = Jet(q_bar_wxyz[0]);
  for (int i = 1; i < 4; ++i) q_bar_inv[i] = Jet(-q_bar_wxyz[i]);
  ceres::QuaternionProduct(q, q_bar_inv, e);
  ShortRotationVector(e, theta);
  Eigen::Vector3d out;
  for (int r = 0; r < 3; ++r) {
    out[r] = theta[r].a;
    if (J != nullptr) J->row(r) = theta[r].v.transpose();
  }
  return out;
}

LinearPriorCost::LinearPriorCost(std::vector<PriorBlock> blocks, Eigen::MatrixXd J,
                                 Eigen::VectorXd r0)
    : blocks_(std::move(blocks)), J_(std::move(J)), r0_(std::move(r0)) {
  int tangent = 0;
  for (const PriorBlock& b : blocks_) {
    CHECK(b.parameters != nullptr);
    CHECK(!b.rotation || b.linearization_point.size() == 4);
    CHECK(b.tangent_basis.size() == 0 || b.tangent_basis.rows() == b.linearization_point.size());
    mutable_parameter_block_sizes()->push_back(b.ambient_size());
    tangent += b.tangent_size();
  }
  CHECK_EQ(J_.cols(), tangent);
  CHECK_EQ(J_.rows(), r0_.size());
  set_num_residuals(static_cast<int>(r0_.size()));
}

std::vector<double*> LinearPriorCost::parameter_blocks() const {
  std::vector<double*> out;
  for (const PriorBlock& b : blocks_) out.push_back(b.parameters);
  return out;
}

bool LinearPriorCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  Eigen::Map<Eigen::VectorXd> r(residuals, r0_.size());
  r = r0_;
  int col = 0;
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const PriorBlock& block = blocks_[b];
    const int n = block.tangent_size();
    const auto J_b = J_.middleCols(col, n);
    if (block.rotation) {
      Eigen::Matrix<double, 3, 4> D;
      r += J_b * RotationDifference(parameters[b], block.linearization_point, &D);
      if (jacobians != nullptr && jacobians[b] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            jacobians[b], r0_.size(), 4) = J_b * D;
      }
    } else {
      const int a = block.ambient_size();
      const Eigen::MatrixXd J_ambient =
          block.tangent_basis.size() > 0 ? Eigen::MatrixXd(J_b * block.tangent_basis.transpose())
                                         : Eigen::MatrixXd(J_b);
      r += J_ambient * (Eigen::Map<const Eigen::VectorXd>(parameters[b], a) - block.linearization_point);
      if (jacobians != nullptr && jacobians[b] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            jacobians[b], r0_.size(), a) = J_ambient;
      }
    }
    col += n;
  }
  return true;
}

LinearPriorCost* LinearPriorCost::FromCovariance(std::vector<PriorBlock> blocks,
                                                 const Eigen::MatrixXd& covariance) {
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  CHECK(llt.info() == Eigen::Success) << "prior covariance not positive definite";
  // Σ = L Lᵀ: r = L⁻¹ Δx has unit covariance.
  Eigen::MatrixXd J = llt.matrixL().solve(
      Eigen::MatrixXd::Identity(covariance.rows(), covariance.cols()));
  return new LinearPriorCost(std::move(blocks), std::move(J),
                             Eigen::VectorXd::Zero(covariance.rows()));
}

}  // namespace mimic::backend::smoother
