// Marginalization by Schur complement (backend/smoother/marginalization.h) against truth:
// - a linear Gaussian problem on R^3 blocks: the prior's information J*ᵀJ* is the analytic
//   Schur complement of the residuals touching the leaving block, and the prior with the
//   remaining residuals has the full problem's optimum (solved in closed form) for the kept
//   blocks;
// - a mildly nonlinear problem with rotation blocks on WorldRotationManifold: the information
//   equals the Schur complement of numerically differentiated tangent Jacobians, and the full
//   problem's optimum is the optimum of the reduced one.

#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>
#include <ceres/crs_matrix.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/rotation.h>
#include <ceres/sized_cost_function.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "backend/smoother/linear_prior.h"
#include "backend/smoother/marginalization.h"
#include "backend/smoother/rotation_manifold.h"
#include "core/rotation.h"
#include "tests/numeric_diff.h"

namespace mimic::backend::smoother {
namespace {

using test::CentralDifferences;
using test::RelativeError;

constexpr double kEigenvalueFloor = 1e-12;  // the smoother's default
constexpr double kStep = 1e-6;              // central-difference step
constexpr int kBlockSize = 3;  // every vector block is R^3, every tangent 3

// Ceres run to full precision: the tolerances are below what double rounding can reach. Used
// for the full nonlinear problem; its optimum is then polished by GaussNewton below.
ceres::Solver::Summary SolveTightly(ceres::Problem* problem) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-20;
  o.gradient_tolerance = 1e-20;
  o.parameter_tolerance = 1e-20;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem, &summary);
  return summary;
}

// Plain Gauss-Newton on the whole problem (dense normal equations from Problem::Evaluate's
// tangent-space Jacobian, steps applied through each block's manifold). Levenberg-Marquardt's
// damping stops short of the optimum by ~1e-8 on these small problems; undamped Gauss-Newton
// reaches a linear problem's optimum in one step and a mildly nonlinear one's in a few.
void GaussNewton(ceres::Problem* problem, int iterations) {
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  for (int it = 0; it < iterations; ++it) {
    double cost = 0.0;
    std::vector<double> residuals;
    ceres::CRSMatrix crs;
    ceres::Problem::EvaluateOptions options;
    options.parameter_blocks = blocks;  // the Jacobian's columns in this order
    problem->Evaluate(options, &cost, &residuals, nullptr, &crs);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int row = 0; row < crs.num_rows; ++row) {
      for (int i = crs.rows[row]; i < crs.rows[row + 1]; ++i) J(row, crs.cols[i]) = crs.values[i];
    }
    const Eigen::Map<const Eigen::VectorXd> r(residuals.data(), residuals.size());
    const Eigen::VectorXd step = -(J.transpose() * J).ldlt().solve(J.transpose() * r);
    int offset = 0;
    for (double* b : blocks) {
      const int tangent = problem->ParameterBlockTangentSize(b);
      const int ambient = problem->ParameterBlockSize(b);
      const ceres::Manifold* manifold = problem->GetManifold(b);
      if (manifold != nullptr) {
        std::vector<double> plus(ambient);
        manifold->Plus(b, step.data() + offset, plus.data());
        std::copy(plus.begin(), plus.end(), b);
      } else {
        for (int i = 0; i < ambient; ++i) b[i] += step[offset + i];
      }
      offset += tangent;
    }
  }
}

constexpr int kGaussNewtonIterations = 5;

// ---- Linear Gaussian problem ----------------------------------------------------------------

// r = Σ_b A_b x_b − c over R^3 blocks.
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(std::vector<Eigen::MatrixXd> A, Eigen::VectorXd c)
      : A_(std::move(A)), c_(std::move(c)) {
    for (const Eigen::MatrixXd& a : A_) mutable_parameter_block_sizes()->push_back(a.cols());
    set_num_residuals(static_cast<int>(c_.size()));
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::Map<Eigen::VectorXd> r(residuals, c_.size());
    r = -c_;
    for (size_t b = 0; b < A_.size(); ++b) {
      r += A_[b] * Eigen::Map<const Eigen::VectorXd>(parameters[b], A_[b].cols());
      if (jacobians != nullptr && jacobians[b] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            jacobians[b], A_[b].rows(), A_[b].cols()) = A_[b];
      }
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> A_;
  Eigen::VectorXd c_;
};

struct LinearTerm {
  std::vector<int> blocks;  // indices into the problem's blocks
  int rows = 0;
  std::vector<Eigen::MatrixXd> A;
  Eigen::VectorXd c;
};

// Blocks x0..x3 (x0 leaves). Residual rows per term are chosen so that each term alone may be
// rank deficient but the whole problem, and the terms touching x0, are full rank.
std::vector<LinearTerm> RandomLinearTerms(std::mt19937* rng) {
  const std::vector<std::pair<std::vector<int>, int>> layout = {
      {{0}, 3}, {{0, 1}, 4}, {{0, 2}, 3}, {{1, 2}, 4}, {{2, 3}, 3}, {{3}, 3}};
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<LinearTerm> terms;
  for (const auto& [blocks, rows] : layout) {
    LinearTerm t;
    t.blocks = blocks;
    t.rows = rows;
    for (size_t b = 0; b < blocks.size(); ++b) {
      Eigen::MatrixXd A(rows, static_cast<int>(kBlockSize));
      for (int i = 0; i < A.size(); ++i) A.data()[i] = n(*rng);
      t.A.push_back(A);
    }
    t.c = Eigen::VectorXd(rows);
    for (int i = 0; i < rows; ++i) t.c[i] = n(*rng);
    terms.push_back(std::move(t));
  }
  return terms;
}

TEST(Marginalize, LinearProblemGivesSchurComplementAndSameOptimum) {
  constexpr int kBlocks = 4;
  constexpr int kMarginalized = 0;
  constexpr double kInformationTolerance = 1e-10;  // relative: pure linear algebra
  constexpr double kOptimumTolerance = 1e-8;       // the brief's
  for (int seed = 0; seed < 5; ++seed) {
    std::mt19937 rng(100 + seed);
    const std::vector<LinearTerm> terms = RandomLinearTerms(&rng);
    const int dim = kBlocks * kBlockSize;

    // The full problem in closed form: x = argmin |A x − c|².
    int rows = 0;
    for (const LinearTerm& t : terms) rows += t.rows;
    Eigen::MatrixXd A_full = Eigen::MatrixXd::Zero(rows, dim);
    Eigen::VectorXd c_full(rows);
    int row = 0;
    for (const LinearTerm& t : terms) {
      for (size_t b = 0; b < t.blocks.size(); ++b) {
        A_full.block(row, t.blocks[b] * kBlockSize, t.rows, kBlockSize) = t.A[b];
      }
      c_full.segment(row, t.rows) = t.c;
      row += t.rows;
    }
    const Eigen::VectorXd x_full = A_full.colPivHouseholderQr().solve(c_full);

    // Ceres, with the blocks at arbitrary values (marginalization linearizes there; for a linear
    // problem the result must not depend on where).
    std::vector<Eigen::Vector3d> x(kBlocks);
    for (Eigen::Vector3d& b : x) b = Eigen::Vector3d::Random();
    ceres::Problem problem;
    std::vector<ceres::ResidualBlockId> ids, touching;
    for (const LinearTerm& t : terms) {
      std::vector<double*> blocks;
      for (int b : t.blocks) blocks.push_back(x[b].data());
      const ceres::ResidualBlockId id =
          problem.AddResidualBlock(new LinearResidual(t.A, t.c), nullptr, blocks);
      ids.push_back(id);
      if (std::count(t.blocks.begin(), t.blocks.end(), kMarginalized)) touching.push_back(id);
    }
    std::unique_ptr<LinearPriorCost> prior =
        Marginalize(&problem, touching, {x[kMarginalized].data()}, kEigenvalueFloor);
    ASSERT_NE(prior, nullptr);

    // The analytic Schur complement of the touching terms, blocks ordered as in the prior.
    std::vector<int> kept;  // block indices in the prior's order
    for (const PriorBlock& b : prior->blocks()) {
      EXPECT_FALSE(b.rotation);
      for (int i = 0; i < kBlocks; ++i) {
        if (b.parameters == x[i].data()) kept.push_back(i);
      }
    }
    ASSERT_EQ(kept.size(), 2u) << "x1 and x2 are the kept blocks the touching terms see";
    std::map<int, int> column;  // block -> column in [x0, kept...]
    column[kMarginalized] = 0;
    for (size_t i = 0; i < kept.size(); ++i) column[kept[i]] = static_cast<int>(i + 1) * kBlockSize;
    const int local_dim = static_cast<int>(1 + kept.size()) * kBlockSize;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(local_dim, local_dim);
    for (const LinearTerm& t : terms) {
      if (!std::count(t.blocks.begin(), t.blocks.end(), kMarginalized)) continue;
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(t.rows, local_dim);
      for (size_t b = 0; b < t.blocks.size(); ++b) {
        J.middleCols(column.at(t.blocks[b]), kBlockSize) = t.A[b];
      }
      H += J.transpose() * J;
    }
    const int m = kBlockSize, k = local_dim - kBlockSize;
    const Eigen::MatrixXd H_star =
        H.bottomRightCorner(k, k) -
        H.bottomLeftCorner(k, m) * H.topLeftCorner(m, m).inverse() * H.topRightCorner(m, k);

    // The prior's Jacobian is constant for R^3 blocks: read it by evaluating.
    std::vector<const double*> parameters;
    for (int b : kept) parameters.push_back(x[b].data());
    const int prior_rows = prior->num_residuals();
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(kept.size());
    std::vector<double*> jacobians;
    for (auto& j : J) {
      j.resize(prior_rows, kBlockSize);
      jacobians.push_back(j.data());
    }
    Eigen::VectorXd r(prior_rows);
    ASSERT_TRUE(prior->Evaluate(parameters.data(), r.data(), jacobians.data()));
    Eigen::MatrixXd J_star(prior_rows, k);
    for (size_t i = 0; i < kept.size(); ++i) J_star.middleCols(i * kBlockSize, kBlockSize) = J[i];
    EXPECT_LT(RelativeError(J_star.transpose() * J_star, H_star), kInformationTolerance)
        << "seed " << seed;

    // The reduced problem: the prior replaces the touching terms and x0.
    for (ceres::ResidualBlockId id : touching) problem.RemoveResidualBlock(id);
    problem.RemoveParameterBlock(x[kMarginalized].data());
    const std::vector<double*> prior_blocks = prior->parameter_blocks();
    // The problem owns its cost functions: hand the prior over.
    problem.AddResidualBlock(prior.release(), nullptr, prior_blocks);
    GaussNewton(&problem, kGaussNewtonIterations);
    for (int b = 0; b < kBlocks; ++b) {
      if (b == kMarginalized) continue;
      EXPECT_LT((x[b] - x_full.segment<3>(b * kBlockSize)).norm(), kOptimumTolerance)
          << "seed " << seed << " block " << b;
    }
  }
}

// Residuals that touch only the leaving block leave nothing to keep.
// A cost that cannot be evaluated anywhere (as a reprojection whose point is behind the camera).
class RefusingResidual final : public ceres::SizedCostFunction<2, 3, 3> {
 public:
  bool Evaluate(double const* const*, double*, double**) const override { return false; }
};

// Such a residual among those touching the leaving block is dropped: the prior is the one the
// other residuals give alone (the process goes on instead of aborting).
TEST(Marginalize, ResidualThatCannotBeEvaluatedIsDropped) {
  std::mt19937 rng(300);
  const std::vector<LinearTerm> terms = RandomLinearTerms(&rng);
  auto prior_information = [&](bool with_refusing) {
    std::vector<Eigen::Vector3d> x(4, Eigen::Vector3d::Zero());
    ceres::Problem problem;
    std::vector<ceres::ResidualBlockId> touching;
    for (const LinearTerm& t : terms) {
      std::vector<double*> blocks;
      for (int b : t.blocks) blocks.push_back(x[b].data());
      const ceres::ResidualBlockId id =
          problem.AddResidualBlock(new LinearResidual(t.A, t.c), nullptr, blocks);
      if (std::count(t.blocks.begin(), t.blocks.end(), 0)) touching.push_back(id);
    }
    if (with_refusing) {
      touching.push_back(
          problem.AddResidualBlock(new RefusingResidual, nullptr, x[0].data(), x[1].data()));
    }
    const std::unique_ptr<LinearPriorCost> prior =
        Marginalize(&problem, touching, {x[0].data()}, kEigenvalueFloor);
    EXPECT_NE(prior, nullptr);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(1, 1);
    if (prior == nullptr) return J;
    std::vector<const double*> parameters;
    int cols = 0;
    for (const PriorBlock& b : prior->blocks()) {
      parameters.push_back(b.parameters);
      cols += b.tangent_size();
    }
    J = Eigen::MatrixXd::Zero(prior->num_residuals(), cols);
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jb;
    std::vector<double*> jacobians;
    for (const PriorBlock& b : prior->blocks()) {
      Jb.emplace_back(prior->num_residuals(), b.ambient_size());
      jacobians.push_back(Jb.back().data());
    }
    Eigen::VectorXd r(prior->num_residuals());
    EXPECT_TRUE(prior->Evaluate(parameters.data(), r.data(), jacobians.data()));
    int col = 0;
    for (size_t b = 0; b < Jb.size(); ++b) {
      J.middleCols(col, Jb[b].cols()) = Jb[b];
      col += static_cast<int>(Jb[b].cols());
    }
    return Eigen::MatrixXd(J.transpose() * J);
  };
  const Eigen::MatrixXd expected = prior_information(false);
  const Eigen::MatrixXd with_refusing = prior_information(true);
  ASSERT_EQ(with_refusing.rows(), expected.rows());
  EXPECT_LT((with_refusing - expected).norm(), 1e-10 * expected.norm());
}

TEST(Marginalize, NothingToKeepGivesNoPrior) {
  Eigen::Vector3d x0 = Eigen::Vector3d::Random();
  ceres::Problem problem;
  const ceres::ResidualBlockId id = problem.AddResidualBlock(
      new LinearResidual({Eigen::MatrixXd::Identity(3, 3)}, Eigen::VectorXd::Ones(3)), nullptr,
      {x0.data()});
  EXPECT_EQ(Marginalize(&problem, {id}, {x0.data()}, kEigenvalueFloor), nullptr);
}

// ---- Nonlinear problem with rotations ------------------------------------------------------

constexpr double kSigmaRotation_rad = 0.02;
constexpr double kSigmaOffset_m = 0.05;
constexpr double kSigmaPoint_m = 0.1;

// θ(q ⊗ z⁻¹)/σ: an absolute orientation measurement.
struct UnaryRotation {
  template <typename T>
  bool operator()(const T* q, T* residual) const {
    const T z_inv[4] = {T(z[0]), T(-z[1]), T(-z[2]), T(-z[3])};
    T e[4];
    ceres::QuaternionProduct(q, z_inv, e);
    ceres::QuaternionToAngleAxis(e, residual);
    for (int i = 0; i < 3; ++i) residual[i] /= T(kSigmaRotation_rad);
    return true;
  }
  Eigen::Vector4d z;
};

// θ(q_b ⊗ q_a⁻¹ ⊗ z⁻¹)/σ: a relative orientation measurement.
struct RelativeRotation {
  template <typename T>
  bool operator()(const T* q_a, const T* q_b, T* residual) const {
    const T a_inv[4] = {q_a[0], -q_a[1], -q_a[2], -q_a[3]};
    const T z_inv[4] = {T(z[0]), T(-z[1]), T(-z[2]), T(-z[3])};
    T ba[4], e[4];
    ceres::QuaternionProduct(q_b, a_inv, ba);
    ceres::QuaternionProduct(ba, z_inv, e);
    ceres::QuaternionToAngleAxis(e, residual);
    for (int i = 0; i < 3; ++i) residual[i] /= T(kSigmaRotation_rad);
    return true;
  }
  Eigen::Vector4d z;
};

// (R(q)ᵀ (p_b − p_a) − z)/σ: p_b seen from the pose (p_a, q).
struct Offset {
  template <typename T>
  bool operator()(const T* q, const T* p_a, const T* p_b, T* residual) const {
    const T q_inv[4] = {q[0], -q[1], -q[2], -q[3]};
    const T d[3] = {p_b[0] - p_a[0], p_b[1] - p_a[1], p_b[2] - p_a[2]};
    T local[3];
    ceres::UnitQuaternionRotatePoint(q_inv, d, local);
    for (int i = 0; i < 3; ++i) residual[i] = (local[i] - T(z[i])) / T(kSigmaOffset_m);
    return true;
  }
  Eigen::Vector3d z;
};

struct UnaryPoint {
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = (p[i] - T(z[i])) / T(kSigmaPoint_m);
    return true;
  }
  Eigen::Vector3d z;
};

Eigen::Vector3d Noise(std::mt19937* rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
}

// The tangent-space Jacobian of one residual block with respect to every block in `order`
// (zero for blocks it does not touch), by central differences of r(x ⊞ δ).
Eigen::MatrixXd NumericTangentJacobian(ceres::Problem* problem, ceres::ResidualBlockId id,
                                       const std::vector<double*>& order,
                                       const std::set<double*>& rotations) {
  std::vector<double*> blocks;
  problem->GetParameterBlocksForResidualBlock(id, &blocks);
  const ceres::CostFunction* cost = problem->GetCostFunctionForResidualBlock(id);
  const int m = cost->num_residuals();
  int dim = 0;
  std::map<double*, int> offset;
  for (double* b : order) {
    offset[b] = dim;
    dim += kBlockSize;
  }
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, dim);
  WorldRotationManifold manifold;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const bool rotation = rotations.count(blocks[i]) > 0;
    const int ambient = rotation ? 4 : 3;
    const Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(blocks[i], ambient);
    const auto residual = [&](const Eigen::VectorXd& delta) {
      Eigen::VectorXd xi(ambient);
      if (rotation) {
        manifold.Plus(x0.data(), delta.data(), xi.data());
      } else {
        xi = x0 + delta;
      }
      std::vector<const double*> parameters;
      for (size_t j = 0; j < blocks.size(); ++j) parameters.push_back(j == i ? xi.data() : blocks[j]);
      Eigen::VectorXd r(m);
      cost->Evaluate(parameters.data(), r.data(), nullptr);
      return r;
    };
    J.middleCols(offset.at(blocks[i]), kBlockSize) =
        CentralDifferences(residual, Eigen::VectorXd::Zero(kBlockSize), kStep);
  }
  return J;
}

// Blocks q0 (leaving), q1 on WorldRotationManifold and p0, p1, p2 in R^3, with noisy
// measurements of a random truth: at the optimum the residuals are small but not zero, so the
// prior's r₀ (its gradient) matters, and the rotations make the problem mildly nonlinear.
TEST(Marginalize, RotationBlocksFullOptimumIsReducedOptimum) {
  constexpr double kInformationTolerance = 1e-6;  // relative: numerical Jacobians
  constexpr double kOptimumTolerance = 1e-6;      // the brief's
  constexpr double kStartPerturbation = 0.05;     // rad and m: the reduced solve's start offset
  WorldRotationManifold manifold;
  for (int seed = 0; seed < 5; ++seed) {
    std::mt19937 rng(200 + seed);
    // Truth, tens of degrees from the identity.
    const Eigen::Quaterniond q0_true = core::QuatFromRotationVector(Eigen::Vector3d::Random());
    const Eigen::Quaterniond q1_true = core::QuatFromRotationVector(Eigen::Vector3d::Random());
    const Eigen::Vector3d p_true[3] = {Eigen::Vector3d::Random(), Eigen::Vector3d::Random() * 2.0,
                                       Eigen::Vector3d::Random() * 2.0};
    const auto noisy_rotation = [&](const Eigen::Quaterniond& q) {
      return core::QuatToWxyz(core::QuatFromRotationVector(Noise(&rng, kSigmaRotation_rad)) * q);
    };

    ceres::Problem::Options options;
    options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(options);
    Eigen::Vector4d q0 = core::QuatToWxyz(q0_true), q1 = core::QuatToWxyz(q1_true);
    Eigen::Vector3d p[3] = {p_true[0], p_true[1], p_true[2]};
    problem.AddParameterBlock(q0.data(), 4, &manifold);
    problem.AddParameterBlock(q1.data(), 4, &manifold);
    const std::set<double*> rotations = {q0.data(), q1.data()};

    std::vector<ceres::ResidualBlockId> touching;  // the residuals of q0
    {
      auto* f = new UnaryRotation{noisy_rotation(q0_true)};
      touching.push_back(problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<UnaryRotation, 3, 4>(f), nullptr, q0.data()));
    }
    {
      auto* f = new RelativeRotation{noisy_rotation(q1_true * q0_true.conjugate())};
      touching.push_back(problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RelativeRotation, 3, 4, 4>(f), nullptr, q0.data(),
          q1.data()));
    }
    const auto add_offset = [&](Eigen::Vector4d* q, const Eigen::Quaterniond& q_true, int a,
                                int b) {
      auto* f = new Offset{q_true.conjugate() * (p_true[b] - p_true[a]) + Noise(&rng, kSigmaOffset_m)};
      return problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Offset, 3, 4, 3, 3>(f),
                                      nullptr, q->data(), p[a].data(), p[b].data());
    };
    touching.push_back(add_offset(&q0, q0_true, 0, 1));
    touching.push_back(add_offset(&q0, q0_true, 0, 2));
    add_offset(&q1, q1_true, 1, 2);
    {
      auto* f = new UnaryPoint{p_true[0] + Noise(&rng, kSigmaPoint_m)};
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<UnaryPoint, 3, 3>(f), nullptr,
                               p[0].data());
    }

    // The full optimum.
    const ceres::Solver::Summary full = SolveTightly(&problem);
    ASSERT_TRUE(full.IsSolutionUsable()) << full.BriefReport();
    GaussNewton(&problem, kGaussNewtonIterations);
    const Eigen::Vector4d q1_opt = q1;
    const Eigen::Vector3d p_opt[3] = {p[0], p[1], p[2]};

    std::unique_ptr<LinearPriorCost> prior =
        Marginalize(&problem, touching, {q0.data()}, kEigenvalueFloor);
    ASSERT_NE(prior, nullptr);
    std::vector<double*> kept = prior->parameter_blocks();
    ASSERT_EQ(kept.size(), 4u) << "q1, p0, p1, p2";
    for (const PriorBlock& b : prior->blocks()) {
      EXPECT_EQ(b.rotation, rotations.count(b.parameters) > 0);
    }

    // Information against the Schur complement of numerical tangent Jacobians at the optimum.
    std::vector<double*> order{q0.data()};
    order.insert(order.end(), kept.begin(), kept.end());
    const int dim = static_cast<int>(order.size()) * kBlockSize;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
    for (ceres::ResidualBlockId id : touching) {
      const Eigen::MatrixXd J = NumericTangentJacobian(&problem, id, order, rotations);
      H += J.transpose() * J;
    }
    const int m = kBlockSize, k = dim - kBlockSize;
    const Eigen::MatrixXd H_star =
        H.bottomRightCorner(k, k) -
        H.bottomLeftCorner(k, m) * H.topLeftCorner(m, m).inverse() * H.topRightCorner(m, k);
    // The prior's tangent Jacobian at its linearization point: ambient ones times PlusJacobian.
    std::vector<const double*> parameters(kept.begin(), kept.end());
    const int prior_rows = prior->num_residuals();
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(kept.size());
    std::vector<double*> jacobians;
    for (size_t i = 0; i < kept.size(); ++i) {
      J[i].resize(prior_rows, rotations.count(kept[i]) ? 4 : 3);
      jacobians.push_back(J[i].data());
    }
    Eigen::VectorXd r(prior_rows);
    ASSERT_TRUE(prior->Evaluate(parameters.data(), r.data(), jacobians.data()));
    Eigen::MatrixXd J_star(prior_rows, k);
    for (size_t i = 0; i < kept.size(); ++i) {
      if (rotations.count(kept[i])) {
        Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus_jacobian;
        manifold.PlusJacobian(kept[i], plus_jacobian.data());
        J_star.middleCols(i * kBlockSize, kBlockSize) = J[i] * plus_jacobian;
      } else {
        J_star.middleCols(i * kBlockSize, kBlockSize) = J[i];
      }
    }
    EXPECT_LT(RelativeError(J_star.transpose() * J_star, H_star), kInformationTolerance)
        << "seed " << seed;

    // The reduced problem, solved by Gauss-Newton from a start moved off the full optimum: it
    // must come back (the full optimum is the reduced problem's stationary point).
    for (ceres::ResidualBlockId id : touching) problem.RemoveResidualBlock(id);
    problem.RemoveParameterBlock(q0.data());
    problem.AddResidualBlock(prior.release(), nullptr, kept);
    const Eigen::Vector3d rotation_offset = Noise(&rng, kStartPerturbation);
    Eigen::Vector4d q1_start;
    manifold.Plus(q1.data(), rotation_offset.data(), q1_start.data());
    q1 = q1_start;
    for (Eigen::Vector3d& pi : p) pi += Noise(&rng, kStartPerturbation);
    GaussNewton(&problem, kGaussNewtonIterations);
    Eigen::Vector3d q1_error;
    manifold.Minus(q1.data(), q1_opt.data(), q1_error.data());
    EXPECT_LT(q1_error.norm(), kOptimumTolerance) << "seed " << seed;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT((p[i] - p_opt[i]).norm(), kOptimumTolerance) << "seed " << seed << " p" << i;
    }
  }
}

}  // namespace
}  // namespace mimic::backend::smoother
