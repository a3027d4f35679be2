// Armesto's motion model: the analytic F = ∂f/∂x and G = ∂f/∂n against central differences,
// the prediction's covariance against a dense (19 + 3N)² reference, and the rate-independent
// discretization of the process noise.

#include "backend/motion_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "backend/ekf_predict.h"
#include "backend/ekf_state.h"
#include "core/config.h"
#include "core/error.h"
#include "core/rotation.h"
#include "tests/test_data.h"
#include "tests/numeric_diff.h"

namespace mimic::backend {
namespace {

using test::CentralDifferences;
using test::RelativeError;

using L = InterfaceLayout;

constexpr double kJacobianTolerance = 1e-6;  // relative (Frobenius) error vs central differences
constexpr double kDifferenceStep = 1e-6;
constexpr double kCameraPeriod_s = 1.0 / 30.0;
constexpr int kRandomTrials = 50;

Eigen::Vector3d UniformVector(std::mt19937* rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

InterfaceState RandomInterface(std::mt19937* rng) {
  InterfaceState s;
  s.p_WI_m = UniformVector(rng, 2.0);
  s.q_WI = core::QuatFromRotationVector(UniformVector(rng, 2.0));
  s.v_W_mps = UniformVector(rng, 1.5);
  s.w_W_radps = UniformVector(rng, 3.0);
  s.a_W_mps2 = UniformVector(rng, 5.0);
  s.b_W_mps2 = UniformVector(rng, 0.2);
  return s;
}

// Five-point central differences, O(h⁴): lets a larger step keep the rounding error small
// relative to the tiny blocks (Δt³/6 ≈ 2e-8 at 200 Hz).
template <typename Function>
Eigen::MatrixXd FivePointDifferences(Function f, const Eigen::VectorXd& x0, double step) {
  const Eigen::VectorXd f0 = f(x0);
  Eigen::MatrixXd J(f0.size(), x0.size());
  for (int i = 0; i < x0.size(); ++i) {
    Eigen::VectorXd p1 = x0, p2 = x0, m1 = x0, m2 = x0;
    p1[i] += step;
    p2[i] += 2 * step;
    m1[i] -= step;
    m2[i] -= 2 * step;
    J.col(i) = (8.0 * (f(p1) - f(m1)) - (f(p2) - f(m2))) / (12.0 * step);
  }
  return J;
}

// The whole F and G vs standard central differences (the acceptance criterion).
void ExpectJacobiansMatch(const InterfaceVector& x, double dt_s, const std::string& label,
                          double* worst_F = nullptr, double* worst_G = nullptr) {
  InterfaceMatrix F;
  InterfaceNoiseJacobian G;
  ArmestoJacobians(x, dt_s, &F, &G);
  const auto f_of_x = [&](const Eigen::VectorXd& xi) -> Eigen::VectorXd {
    return ArmestoPropagate(xi, ProcessNoiseVector::Zero(), dt_s);
  };
  const auto f_of_n = [&](const Eigen::VectorXd& n) -> Eigen::VectorXd {
    return ArmestoPropagate(x, n, dt_s);
  };
  const double error_F = RelativeError(F, CentralDifferences(f_of_x, x, kDifferenceStep));
  const double error_G =
      RelativeError(G, CentralDifferences(f_of_n, ProcessNoiseVector::Zero(), kDifferenceStep));
  EXPECT_LT(error_F, kJacobianTolerance) << label;
  EXPECT_LT(error_G, kJacobianTolerance) << label;
  if (worst_F != nullptr) *worst_F = std::max(*worst_F, error_F);
  if (worst_G != nullptr) *worst_G = std::max(*worst_G, error_G);
}

// Every block of F and G on its own, so a small block cannot hide behind a large one. At
// p = 0 (F's position column is the identity whatever p is), with five-point differences: the
// rounding of p' + (tiny term) would otherwise swamp the Δt³ blocks.
void ExpectEveryBlockMatches(InterfaceVector x, double dt_s, const std::string& label) {
  constexpr double kBlockStep = 1e-3;
  x.segment<3>(L::kPosition).setZero();
  InterfaceMatrix F;
  InterfaceNoiseJacobian G;
  ArmestoJacobians(x, dt_s, &F, &G);
  const Eigen::MatrixXd F_num = FivePointDifferences(
      [&](const Eigen::VectorXd& xi) -> Eigen::VectorXd {
        return ArmestoPropagate(xi, ProcessNoiseVector::Zero(), dt_s);
      },
      x, kBlockStep);
  const Eigen::MatrixXd G_num = FivePointDifferences(
      [&](const Eigen::VectorXd& n) -> Eigen::VectorXd { return ArmestoPropagate(x, n, dt_s); },
      ProcessNoiseVector::Zero(), kBlockStep);
  const int rows[] = {L::kPosition, L::kOrientation, L::kVelocity, L::kAngularVelocity,
                      L::kAcceleration, L::kAccelBias, L::kSize};
  const int noise_cols[] = {ProcessNoiseLayout::kJerk, ProcessNoiseLayout::kAngularAccel,
                            ProcessNoiseLayout::kBiasRate, ProcessNoiseLayout::kSize};
  const auto check = [&](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
    if (b.norm() == 0.0) {
      EXPECT_EQ(a.norm(), 0.0) << label << " " << what;
    } else {
      EXPECT_LT(RelativeError(a, b), kJacobianTolerance) << label << " " << what << "\n" << a
                                                         << "\nnumeric\n" << b;
    }
  };
  for (int r = 0; r < 6; ++r) {
    const int nr = rows[r + 1] - rows[r];
    for (int c = 0; c < 6; ++c) {
      const int nc = rows[c + 1] - rows[c];
      check(F.block(rows[r], rows[c], nr, nc), F_num.block(rows[r], rows[c], nr, nc),
            "F block " + std::to_string(r) + "," + std::to_string(c));
    }
    for (int c = 0; c < 3; ++c) {
      const int nc = noise_cols[c + 1] - noise_cols[c];
      check(G.block(rows[r], noise_cols[c], nr, nc), G_num.block(rows[r], noise_cols[c], nr, nc),
            "G block " + std::to_string(r) + "," + std::to_string(c));
    }
  }
}

TEST(ArmestoJacobians, MatchCentralDifferencesAtRandomStates) {
  std::mt19937 rng(7);
  const double steps_s[] = {kCameraPeriod_s, 1.0 / 200.0, 0.25};
  double worst_F = 0.0, worst_G = 0.0;
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const InterfaceVector x = RandomInterface(&rng).ToVector();
    for (double dt : steps_s) {
      const std::string label = "trial " + std::to_string(trial) + " dt " + std::to_string(dt);
      ExpectJacobiansMatch(x, dt, label, &worst_F, &worst_G);
      ExpectEveryBlockMatches(x, dt, label);
    }
  }
  std::cout << "worst relative error vs central differences: F " << worst_F << ", G " << worst_G
            << "\n";
}

TEST(ArmestoJacobians, MatchCentralDifferencesAtZeroAngularVelocity) {
  std::mt19937 rng(11);
  double worst_F = 0.0, worst_G = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    InterfaceState s = RandomInterface(&rng);
    s.w_W_radps.setZero();
    const std::string label = "w = 0, trial " + std::to_string(trial);
    ExpectJacobiansMatch(s.ToVector(), kCameraPeriod_s, label, &worst_F, &worst_G);
    ExpectEveryBlockMatches(s.ToVector(), kCameraPeriod_s, label);
  }
  // And everything at rest at the identity.
  ExpectJacobiansMatch(InterfaceState().ToVector(), kCameraPeriod_s, "rest", &worst_F, &worst_G);
  std::cout << "at w = 0, worst relative error: F " << worst_F << ", G " << worst_G << "\n";
}

TEST(ArmestoPropagate, IsThePapersModel) {
  // Spot values written out by hand from the paper's equations.
  InterfaceState s;
  s.p_WI_m = {1.0, 2.0, 3.0};
  s.v_W_mps = {0.5, 0.0, -0.5};
  s.w_W_radps = {0.0, 0.3, 0.0};
  s.a_W_mps2 = {0.0, 0.0, 1.0};
  const double dt = 0.1;
  ProcessNoiseVector n = ProcessNoiseVector::Zero();
  n.segment<3>(ProcessNoiseLayout::kJerk) = Eigen::Vector3d(1.0, 0.0, 0.0);
  n.segment<3>(ProcessNoiseLayout::kAngularAccel) = Eigen::Vector3d(0.0, 0.0, 2.0);
  n.segment<3>(ProcessNoiseLayout::kBiasRate) = Eigen::Vector3d(0.0, 0.01, 0.0);
  const InterfaceState out = InterfaceState::FromVector(ArmestoPropagate(s.ToVector(), n, dt));
  const Eigen::Vector3d j(1.0, 0.0, 0.0), alpha(0.0, 0.0, 2.0);
  const Eigen::Vector3d a_dot = j + alpha.cross(s.v_W_mps) + s.w_W_radps.cross(s.a_W_mps2);
  EXPECT_TRUE(out.p_WI_m.isApprox(s.p_WI_m + s.v_W_mps * dt + dt * dt / 2 * s.a_W_mps2 +
                                  dt * dt * dt / 6 * a_dot));
  EXPECT_TRUE(out.v_W_mps.isApprox(s.v_W_mps + s.a_W_mps2 * dt + dt * dt / 2 * a_dot));
  EXPECT_TRUE(out.w_W_radps.isApprox(s.w_W_radps + alpha * dt));
  EXPECT_TRUE(out.a_W_mps2.isApprox(s.a_W_mps2 + a_dot * dt));
  EXPECT_TRUE(out.b_W_mps2.isApprox(Eigen::Vector3d(0.0, 0.001, 0.0)));
  // ω in W composes on the left: q' = q(ωΔt + Δt²/2 ᾱ) ⊗ q.
  const Eigen::Quaterniond expected_q =
      core::QuatFromRotationVector(s.w_W_radps * dt + dt * dt / 2 * alpha) * s.q_WI;
  EXPECT_TRUE(out.q_WI.isApprox(expected_q));
}

TEST(ArmestoPropagate, RotatesAboutTheWorldAxis) {
  // Interface yawed by 90° about y^W, spinning about y^W: the spin stays about y^W (left
  // composition), and the optical axis keeps turning toward +x^W (the user's left).
  InterfaceState s;
  s.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.0, M_PI / 4, 0.0));
  s.w_W_radps = {0.0, M_PI / 4, 0.0};
  const InterfaceState out =
      InterfaceState::FromVector(ArmestoPropagate(s.ToVector(), ProcessNoiseVector::Zero(), 1.0));
  const Eigen::Vector3d z_axis_W = out.q_WI * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(z_axis_W.isApprox(Eigen::Vector3d::UnitX(), 1e-12)) << z_axis_W.transpose();
}

// ---- Prediction of the whole state ---------------------------------------------------------

InterfaceSigmas BootstrapSigmas() {
  InterfaceSigmas s;
  s.position_m = 0.01;
  s.orientation_rad = 0.01;
  s.velocity_mps = 0.1;
  s.angular_velocity_radps = 0.1;
  s.accel_mps2 = 1.0;
  s.bias_mps2 = 0.1;
  return s;
}

InterfaceState MovingInterface() {
  InterfaceState s;
  s.p_WI_m = {0.1, -0.2, 0.3};
  s.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.1, 0.4, -0.2));
  s.v_W_mps = {0.3, 0.0, 0.2};
  s.w_W_radps = {0.2, 0.5, -0.1};
  s.a_W_mps2 = {0.5, 0.0, -0.3};
  s.b_W_mps2 = {0.01, -0.02, 0.0};
  return s;
}

TEST(Predict, EqualsTheDenseEkfPrediction) {
  const InterfaceState s = MovingInterface();
  EkfState state(s, InterfaceCovariance(s.q_WI, BootstrapSigmas()));
  // Features correlated with the pose.
  std::mt19937 rng(3);
  for (int i = 0; i < 5; ++i) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, 3);
    Eigen::MatrixXd Jq = Eigen::MatrixXd::Random(3, 4);
    state.AddPointFeature(UniformVector(&rng, 3.0), {{&state.p_WI(), J}, {&state.q_WI(), Jq}},
                          0.01 * Eigen::Matrix3d::Identity());
  }
  const Eigen::MatrixXd P0 = state.P();
  const Eigen::VectorXd x0 = state.x();
  const int n = state.dim();
  const ProcessNoiseOptions noise;
  const double dt = kCameraPeriod_s;
  ASSERT_EQ(Predict(noise, dt, &state), EkfStatus::kOk);

  // Dense reference: x_I' = normalize(f), F_full = diag(T F, I), Q_full = diag(T G Q Gᵀ Tᵀ, 0).
  InterfaceMatrix F;
  InterfaceNoiseJacobian G;
  ArmestoJacobians(x0.head<L::kSize>(), dt, &F, &G);
  InterfaceVector f = ArmestoPropagate(x0.head<L::kSize>(), ProcessNoiseVector::Zero(), dt);
  const Eigen::Matrix4d T = core::NormalizationJacobian(f.segment<4>(L::kOrientation));
  f.segment<4>(L::kOrientation).normalize();
  Eigen::MatrixXd F_full = Eigen::MatrixXd::Identity(n, n);
  F_full.topLeftCorner<L::kSize, L::kSize>() = F;
  F_full.block(L::kOrientation, 0, 4, n) = T * F_full.block(L::kOrientation, 0, 4, n);
  InterfaceNoiseJacobian G_t = G;
  G_t.middleRows<4>(L::kOrientation) = T * G.middleRows<4>(L::kOrientation);
  Eigen::MatrixXd Q_full = Eigen::MatrixXd::Zero(n, n);
  Q_full.topLeftCorner<L::kSize, L::kSize>() =
      G_t * ProcessNoiseCovariance(noise, dt) * G_t.transpose();
  const Eigen::MatrixXd P_ref = F_full * P0 * F_full.transpose() + Q_full;

  EXPECT_LT((state.x().head<L::kSize>() - f).norm(), 1e-14);
  EXPECT_EQ(state.x().tail(n - L::kSize), x0.tail(n - L::kSize));
  EXPECT_LT((state.P() - P_ref).norm() / P_ref.norm(), 1e-13);
  // The map block is not touched at all, and P stays exactly symmetric.
  EXPECT_EQ(state.P().bottomRightCorner(n - L::kSize, n - L::kSize),
            P0.bottomRightCorner(n - L::kSize, n - L::kSize));
  EXPECT_EQ(state.P(), state.P().transpose());
  // The quaternion is unit and its covariance has no radial part.
  const Eigen::Vector4d q = state.Value(state.q_WI());
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_LT((state.Covariance(state.q_WI()) * q).norm(), 1e-15);
}

// With sigma_point_drift_m_per_sqrt_s the map block grows by σ² dt on each point's diagonal,
// and nothing else changes against the static-map prediction.
TEST(Predict, PointDriftAddsSigmaSquaredDtToEachPoint) {
  const InterfaceState s = MovingInterface();
  EkfState static_map(s, InterfaceCovariance(s.q_WI, BootstrapSigmas()));
  EkfState drifting(s, InterfaceCovariance(s.q_WI, BootstrapSigmas()));
  std::mt19937 rng(4);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d y = UniformVector(&rng, 3.0);
    const Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, 3);
    for (EkfState* state : {&static_map, &drifting}) {
      state->AddPointFeature(y, {{&state->p_WI(), J}}, 0.01 * Eigen::Matrix3d::Identity());
    }
  }
  ASSERT_EQ(static_map.P(), drifting.P());
  ProcessNoiseOptions noise;
  ASSERT_EQ(Predict(noise, kCameraPeriod_s, &static_map), EkfStatus::kOk);
  noise.sigma_point_drift_m_per_sqrt_s = 0.01;
  ASSERT_EQ(Predict(noise, kCameraPeriod_s, &drifting), EkfStatus::kOk);
  const Eigen::MatrixXd delta = drifting.P() - static_map.P();
  const int n = drifting.dim();
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(n, n);
  expected.bottomRightCorner(n - L::kSize, n - L::kSize).diagonal().setConstant(1e-4 * kCameraPeriod_s);
  EXPECT_LT((delta - expected).norm(), 1e-15);  // rounding of P (entries ~1e-2)
}

TEST(Predict, RejectsBadTimeSteps) {
  const InterfaceState s = MovingInterface();
  EkfState state(s, InterfaceCovariance(s.q_WI, BootstrapSigmas()));
  const Eigen::VectorXd x0 = state.x();
  const Eigen::MatrixXd P0 = state.P();
  const ProcessNoiseOptions noise;
  EXPECT_EQ(Predict(noise, -0.01, &state), EkfStatus::kInvalidTimeStep);
  EXPECT_EQ(Predict(noise, std::nan(""), &state), EkfStatus::kInvalidTimeStep);
  EXPECT_EQ(Predict(noise, INFINITY, &state), EkfStatus::kInvalidTimeStep);
  EXPECT_EQ(Predict(noise, 0.0, &state), EkfStatus::kOk);
  EXPECT_EQ(state.x(), x0);
  EXPECT_EQ(state.P(), P0);
}

// ---- Discretization --------------------------------------------------------------------------

Eigen::MatrixXd PredictInSteps(const InterfaceState& s, const InterfaceMatrix& P0,
                               const ProcessNoiseOptions& noise, double total_s, int steps) {
  EkfState state(s, P0);
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(Predict(noise, total_s / steps, &state), EkfStatus::kOk);
  }
  return state.P();
}

// Relative difference of two covariances' diagonals, worst element.
double WorstDiagonalRatio(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  double worst = 0.0;
  for (int i = 0; i < A.rows(); ++i) {
    if (B(i, i) == 0.0 && A(i, i) == 0.0) continue;
    worst = std::max(worst, std::abs(A(i, i) - B(i, i)) / B(i, i));
  }
  return worst;
}

TEST(ProcessNoise, OneCameraPeriodInOneStepOrSevenSubStepsGivesTheSameCovariance) {
  const InterfaceState s = MovingInterface();
  const InterfaceMatrix P0 = InterfaceCovariance(s.q_WI, BootstrapSigmas());
  const ProcessNoiseOptions noise;  // the paper's
  const Eigen::MatrixXd one = PredictInSteps(s, P0, noise, kCameraPeriod_s, 1);
  const Eigen::MatrixXd seven = PredictInSteps(s, P0, noise, kCameraPeriod_s, 7);
  const double worst = WorstDiagonalRatio(seven, one);
  const double whole = (seven - one).norm() / one.norm();
  std::cout << "1 vs 7 sub-steps: worst relative difference of a variance " << worst
            << ", of the whole P (Frobenius) " << whole << "\n";
  // The worst element is an orientation variance (6 %): see the next test for why it cannot be 0.
  EXPECT_LT(worst, 0.07);
  EXPECT_LT(whole, 0.01);
  // The paths with first-order noise (ω ← ω + ᾱΔt, a ← a + jΔt, b ← b + b̄'Δt) are exact.
  const auto block = [](const Eigen::MatrixXd& P, int at) { return P.block<3, 3>(at, at); };
  EXPECT_LT((block(seven, L::kAngularVelocity) - block(one, L::kAngularVelocity)).norm() /
                block(one, L::kAngularVelocity).norm(), 1e-12);
  EXPECT_LT((block(seven, L::kAccelBias) - block(one, L::kAccelBias)).norm() /
                block(one, L::kAccelBias).norm(), 1e-12);
}

TEST(ProcessNoise, HeldNoiseLeavesOnlyTheSecondOrderOrientationTermStepDependent) {
  // Pure noise (P0 = 0) at rest: θ = Σ_k (ω_k δ + δ²/2 ᾱ_k) over M steps of δ = T/M, with
  // Var(ᾱ) = σ² Δt₀/δ, gives Var(θ) = σ² Δt₀ T³ (1/3 − 1/(12 M²)): T³/4 in one step (the
  // paper's), approaching the continuous-time T³/3 as M grows. The ω variance is exact.
  const InterfaceState rest;
  const ProcessNoiseOptions noise;
  const double T = kCameraPeriod_s;
  const Eigen::MatrixXd one = PredictInSteps(rest, InterfaceMatrix::Zero(), noise, T, 1);
  const Eigen::MatrixXd seven = PredictInSteps(rest, InterfaceMatrix::Zero(), noise, T, 7);
  const int qx = L::kOrientation + 1;  // at q = 1, δq_xyz = δθ/2
  const double sigma2 = noise.sigma_angular_accel_radps2 * noise.sigma_angular_accel_radps2;
  const auto theta_variance = [&](int M) {
    return sigma2 * noise.nominal_period_s * T * T * T * (1.0 / 3.0 - 1.0 / (12.0 * M * M));
  };
  EXPECT_NEAR(one(qx, qx) / (theta_variance(1) / 4.0), 1.0, 1e-12);
  EXPECT_NEAR(seven(qx, qx) / (theta_variance(7) / 4.0), 1.0, 1e-12);
  EXPECT_NEAR(seven(L::kAngularVelocity, L::kAngularVelocity) /
                  one(L::kAngularVelocity, L::kAngularVelocity), 1.0, 1e-12);
}

TEST(ProcessNoise, WithoutTheRateScalingSubStepsWouldShrinkTheNoise) {
  // The paper's Q used per step at any rate: the angular-velocity variance grown in 1/30 s
  // would be 7 times smaller with 7 sub-steps (Δt² per step). The scaling removes that.
  const InterfaceState s;
  const InterfaceMatrix P0 = InterfaceMatrix::Zero();
  ProcessNoiseOptions per_step;  // nominal period = the sub-step: no scaling
  per_step.nominal_period_s = kCameraPeriod_s / 7;
  const ProcessNoiseOptions scaled;
  const double one = PredictInSteps(s, P0, scaled, kCameraPeriod_s, 1)(L::kAngularVelocity,
                                                                        L::kAngularVelocity);
  const double seven_unscaled = PredictInSteps(s, P0, per_step, kCameraPeriod_s, 7)(
      L::kAngularVelocity, L::kAngularVelocity);
  const double seven_scaled = PredictInSteps(s, P0, scaled, kCameraPeriod_s, 7)(
      L::kAngularVelocity, L::kAngularVelocity);
  const double sigma = scaled.sigma_angular_accel_radps2;
  EXPECT_NEAR(one, sigma * sigma * kCameraPeriod_s * kCameraPeriod_s, 1e-12);  // the paper's
  EXPECT_NEAR(seven_scaled / one, 1.0, 1e-12);
  EXPECT_NEAR(seven_unscaled / one, 1.0 / 7.0, 1e-12);
}

TEST(ProcessNoise, IsThePapersAtTheNominalPeriodAndScalesInversely) {
  const ProcessNoiseOptions noise;
  const ProcessNoiseMatrix Q = ProcessNoiseCovariance(noise, kCameraPeriod_s);
  EXPECT_DOUBLE_EQ(Q(0, 0), 36.0);
  EXPECT_DOUBLE_EQ(Q(4, 4), 81.0);
  EXPECT_DOUBLE_EQ(Q(8, 8), 1e-10);
  EXPECT_EQ(Q(0, 1), 0.0);
  const ProcessNoiseMatrix Q_fast = ProcessNoiseCovariance(noise, kCameraPeriod_s / 4);
  EXPECT_NEAR(Q_fast(3, 3), 4 * 81.0, 1e-9);
}

TEST(ProcessNoise, NominalPeriodIsConfigured) {
  const core::ConfigFile paper = core::ConfigFile::Open("configs/paper.yaml");  // cwd = repo root
  const FilterOptions options = LoadFilterOptions(paper.Root().Section("filter"));
  EXPECT_EQ(options.process.nominal_period_s, 1.0 / 30.0);
  EXPECT_EQ(options.process.nominal_period_s, ProcessNoiseOptions().nominal_period_s);

  test::ScopedTempDir dir("nominal_period");
  const auto load = [&](const std::string& value) {
    const std::string path = dir.Join("filter.yaml");
    std::ofstream(path) << "%YAML:1.0\nfilter:\n  process_noise:\n    nominal_period_s: " << value
                        << "\n";
    return LoadFilterOptions(core::ConfigFile::Open(path).Root().Section("filter"));
  };
  EXPECT_EQ(load("0.005").process.nominal_period_s, 0.005);
  EXPECT_THROW(load("0.0"), core::Error);
  EXPECT_THROW(load("-0.1"), core::Error);
}

}  // namespace
}  // namespace mimic::backend
