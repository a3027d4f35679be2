#include "backend/smoother/marginalization.h"

#include <Eigen/Eigenvalues>
#include <ceres/manifold.h>
#include <glog/logging.h>
#include <map>

namespace mimic::backend::smoother {
namespace {

struct BlockSlot {
  double* parameters = nullptr;
  int tangent_size = 0;
  int ambient_size = 0;
  bool rotation = false;
  Eigen::MatrixXd tangent_basis;  // a linear block on a manifold (a SubsetManifold)
  int offset = 0;  // in H
};

// V Λ⁺ Vᵀ with eigenvalues below floor·λ_max treated as zero.
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& H, double floor) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const double threshold = floor * std::max(eig.eigenvalues().maxCoeff(), 0.0);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(H.rows());
  for (int i = 0; i < H.rows(); ++i) {
    if (eig.eigenvalues()[i] > threshold) inv[i] = 1.0 / eig.eigenvalues()[i];
  }
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

std::unique_ptr<LinearPriorCost> Marginalize(ceres::Problem* problem,
                                             const std::vector<ceres::ResidualBlockId>& residuals,
                                             const std::set<double*>& marginalized,
                                             double eigenvalue_floor) {
  // Slots: the marginalized blocks first, then the kept ones, each in order of appearance.
  std::vector<BlockSlot> slots;
  std::map<double*, int> slot_of;
  auto add_slots = [&](bool want_marginalized) {
    for (ceres::ResidualBlockId id : residuals) {
      std::vector<double*> blocks;
      problem->GetParameterBlocksForResidualBlock(id, &blocks);
      for (double* b : blocks) {
        if (problem->IsParameterBlockConstant(b) || slot_of.count(b)) continue;
        if ((marginalized.count(b) > 0) != want_marginalized) continue;
        BlockSlot s;
        s.parameters = b;
        s.ambient_size = problem->ParameterBlockSize(b);
        s.tangent_size = problem->ParameterBlockTangentSize(b);
        // A quaternion on the rotation manifold, or a linear block some of whose components
        // are held (a SubsetManifold, whose Plus Jacobian is the same everywhere).
        const ceres::Manifold* manifold = problem->GetManifold(b);
        s.rotation = manifold != nullptr && s.ambient_size == 4 && s.tangent_size == 3;
        if (manifold != nullptr && !s.rotation) {
          Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basis(
              s.ambient_size, s.tangent_size);
          CHECK(manifold->PlusJacobian(b, basis.data()));
          s.tangent_basis = basis;
        }
        slot_of[b] = static_cast<int>(slots.size());
        slots.push_back(s);
      }
    }
  };
  add_slots(true);
  const size_t num_marginalized_slots = slots.size();
  add_slots(false);
  int dim = 0;
  for (BlockSlot& s : slots) {
    s.offset = dim;
    dim += s.tangent_size;
  }
  int dim_m = 0;
  for (size_t i = 0; i < num_marginalized_slots; ++i) dim_m += slots[i].tangent_size;
  const int dim_k = dim - dim_m;
  if (dim_k == 0) return nullptr;

  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);
  for (ceres::ResidualBlockId id : residuals) {
    std::vector<double*> blocks;
    problem->GetParameterBlocksForResidualBlock(id, &blocks);
    const int m = problem->GetCostFunctionForResidualBlock(id)->num_residuals();
    Eigen::VectorXd r(m);
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(blocks.size());
    std::vector<double*> jacobian_ptrs(blocks.size(), nullptr);
    for (size_t b = 0; b < blocks.size(); ++b) {
      if (problem->IsParameterBlockConstant(blocks[b])) continue;
      J[b].resize(m, problem->ParameterBlockTangentSize(blocks[b]));
      jacobian_ptrs[b] = J[b].data();
    }
    double cost = 0.0;
    if (!problem->EvaluateResidualBlock(id, /*apply_loss_function=*/true, &cost, r.data(),
                                        jacobian_ptrs.data())) {
      // E.g. a point that ended up behind the leaving keyframe: the measurement says nothing
      // linearizable here, so it leaves no information (it would only abort the thread).
      LOG(WARNING) << "marginalization: a residual cannot be evaluated at the current values; "
                      "it is dropped";
      continue;
    }
    for (size_t a = 0; a < blocks.size(); ++a) {
      if (jacobian_ptrs[a] == nullptr) continue;
      const BlockSlot& sa = slots[slot_of.at(blocks[a])];
      g.segment(sa.offset, sa.tangent_size) += J[a].transpose() * r;
      for (size_t b = 0; b < blocks.size(); ++b) {
        if (jacobian_ptrs[b] == nullptr) continue;
        const BlockSlot& sb = slots[slot_of.at(blocks[b])];
        H.block(sa.offset, sb.offset, sa.tangent_size, sb.tangent_size) += J[a].transpose() * J[b];
      }
    }
  }

  Eigen::MatrixXd H_star = H.bottomRightCorner(dim_k, dim_k);
  Eigen::VectorXd g_star = g.tail(dim_k);
  if (dim_m > 0) {
    const Eigen::MatrixXd H_mm_inv = PseudoInverse(H.topLeftCorner(dim_m, dim_m), eigenvalue_floor);
    const Eigen::MatrixXd H_km = H.bottomLeftCorner(dim_k, dim_m);
    H_star -= H_km * H_mm_inv * H_km.transpose();
    g_star -= H_km * H_mm_inv * g.head(dim_m);
  }
  H_star = 0.5 * (H_star + H_star.transpose()).eval();

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H_star);
  const double threshold = eigenvalue_floor * std::max(eig.eigenvalues().maxCoeff(), 0.0);
  std::vector<int> kept;
  for (int i = 0; i < dim_k; ++i) {
    if (eig.eigenvalues()[i] > threshold) kept.push_back(i);
  }
  if (kept.empty()) return nullptr;
  Eigen::MatrixXd J_star(kept.size(), dim_k);
  Eigen::VectorXd r0(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    const double lambda = eig.eigenvalues()[kept[i]];
    const Eigen::VectorXd v = eig.eigenvectors().col(kept[i]);
    J_star.row(i) = std::sqrt(lambda) * v.transpose();
    r0[i] = v.dot(g_star) / std::sqrt(lambda);
  }

  std::vector<PriorBlock> prior_blocks;
  for (size_t i = num_marginalized_slots; i < slots.size(); ++i) {
    PriorBlock b;
    b.parameters = slots[i].parameters;
    b.rotation = slots[i].rotation;
    b.tangent_basis = slots[i].tangent_basis;
    b.linearization_point =
        Eigen::Map<const Eigen::VectorXd>(slots[i].parameters, slots[i].ambient_size);
    prior_blocks.push_back(std::move(b));
  }
  return std::make_unique<LinearPriorCost>(std::move(prior_blocks), std::move(J_star), std::move(r0));
}

}  // namespace mimic::backend::smoother
