#pragma once
// Helpers shared by the smoother's residual tests (test_smoother_residuals.cpp,
// test_smoother_gyro.cpp): random states, and the check of one cost function's Jacobians in the
// tangent space against central differences (the generic check of a whole problem, on a problem
// of that one residual).

#include <ceres/cost_function.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "backend/smoother/rotation_manifold.h"
#include "core/rotation.h"
#include "tests/numeric_diff.h"
#include "tests/problem_jacobian_check.h"

namespace mimic::backend::smoother::test_util {

using mimic::test::CentralDifferences;
using mimic::test::RelativeError;

inline constexpr double kJacobianTolerance = 1e-6;  // relative (tests/problem_jacobian_check.h)
inline constexpr double kStep = 1e-6;  // central-difference step (m, rad, quaternion units)
inline constexpr double kDegToRad = M_PI / 180.0;
// "Tens of degrees": rotation vectors drawn with each component in ±kLargeAngle.
inline constexpr double kLargeAngle_rad = 50.0 * kDegToRad;

inline Eigen::Vector3d UniformVector(std::mt19937* rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

inline Eigen::Quaterniond RandomRotation(std::mt19937* rng,
                                         double half_range_rad = kLargeAngle_rad) {
  return core::QuatFromRotationVector(UniformVector(rng, half_range_rad));
}

inline Eigen::VectorXd Wxyz(const Eigen::Quaterniond& q) {
  return core::QuatToWxyz(q.normalized());
}

// q ⊞ δ through the manifold under test (used to build the numerical derivatives; the manifold
// itself is checked against an independent formula in test_smoother_residuals.cpp).
inline Eigen::VectorXd ManifoldPlus(const Eigen::VectorXd& q_wxyz,
                                    const Eigen::VectorXd& delta) {
  WorldRotationManifold manifold;
  Eigen::VectorXd out(4);
  manifold.Plus(q_wxyz.data(), delta.data(), out.data());
  return out;
}

// The residual of `cost` at the blocks `x` (ambient values), or an empty vector when the cost
// refuses the point.
inline Eigen::VectorXd EvaluateResidual(const ceres::CostFunction& cost,
                                        const std::vector<Eigen::VectorXd>& x) {
  std::vector<const double*> parameters;
  for (const Eigen::VectorXd& b : x) parameters.push_back(b.data());
  Eigen::VectorXd r(cost.num_residuals());
  if (!cost.Evaluate(parameters.data(), r.data(), nullptr)) return Eigen::VectorXd();
  return r;
}

// Checks every block's Jacobian of `cost` at the blocks `x` in the tangent space
// (WorldRotationManifold for the blocks flagged `rotation`, identity otherwise) by the generic
// check over a problem holding just this residual (tests/problem_jacobian_check.h).
inline void ExpectTangentJacobiansMatch(const ceres::CostFunction& cost,
                                        const std::vector<Eigen::VectorXd>& x,
                                        const std::vector<bool>& rotation,
                                        const std::string& what) {
  ASSERT_EQ(x.size(), cost.parameter_block_sizes().size()) << what;
  ASSERT_EQ(x.size(), rotation.size()) << what;
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(options);
  WorldRotationManifold manifold;
  std::vector<Eigen::VectorXd> values = x;
  std::vector<double*> blocks;
  for (size_t b = 0; b < values.size(); ++b) {
    ASSERT_EQ(values[b].size(), cost.parameter_block_sizes()[b]) << what;
    blocks.push_back(values[b].data());
    problem.AddParameterBlock(blocks.back(), static_cast<int>(values[b].size()),
                              rotation[b] ? &manifold : nullptr);
  }
  // The problem does not own the cost and never modifies it (the check only evaluates).
  problem.AddResidualBlock(const_cast<ceres::CostFunction*>(&cost), nullptr, blocks);
  const mimic::test::ProblemJacobianCheck check = mimic::test::CheckProblemJacobians(
      problem, [&](ceres::ResidualBlockId) { return what; }, kStep, kJacobianTolerance);
  for (const std::string& failure : check.failures) ADD_FAILURE() << failure;
  EXPECT_EQ(check.jacobian_blocks, static_cast<int>(x.size())) << what;
}

}  // namespace mimic::backend::smoother::test_util
