// The typed EKF state: slices, adding (with cross-covariance from a Jacobian), removing
// (re-indexing), replacing a ray by a point, and P staying exactly symmetric and PSD through
// many random cycles, each checked against the dense formula.

#include "backend/ekf_state.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <map>
#include <random>

#include "backend/interface_state.h"
#include "core/rotation.h"

namespace mimic::backend {
namespace {

using L = InterfaceLayout;

constexpr double kDenseTolerance = 1e-12;  // relative, vs the dense reference
constexpr double kPsdTolerance = 1e-9;     // min eigenvalue >= −this · max eigenvalue

InterfaceSigmas SomeSigmas() {
  InterfaceSigmas s;
  s.position_m = 0.05;
  s.orientation_rad = 0.02;
  s.velocity_mps = 0.1;
  s.angular_velocity_radps = 0.1;
  s.accel_mps2 = 1.0;
  s.bias_mps2 = 0.1;
  return s;
}

EkfState MakeState() {
  InterfaceState s;
  s.p_WI_m = {0.1, 0.2, 0.3};
  s.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.2, -0.1, 0.3));
  return EkfState(s, InterfaceCovariance(s.q_WI, SomeSigmas()));
}

Eigen::MatrixXd RandomPsd(std::mt19937* rng, int size, double scale) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(size, size);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = g(*rng);
  return scale * A * A.transpose();
}

Eigen::MatrixXd RandomMatrix(std::mt19937* rng, int rows, int cols) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(rows, cols);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = g(*rng);
  return A;
}

void ExpectSymmetricPsd(const Eigen::MatrixXd& P, const std::string& label) {
  ASSERT_EQ(P, P.transpose()) << label << ": not exactly symmetric";
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues();
  EXPECT_GE(eig.minCoeff(), -kPsdTolerance * eig.maxCoeff()) << label;
}

TEST(EkfState, InterfaceSlicesFollowTheLayout) {
  const EkfState state = MakeState();
  EXPECT_EQ(state.dim(), L::kSize);
  EXPECT_EQ(state.num_features(), 0);
  EXPECT_EQ(state.p_WI().index(), L::kPosition);
  EXPECT_EQ(state.q_WI().index(), L::kOrientation);
  EXPECT_EQ(state.q_WI().size(), 4);
  EXPECT_EQ(state.v_W().index(), L::kVelocity);
  EXPECT_EQ(state.w_W().index(), L::kAngularVelocity);
  EXPECT_EQ(state.a_W().index(), L::kAcceleration);
  EXPECT_EQ(state.b_W().index(), L::kAccelBias);
  EXPECT_EQ(state.Value(state.p_WI()), Eigen::Vector3d(0.1, 0.2, 0.3));
  const Eigen::Quaterniond q = core::QuatFromRotationVector(Eigen::Vector3d(0.2, -0.1, 0.3));
  EXPECT_TRUE(state.Value(state.q_WI()).isApprox(core::QuatToWxyz(q), 1e-15));
  EXPECT_NEAR(state.Covariance(state.p_WI())(0, 0), 0.05 * 0.05, 1e-18);
  EXPECT_TRUE(state.interface_state().q_WI.isApprox(q, 1e-15));
}

TEST(EkfState, AddedVariableHasCovarianceJPJtPlusNAndCrossCovarianceJP) {
  EkfState state = MakeState();
  const Eigen::MatrixXd P0 = state.P();
  const Eigen::MatrixXd J_p = Eigen::MatrixXd::Identity(3, 3);
  Eigen::MatrixXd J_q(3, 4);
  J_q << 1, 2, 3, 4, 0, 1, 0, 1, 2, 0, 0, 1;
  const Eigen::Matrix3d N = 0.3 * Eigen::Matrix3d::Identity();
  const auto y = state.AddPointFeature({1.0, 2.0, 3.0}, {{&state.p_WI(), J_p}, {&state.q_WI(), J_q}}, N);
  EXPECT_EQ(y->index(), L::kSize);
  EXPECT_EQ(state.dim(), L::kSize + 3);
  EXPECT_FALSE(y->known());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, L::kSize);
  J.middleCols(L::kPosition, 3) = J_p;
  J.middleCols(L::kOrientation, 4) = J_q;
  EXPECT_TRUE(Eigen::MatrixXd(state.Covariance(*y)).isApprox(J * P0 * J.transpose() + N, 1e-14));
  EXPECT_TRUE(Eigen::MatrixXd(state.P().bottomLeftCorner(3, L::kSize)).isApprox(J * P0, 1e-14));
  EXPECT_EQ(state.P().topLeftCorner(L::kSize, L::kSize), P0);
  EXPECT_EQ(state.Value(*y), Eigen::Vector3d(1.0, 2.0, 3.0));
  ExpectSymmetricPsd(state.P(), "after add");
}

TEST(EkfState, KnownPointsAreIndependentWithTheirOwnSigma) {
  EkfState state = MakeState();
  const auto fixed = state.AddKnownPoint({0.61, 0.455, 2.0}, 0.0);
  const auto loose = state.AddKnownPoint({-0.61, 0.455, 2.0}, 1e-3);
  EXPECT_TRUE(fixed->known());
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*fixed)), Eigen::MatrixXd::Zero(3, 3));
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*loose)), 1e-6 * Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*fixed, state.p_WI())), Eigen::MatrixXd::Zero(3, 3));
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*loose, *fixed)), Eigen::MatrixXd::Zero(3, 3));
}

// The point drift (ProcessNoiseOptions::sigma_point_drift_m_per_sqrt_s): only the unknown
// points' diagonal blocks grow, by exactly the variance; known points, rays, the interface and
// every cross covariance stay as they were.
TEST(EkfState, PointFeatureNoiseGrowsOnlyTheUnknownPointsOwnBlocks) {
  EkfState state = MakeState();
  const auto known = state.AddKnownPoint({0.61, 0.455, 2.0}, 1e-3);
  const Eigen::Matrix3d N = 0.3 * Eigen::Matrix3d::Identity();
  const auto point = state.AddPointFeature({1.0, 2.0, 3.0}, {{&state.p_WI(), Eigen::MatrixXd::Identity(3, 3)}}, N);
  RayFeature::Vector ray_value;
  ray_value << 0.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  const auto ray = state.AddRayFeature(ray_value, {{&state.p_WI(), Eigen::MatrixXd::Identity(6, 3)}},
                                       0.01 * Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::MatrixXd P0 = state.P();
  constexpr double kVariance_m2 = 2.5e-5;
  state.AddPointFeatureNoise(kVariance_m2);
  Eigen::MatrixXd expected = P0;
  expected.block<3, 3>(point->index(), point->index()) += kVariance_m2 * Eigen::Matrix3d::Identity();
  EXPECT_EQ(state.P(), expected);
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*known)), Eigen::MatrixXd(P0.block(known->index(), known->index(), 3, 3)));
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*ray)), Eigen::MatrixXd(P0.block(ray->index(), ray->index(), 6, 6)));
  state.AddPointFeatureNoise(0.0);
  EXPECT_EQ(state.P(), expected);
}

TEST(EkfState, SensorAlignmentIsIndependentAndNotAFeature) {
  EkfState state = MakeState();
  const auto point = state.AddKnownPoint(Eigen::Vector3d(1.0, 2.0, 3.0), 0.01);
  const Eigen::Matrix3d P_dtheta = Eigen::Vector3d(1e-4, 4e-4, 1e-4).asDiagonal();
  const auto alignment = state.AddSensorAlignment(Eigen::Vector3d::Zero(), P_dtheta);
  EXPECT_EQ(state.num_features(), 1);
  EXPECT_EQ(state.dim(), L::kSize + 3 + 3);
  EXPECT_EQ(state.Covariance(*alignment), P_dtheta);
  EXPECT_TRUE(state.Covariance(*alignment, state.q_WI()).isZero(0.0));
  ExpectSymmetricPsd(state.P(), "after adding the alignment");
  EXPECT_DEATH(state.AddSensorAlignment(Eigen::Vector3d::Zero(), P_dtheta), "already has");
  state.Remove(*alignment);
  EXPECT_EQ(state.num_features(), 1);
  EXPECT_EQ(state.dim(), L::kSize + 3);
  EXPECT_EQ(state.Value(*point), Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(EkfState, RemovingReindexesTheVariablesBehind) {
  EkfState state = MakeState();
  std::mt19937 rng(5);
  std::vector<std::shared_ptr<PointFeature>> points;
  for (int i = 0; i < 4; ++i) {
    points.push_back(state.AddPointFeature(Eigen::Vector3d::Constant(i),
                                           {{&state.p_WI(), RandomMatrix(&rng, 3, 3)}},
                                           RandomPsd(&rng, 3, 0.1)));
  }
  const auto ray = state.AddRayFeature(RayFeature::Make({0, 0, 0}, {0, 0, 1}),
                                       {{&state.q_WI(), RandomMatrix(&rng, 6, 4)}},
                                       RandomPsd(&rng, 6, 0.01));
  const Eigen::MatrixXd P_3_ray = state.Covariance(*points[3], *ray);
  const Eigen::MatrixXd P_0_3 = state.Covariance(*points[0], *points[3]);
  const RayFeature::Vector ray_value = state.Value(*ray);
  state.Remove(*points[1]);
  EXPECT_EQ(points[1]->index(), -1);
  EXPECT_FALSE(state.Contains(*points[1]));
  EXPECT_EQ(points[0]->index(), L::kSize);
  EXPECT_EQ(points[2]->index(), L::kSize + 3);
  EXPECT_EQ(points[3]->index(), L::kSize + 6);
  EXPECT_EQ(ray->index(), L::kSize + 9);
  EXPECT_EQ(state.dim(), L::kSize + 15);
  EXPECT_EQ(state.num_features(), 4);
  EXPECT_EQ(state.Value(*points[3]), Eigen::Vector3d::Constant(3));
  EXPECT_EQ(state.Value(*ray), ray_value);
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*points[3], *ray)), P_3_ray);
  EXPECT_EQ(Eigen::MatrixXd(state.Covariance(*points[0], *points[3])), P_0_3);
}

TEST(EkfState, ReplaceRayByPointAddsTheDepthUncertaintyAlongTheRay) {
  EkfState state = MakeState();
  std::mt19937 rng(9);
  const Eigen::Vector3d r(0.1, 0.2, 0.3);
  const Eigen::Vector3d h = Eigen::Vector3d(0.2, -0.1, 1.0).normalized();
  const auto ray = state.AddRayFeature(RayFeature::Make(r, h),
                                       {{&state.p_WI(), RandomMatrix(&rng, 6, 3)}},
                                       RandomPsd(&rng, 6, 0.01));
  const auto other = state.AddKnownPoint({1, 1, 1}, 0.01);
  const Eigen::MatrixXd P_rr = state.Covariance(*ray);
  const Eigen::MatrixXd P_r_pose = state.Covariance(*ray, state.p_WI());
  const RayFeature::Vector ray_value = state.Value(*ray);
  const double depth = 2.5, sigma_depth = 0.4;
  const auto point = state.ReplaceRayByPoint(*ray, depth, sigma_depth);
  EXPECT_FALSE(state.Contains(*ray));
  EXPECT_EQ(other->index(), L::kSize);  // moved forward into the ray's place
  EXPECT_EQ(point->index(), L::kSize + 3);
  const Eigen::Vector3d h_state = RayFeature::Direction(ray_value);
  EXPECT_TRUE(state.Value(*point).isApprox(RayFeature::Origin(ray_value) + depth * h_state, 1e-15));
  const Eigen::Matrix<double, 3, 6> J = RayFeature::dPointAtDepth_dRay(depth);
  const Eigen::Matrix3d expected =
      J * P_rr * J.transpose() + sigma_depth * sigma_depth * h_state * h_state.transpose();
  EXPECT_TRUE(Eigen::MatrixXd(state.Covariance(*point)).isApprox(expected, 1e-14));
  EXPECT_TRUE(Eigen::MatrixXd(state.Covariance(*point, state.p_WI())).isApprox(J * P_r_pose, 1e-14));
  ExpectSymmetricPsd(state.P(), "after replace");
}

TEST(EkfState, RayDirectionsAreKeptUnit) {
  EkfState state = MakeState();
  const auto ray = state.AddRayFeature(RayFeature::Make({0, 0, 0}, {0, 0, 1.2}), {},
                                       0.01 * Eigen::Matrix<double, 6, 6>::Identity());
  EXPECT_NEAR(RayFeature::Direction(state.Value(*ray)).norm(), 1.0, 1e-15);
  // The radial part of the direction's covariance is gone.
  const Eigen::Matrix3d P_hh = state.P().block<3, 3>(ray->index() + RayFeature::kDirectionOffset,
                                                     ray->index() + RayFeature::kDirectionOffset);
  EXPECT_LT((P_hh * Eigen::Vector3d::UnitZ()).norm(), 1e-18);
}

TEST(EkfState, InterfaceVariablesCannotBeRemoved) {
  EkfState state = MakeState();
  EXPECT_DEATH(state.Remove(state.p_WI()), "interface");
}

TEST(EkfState, ForeignVariablesAreRejected) {
  EkfState a = MakeState();
  EkfState b = MakeState();
  const auto y = a.AddKnownPoint({1, 2, 3}, 0.0);
  EXPECT_DEATH(b.Value(*y), "not in this state");
  EXPECT_DEATH(b.AddPointFeature({0, 0, 0}, {{y.get(), Eigen::MatrixXd::Identity(3, 3)}},
                                 Eigen::Matrix3d::Identity()),
               "not in this state");
}

// ---- Random cycles against the dense formulas -------------------------------------------------

// The dense J (k x n) of blocks.
Eigen::MatrixXd DenseJacobian(const std::vector<JacobianBlock>& blocks, int rows, int n) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, n);
  for (const auto& b : blocks) J.middleCols(b.variable->index(), b.variable->size()) += b.J;
  return J;
}

// Removes rows/cols [i, i+k).
Eigen::MatrixXd WithoutSlice(const Eigen::MatrixXd& P, int i, int k) {
  const int n = static_cast<int>(P.rows());
  std::vector<int> keep;
  for (int r = 0; r < n; ++r) {
    if (r < i || r >= i + k) keep.push_back(r);
  }
  Eigen::MatrixXd out(keep.size(), keep.size());
  for (size_t a = 0; a < keep.size(); ++a) {
    for (size_t b = 0; b < keep.size(); ++b) out(a, b) = P(keep[a], keep[b]);
  }
  return out;
}

TEST(EkfState, RandomAddRemoveReplaceCyclesKeepPSymmetricPsdAndMatchDense) {
  EkfState state = MakeState();
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> op_dist(0, 5);
  std::vector<std::shared_ptr<Variable>> features;
  // The value each feature must keep (checked after every operation).
  std::map<const Variable*, Eigen::VectorXd> values;
  constexpr int kCycles = 400;
  int adds = 0, removes = 0, replaces = 0;
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    const Eigen::MatrixXd P0 = state.P();
    const int n = state.dim();
    // Grow to about kMaxFeatures, then keep the map size there (the dense references and the
    // eigenvalue check are O(n³)).
    constexpr size_t kMaxFeatures = 15;
    int op = features.empty() ? 0 : op_dist(rng);
    if (features.size() > kMaxFeatures && op <= 2) op = 3;
    const std::string label = "cycle " + std::to_string(cycle) + " op " + std::to_string(op);
    if (op <= 2 || features.size() < 3) {
      // Add a point (op 0, 1) or a ray (op 2) depending on 1-3 random existing variables.
      const bool add_ray = op == 2;
      const int k = add_ray ? 6 : 3;
      std::vector<JacobianBlock> blocks;
      std::uniform_int_distribution<int> var_dist(0, static_cast<int>(state.variables().size()) - 1);
      const int num_blocks = 1 + cycle % 3;
      for (int b = 0; b < num_blocks; ++b) {
        const Variable* v = state.variables()[var_dist(rng)].get();
        blocks.push_back({v, RandomMatrix(&rng, k, v->size())});
      }
      const Eigen::MatrixXd N = RandomPsd(&rng, k, 0.01);
      const Eigen::MatrixXd J = DenseJacobian(blocks, k, n);
      std::shared_ptr<Variable> added;
      if (add_ray) {
        // A unit direction, so that the renormalization is the identity on the value.
        const Eigen::Vector3d h = RandomMatrix(&rng, 3, 1).normalized();
        auto ray = state.AddRayFeature(RayFeature::Make(RandomMatrix(&rng, 3, 1), h), blocks, N);
        values[ray.get()] = state.Value(*ray);
        added = ray;
        // The renormalization projects the direction's block: compare before it, through the
        // same congruence.
        Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n + k, n + k);
        const int d = n + RayFeature::kDirectionOffset;
        T.block(d, d, 3, 3) = Eigen::Matrix3d::Identity() - h * h.transpose();
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + k, n);
        A.topRows(n).setIdentity();
        A.bottomRows(k) = J;
        Eigen::MatrixXd Nfull = Eigen::MatrixXd::Zero(n + k, n + k);
        Nfull.bottomRightCorner(k, k) = N;
        const Eigen::MatrixXd P_ref = T * (A * P0 * A.transpose() + Nfull) * T.transpose();
        EXPECT_LT((state.P() - P_ref).norm(), kDenseTolerance * P_ref.norm()) << label;
      } else {
        auto point = state.AddPointFeature(RandomMatrix(&rng, 3, 1), blocks, N);
        values[point.get()] = state.Value(*point);
        added = point;
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + k, n);
        A.topRows(n).setIdentity();
        A.bottomRows(k) = J;
        Eigen::MatrixXd P_ref = A * P0 * A.transpose();
        P_ref.bottomRightCorner(k, k) += N;
        EXPECT_LT((state.P() - P_ref).norm(), kDenseTolerance * P_ref.norm()) << label;
      }
      features.push_back(added);
      ++adds;
    } else if (op <= 4) {
      std::uniform_int_distribution<int> pick(0, static_cast<int>(features.size()) - 1);
      const int which = pick(rng);
      const std::shared_ptr<Variable> victim = features[which];
      const int i = victim->index(), k = victim->size();
      state.Remove(*victim);
      values.erase(victim.get());
      features.erase(features.begin() + which);
      EXPECT_EQ(state.P(), WithoutSlice(P0, i, k)) << label;
      ++removes;
    } else {
      std::vector<int> rays;
      for (size_t f = 0; f < features.size(); ++f) {
        if (dynamic_cast<RayFeature*>(features[f].get()) != nullptr) rays.push_back(f);
      }
      if (rays.empty()) continue;
      const int which = rays[cycle % rays.size()];
      const auto ray = std::static_pointer_cast<RayFeature>(features[which]);
      const int i = ray->index();
      const RayFeature::Vector value = state.Value(*ray);
      const double depth = 0.5 + (cycle % 10) * 0.4, sigma = 0.1 * depth;
      const auto point = state.ReplaceRayByPoint(*ray, depth, sigma);
      // Dense: append y = r + λh (J on the ray's columns), then drop the ray.
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 3, n);
      A.topRows(n).setIdentity();
      A.block(n, i, 3, 6) = RayFeature::dPointAtDepth_dRay(depth);
      Eigen::MatrixXd P_aug = A * P0 * A.transpose();
      const Eigen::Vector3d h = RayFeature::Direction(value);
      P_aug.bottomRightCorner(3, 3) += sigma * sigma * h * h.transpose();
      const Eigen::MatrixXd P_ref = WithoutSlice(P_aug, i, 6);
      EXPECT_LT((state.P() - P_ref).norm(), kDenseTolerance * P_ref.norm()) << label;
      values.erase(ray.get());
      values[point.get()] = state.Value(*point);
      features.erase(features.begin() + which);
      features.push_back(point);
      ++replaces;
    }
    ExpectSymmetricPsd(state.P(), label);
    // Every slice still holds its own value, and the slices tile the state exactly.
    int expected_index = 0;
    for (const auto& v : state.variables()) {
      EXPECT_EQ(v->index(), expected_index) << label << " " << v->name();
      expected_index += v->size();
    }
    EXPECT_EQ(expected_index, state.dim()) << label;
    for (const auto& [var, value] : values) {
      EXPECT_EQ(state.x().segment(var->index(), var->size()), value) << label;
    }
    if (HasFailure()) break;
  }
  std::cout << adds << " adds, " << removes << " removes, " << replaces << " replacements\n";
  EXPECT_GT(adds, 50);
  EXPECT_GT(removes, 50);
  EXPECT_GT(replaces, 20);
}

}  // namespace
}  // namespace mimic::backend
