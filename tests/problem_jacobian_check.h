#pragma once
// A Jacobian check over a whole built ceres::Problem (as OKVIS' Map::isJacobianCorrect): every
// residual block's analytic Jacobian with respect to each of its parameter blocks, taken to the
// tangent space of that block's manifold (J_ambient · PlusJacobian; the identity for a block
// without one), against central differences of r(x_b ⊞ δ) in δ at δ = 0 (tests/numeric_diff.h).
// Constant blocks are checked too: their Jacobians are what the cost function computes, and a
// block held in one problem is free in another. A new kind of residual added to a problem is
// covered by the check without a test of its own.

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/numeric_diff.h"

namespace mimic::test {

struct ProblemJacobianCheck {
  int residual_blocks = 0;   // residual blocks checked (all the problem has)
  int jacobian_blocks = 0;   // (residual block, parameter block) pairs checked
  std::map<std::string, int> residual_blocks_by_name;
  // One message per failing (residual block, parameter block), naming the residual.
  std::vector<std::string> failures;
};

// `name` says what a residual block is, for the counts and the messages. A block passes when
// ||J_analytic − J_numeric||_F <= tolerance · max(||J_numeric||_F, 1): relative for the usual
// whitened residuals (entries per unit of noise), absolute for blocks whose Jacobian is nearly
// zero (where the numeric one is rounding noise). `step` is the central-difference step in the
// tangent coordinates.
inline ProblemJacobianCheck CheckProblemJacobians(
    const ceres::Problem& problem,
    const std::function<std::string(ceres::ResidualBlockId)>& name, double step,
    double tolerance) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  ProblemJacobianCheck check;
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  for (ceres::ResidualBlockId id : ids) {
    const std::string what = name(id);
    ++check.residual_blocks;
    ++check.residual_blocks_by_name[what];
    const ceres::CostFunction& cost = *problem.GetCostFunctionForResidualBlock(id);
    std::vector<double*> blocks;
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    const int m = cost.num_residuals();
    // The blocks' current values, copied: the problem itself is not touched.
    std::vector<Eigen::VectorXd> x;
    for (double* block : blocks) {
      x.push_back(Eigen::Map<const Eigen::VectorXd>(block, problem.ParameterBlockSize(block)));
    }
    const auto evaluate = [&](const std::vector<Eigen::VectorXd>& values, double** jacobians,
                              Eigen::VectorXd* r) {
      std::vector<const double*> parameters;
      for (const Eigen::VectorXd& v : values) parameters.push_back(v.data());
      r->resize(m);
      return cost.Evaluate(parameters.data(), r->data(), jacobians);
    };
    std::vector<RowMajor> J(blocks.size());
    std::vector<double*> jacobians;
    for (size_t b = 0; b < blocks.size(); ++b) {
      J[b].resize(m, x[b].size());
      jacobians.push_back(J[b].data());
    }
    Eigen::VectorXd r0;
    if (!evaluate(x, jacobians.data(), &r0)) {
      check.failures.push_back(what + " residual: cannot be evaluated at the problem's values");
      continue;
    }
    for (size_t b = 0; b < blocks.size(); ++b) {
      const ceres::Manifold* manifold = problem.GetManifold(blocks[b]);
      const int tangent = manifold != nullptr ? manifold->TangentSize() : static_cast<int>(x[b].size());
      Eigen::MatrixXd J_tangent = J[b];
      if (manifold != nullptr) {
        RowMajor plus_jacobian(x[b].size(), tangent);
        manifold->PlusJacobian(x[b].data(), plus_jacobian.data());
        J_tangent = J[b] * plus_jacobian;
      }
      bool evaluable = true;
      const auto perturbed = [&](const Eigen::VectorXd& delta) {
        std::vector<Eigen::VectorXd> y = x;
        if (manifold != nullptr) {
          manifold->Plus(x[b].data(), delta.data(), y[b].data());
        } else {
          y[b] += delta;
        }
        Eigen::VectorXd r;
        if (!evaluate(y, nullptr, &r)) {
          evaluable = false;
          r.setConstant(m, std::numeric_limits<double>::quiet_NaN());
        }
        return r;
      };
      const Eigen::MatrixXd numeric =
          CentralDifferences(perturbed, Eigen::VectorXd::Zero(tangent), step);
      ++check.jacobian_blocks;
      const double error = (J_tangent - numeric).norm() / std::max(numeric.norm(), 1.0);
      if (evaluable && error <= tolerance) continue;
      std::ostringstream message;
      message << what << " residual (" << m << " rows), parameter block " << b << " of "
              << blocks.size() << " (tangent size " << tangent << "): ";
      if (!evaluable) {
        message << "cannot be evaluated within " << step << " of the problem's values";
      } else {
        message << "Jacobian error " << error << " > " << tolerance << "\nanalytic\n"
                << J_tangent << "\nnumeric\n" << numeric;
      }
      check.failures.push_back(message.str());
    }
  }
  return check;
}

}  // namespace mimic::test
