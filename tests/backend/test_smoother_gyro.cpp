// The smoother's gyroscope residual and the pieces the yaw-only alignment needs, checked against
// truth:
// - PreintegrateGyro against the closed-form rotation of a rate that is linear in time about a
//   fixed axis, and its covariance against a Monte Carlo estimate of noisy samples;
// - MakeGyroCost's Jacobians in the tangent space against central differences, and its value
//   (zero at truth, the whitened rotation error elsewhere);
// - the feed hands the smoother the gyro's rates turned into I;
// - LinearPriorCost on a block some of whose components a SubsetManifold holds, and
//   Marginalize on such a block (its reduced optimum is the full problem's);
// - core::RotationAboutVertical against a search over the yaw angle;
// - the monitor's pose NEES under the filter's joint 6x6 covariance (cross terms included).

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "backend/smoother/consistency_monitor.h"
#include "backend/smoother/gyro_preintegration.h"
#include "backend/smoother/linear_prior.h"
#include "backend/smoother/marginalization.h"
#include "backend/smoother/residuals.h"
#include "backend/smoother/rotation_manifold.h"
#include "backend/smoother/smoother_feed.h"
#include "core/rotation.h"
#include "tests/backend/smoother_test_util.h"

namespace mimic::backend::smoother {
namespace {

using namespace test_util;  // NOLINT: the shared helpers of smoother_test_util.h

constexpr int kTrials = 20;
constexpr core::Timestamp_ns kSamplePeriod_ns = 5'000'000;  // 200 Hz, imu0's rate
constexpr double kSigmaGyro_radps = 0.05;                    // configs/paper.yaml's R_w

// Rates w(t) = (a + b t) n in I at 200 Hz from t = 0 to t_end (inclusive), t in seconds.
std::vector<RateSample> LinearRateAboutAxis(const Eigen::Vector3d& n, double a, double b,
                                            core::Timestamp_ns t_end_ns) {
  std::vector<RateSample> samples;
  for (core::Timestamp_ns t = 0; t <= t_end_ns; t += kSamplePeriod_ns) {
    const double t_s = core::NanosecondsToSeconds(t);
    samples.push_back({t, (a + b * t_s) * n});
  }
  return samples;
}

// ---- PreintegrateGyro -----------------------------------------------------------------------

// About a fixed axis the rotations commute, so ΔR = Exp(n ∫ w dt) with ∫ (a + b t) dt =
// a T + b (t_j² − t_i²)/2, which the trapezoid integrates exactly for a linear rate, also
// between samples (t_i, t_j off the sample grid).
TEST(PreintegrateGyro, ExactForLinearRateAboutFixedAxis) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
  const double a = 0.7, b = -1.3;  // rad/s, rad/s²
  const std::vector<RateSample> samples = LinearRateAboutAxis(n, a, b, 500'000'000);
  const core::Timestamp_ns t_i = 12'300'000, t_j = 431'700'000;  // between samples
  const PreintegratedRotation p = PreintegrateGyro(samples, t_i, t_j, kSigmaGyro_radps);
  const double ti = core::NanosecondsToSeconds(t_i), tj = core::NanosecondsToSeconds(t_j);
  const double angle = a * (tj - ti) + 0.5 * b * (tj * tj - ti * ti);
  const Eigen::Quaterniond expected = core::QuatFromRotationVector(angle * n);
  EXPECT_LT(core::RotationVectorFromQuat(p.dq_I * expected.conjugate()).norm(), 1e-12);
  EXPECT_NEAR(p.dt_s, tj - ti, 1e-15);
}

// With independent N(0, σ²) noise on each axis of each sample, the rotation vector of
// ΔR_noisy ⊗ ΔR_true⁻¹ has the covariance PreintegrateGyro reports.
TEST(PreintegrateGyro, CovarianceMatchesMonteCarlo) {
  std::mt19937 rng(71);
  std::normal_distribution<double> noise(0.0, kSigmaGyro_radps);
  const Eigen::Vector3d n = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  const std::vector<RateSample> truth = LinearRateAboutAxis(n, 0.5, 2.0, 200'000'000);
  const core::Timestamp_ns t_i = 2'000'000, t_j = 151'000'000;  // ~0.15 s, a keyframe interval
  const PreintegratedRotation exact = PreintegrateGyro(truth, t_i, t_j, kSigmaGyro_radps);
  constexpr int kDraws = 4000;
  Eigen::Matrix3d sample_covariance = Eigen::Matrix3d::Zero();
  for (int d = 0; d < kDraws; ++d) {
    std::vector<RateSample> noisy = truth;
    for (RateSample& s : noisy) s.w_I_radps += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const PreintegratedRotation p = PreintegrateGyro(noisy, t_i, t_j, kSigmaGyro_radps);
    const Eigen::Vector3d e = core::RotationVectorFromQuat(p.dq_I * exact.dq_I.conjugate());
    sample_covariance += e * e.transpose() / kDraws;
  }
  // 4000 draws: the variance estimate is within ±2.2 % (1σ); 8 % is about 3.6σ.
  EXPECT_LT(RelativeError(sample_covariance, exact.covariance_rad2), 0.08)
      << "Monte Carlo\n" << sample_covariance << "\nreported\n" << exact.covariance_rad2;
}

// ---- Gyro cost ------------------------------------------------------------------------------

TEST(GyroCost, TangentJacobiansMatchNumericalDerivatives) {
  std::mt19937 rng(72);
  for (int trial = 0; trial < kTrials; ++trial) {
    PreintegratedRotation p;
    p.dq_I = RandomRotation(&rng);
    p.covariance_rad2 = 1e-6 * Eigen::Matrix3d::Identity() + 1e-7 * Eigen::Matrix3d::Ones();
    const auto cost = MakeGyroCost(p);
    // Poses tens of degrees from agreeing with the gyro, so the error is not near identity.
    const Eigen::VectorXd q_i = Wxyz(RandomRotation(&rng));
    const Eigen::VectorXd q_j = Wxyz(core::QuatFromWxyz(q_i) * p.dq_I * RandomRotation(&rng));
    ExpectTangentJacobiansMatch(*cost, {q_i, q_j}, {true, true}, "trial " + std::to_string(trial));
  }
}

// Zero when q_j = q_i ⊗ ΔR; for q_j = q_i ⊗ ΔR ⊗ q(e) it is L⁻¹ e (the error in I_j).
TEST(GyroCost, ZeroAtTruthAndWhitenedErrorInLaterFrame) {
  std::mt19937 rng(73);
  for (int trial = 0; trial < kTrials; ++trial) {
    PreintegratedRotation p;
    p.dq_I = RandomRotation(&rng);
    const Eigen::Vector3d sigma(1e-3, 2e-3, 4e-3);
    p.covariance_rad2 = sigma.cwiseProduct(sigma).asDiagonal();
    const auto cost = MakeGyroCost(p);
    const Eigen::Quaterniond q_i = RandomRotation(&rng);
    Eigen::VectorXd a = Wxyz(q_i), b = Wxyz(q_i * p.dq_I);
    std::vector<const double*> parameters{a.data(), b.data()};
    Eigen::Vector3d r;
    ASSERT_TRUE(cost->Evaluate(parameters.data(), r.data(), nullptr));
    EXPECT_LT(r.norm(), 1e-9) << "trial " << trial;
    const Eigen::Vector3d e = UniformVector(&rng, 0.01);
    b = Wxyz(q_i * p.dq_I * core::QuatFromRotationVector(e));
    parameters = {a.data(), b.data()};
    ASSERT_TRUE(cost->Evaluate(parameters.data(), r.data(), nullptr));
    EXPECT_LT((r - e.cwiseQuotient(sigma)).norm(), 1e-9) << "trial " << trial;
  }
}

// ---- SmootherFeed: the gyro in I ------------------------------------------------------------

TEST(SmootherFeed, KeyframesCarryTheGyroRatesInTheInterfaceFrame) {
  KeyframeSelectionOptions every_frame{0.0, 0.0, 0.0};
  const Eigen::Quaterniond q_IS = core::QuatFromRotationVector(Eigen::Vector3d(0.2, -1.1, 0.4));
  SmootherFeed feed(every_frame, q_IS, /*use_orientation=*/false, /*use_accelerometer=*/false,
                    /*use_gyroscope=*/true, /*max_pending_keyframes=*/0);
  feed.SetAlignment(Eigen::Quaterniond::Identity());
  FeedFrame frame;
  frame.frame = 0;
  frame.t_ns = 0;
  ASSERT_EQ(feed.AddFrame(frame).size(), 1u);
  const Eigen::Vector3d w_S(0.3, -0.2, 0.9);
  for (core::Timestamp_ns t = kSamplePeriod_ns; t <= 30 * kSamplePeriod_ns; t += kSamplePeriod_ns) {
    feed.AddInertial({t, w_S, Eigen::Vector3d::Zero()});
  }
  frame.frame = 1;
  frame.t_ns = 20 * kSamplePeriod_ns;
  const std::vector<KeyframeInput> ready = feed.AddFrame(frame);
  ASSERT_EQ(ready.size(), 1u);
  const KeyframeInput* k = &ready.front();
  ASSERT_EQ(k->gyro.size(), 20u);  // the samples up to the keyframe
  for (const RateSample& s : k->gyro) EXPECT_LT((s.w_I_radps - q_IS * w_S).norm(), 1e-15);
  EXPECT_EQ(k->gyro.back().t_ns, frame.t_ns);
}

// ---- A prior and a marginalization on a SubsetManifold block ---------------------------------

// r = r₀ + J Bᵀ (x − x̄): the held components do not enter, and the ambient Jacobian is J Bᵀ.
TEST(LinearPriorCost, TangentBasisSelectsTheFreeComponents) {
  std::mt19937 rng(74);
  Eigen::Vector3d x_block;
  PriorBlock block;
  block.parameters = x_block.data();
  block.linearization_point = UniformVector(&rng, 1.0);
  block.tangent_basis = Eigen::Vector3d::UnitY();  // only y is free (a yaw-only δθ)
  const Eigen::Vector2d J_col(2.0, -3.0);
  const Eigen::Vector2d r0(0.5, 0.25);
  const LinearPriorCost cost({block}, Eigen::MatrixXd(J_col), r0);
  ASSERT_EQ(cost.parameter_block_sizes()[0], 3);
  const Eigen::Vector3d dx = UniformVector(&rng, 1.0);
  x_block = block.linearization_point + dx;
  const double* parameters[] = {x_block.data()};
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 3, Eigen::RowMajor> J;
  double* jacobians[] = {J.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
  EXPECT_LT((r - (r0 + J_col * dx.y())).norm(), 1e-14);
  Eigen::Matrix<double, 2, 3> expected = Eigen::Matrix<double, 2, 3>::Zero();
  expected.col(1) = J_col;
  EXPECT_LT((J - expected).norm(), 1e-15);
}

// A quadratic problem over x (3, its x and z held by a SubsetManifold) and y (2): after
// marginalizing y into a prior, solving for x alone gives the full problem's optimum for x.
struct QuadraticTerm {
  template <typename T>
  bool operator()(const T* x, const T* y, T* r) const {
    for (int i = 0; i < 2; ++i) {
      r[i] = T(a(i, 0)) * x[0] + T(a(i, 1)) * x[1] + T(a(i, 2)) * x[2] + T(b(i, 0)) * y[0] +
             T(b(i, 1)) * y[1] - T(c(i));
    }
    return true;
  }
  Eigen::Matrix<double, 2, 3> a;
  Eigen::Matrix2d b;
  Eigen::Vector2d c;
};

TEST(Marginalize, SubsetManifoldBlockKeepsFullOptimum) {
  std::mt19937 rng(75);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<QuadraticTerm> terms(4);
  for (QuadraticTerm& t : terms) {
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 3; ++j) t.a(i, j) = g(rng);
      for (int j = 0; j < 2; ++j) t.b(i, j) = g(rng);
      t.c(i) = g(rng);
    }
  }
  const Eigen::Vector3d x_start(0.3, -0.1, 0.7);
  auto build = [&](ceres::Problem* problem, double* x, double* y,
                   std::vector<ceres::ResidualBlockId>* ids) {
    for (const QuadraticTerm& t : terms) {
      ids->push_back(problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<QuadraticTerm, 2, 3, 2>(new QuadraticTerm(t)), nullptr, x, y));
    }
    problem->SetManifold(x, new ceres::SubsetManifold(3, {0, 2}));
  };
  ceres::Solver::Options options;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;

  Eigen::Vector3d x_full = x_start;
  Eigen::Vector2d y_full = Eigen::Vector2d::Zero();
  {
    ceres::Problem problem;
    std::vector<ceres::ResidualBlockId> ids;
    build(&problem, x_full.data(), y_full.data(), &ids);
    ceres::Solve(options, &problem, &summary);
  }
  Eigen::Vector3d x_reduced = x_start;
  Eigen::Vector2d y = Eigen::Vector2d::Zero();
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> ids;
  build(&problem, x_reduced.data(), y.data(), &ids);
  std::unique_ptr<LinearPriorCost> prior = Marginalize(&problem, ids, {y.data()}, 1e-12);
  ASSERT_NE(prior, nullptr);
  ASSERT_EQ(prior->blocks().size(), 1u);
  EXPECT_EQ(prior->blocks()[0].tangent_size(), 1);
  ceres::Problem reduced;
  reduced.AddResidualBlock(prior.release(), nullptr, x_reduced.data());
  reduced.SetManifold(x_reduced.data(), new ceres::SubsetManifold(3, {0, 2}));
  ceres::Solve(options, &reduced, &summary);
  EXPECT_NEAR(x_reduced.y(), x_full.y(), 1e-9);
  EXPECT_EQ(x_reduced.x(), x_start.x());  // held
  EXPECT_EQ(x_reduced.z(), x_start.z());
}

// ---- RotationAboutVertical ------------------------------------------------------------------

TEST(RotationAboutVertical, MaximizesTheChordalAgreementOverTheYaw) {
  std::mt19937 rng(76);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Quaterniond q = RandomRotation(&rng);
    const Eigen::Quaterniond yaw = core::RotationAboutVertical(q);
    const Eigen::Vector3d axis = core::RotationVectorFromQuat(yaw);
    EXPECT_LT(std::abs(axis.x()) + std::abs(axis.z()), 1e-12);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const double best = (yaw.toRotationMatrix().transpose() * R).trace();
    for (int k = 0; k < 3600; ++k) {
      const double psi = -M_PI + k * (2.0 * M_PI / 3600.0);
      const Eigen::Matrix3d R_y = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitY()).toRotationMatrix();
      EXPECT_LE((R_y.transpose() * R).trace(), best + 1e-12) << "trial " << trial << " psi " << psi;
    }
  }
  // A rotation about the vertical is its own.
  const Eigen::Quaterniond pure(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()));
  EXPECT_LT(core::RotationVectorFromQuat(core::RotationAboutVertical(pure) * pure.conjugate()).norm(), 1e-15);
}

// ---- The monitor's pose NEES under the joint covariance -------------------------------------

// Differences drawn from a 6x6 covariance with strong position-orientation correlation (as
// heading and sideways position have) average 6 under the joint covariance; the block diagonal
// would misjudge them.
TEST(ConsistencyMonitor, PoseNeesUsesTheCrossCovariance) {
  std::mt19937 rng(77);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix<double, 6, 6> A;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) A(i, j) = g(rng);
  }
  Eigen::Matrix<double, 6, 6> P = 1e-4 * (A * A.transpose() + 0.05 * Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::Matrix<double, 6, 6> L = P.llt().matrixL();
  ConsistencyOptions options;
  ConsistencyMonitor monitor(options, StartPriorOptions{}.sigma_focal_scale);
  constexpr int kDraws = 4000;
  double mean = 0.0;
  for (int d = 0; d < kDraws; ++d) {
    Eigen::Matrix<double, 6, 1> n;
    for (int i = 0; i < 6; ++i) n[i] = g(rng);
    const Eigen::Matrix<double, 6, 1> dx = L * n;
    SettledKeyframe s;
    s.input.frame = d;
    s.input.t_ns = d * 100'000'000LL;
    s.input.filter.q_WI = RandomRotation(&rng);
    s.input.filter.P_p_W_m2 = P.topLeftCorner<3, 3>();
    s.input.filter.P_p_theta_W = P.topRightCorner<3, 3>();
    s.input.filter.P_theta_W_rad2 = P.bottomRightCorner<3, 3>();
    s.estimate.p_WI_m = s.input.filter.p_WI_m + dx.head<3>();
    s.estimate.q_WI = core::QuatFromRotationVector(dx.tail<3>()) * s.input.filter.q_WI;
    const ConsistencyReport r = monitor.Add(s);
    const double expected = n.squaredNorm();  // dxᵀ P⁻¹ dx
    ASSERT_NEAR(r.pose_nees, expected, 1e-6 * (1.0 + expected)) << "draw " << d;
    mean += r.pose_nees / kDraws;
  }
  EXPECT_NEAR(mean, 6.0, 0.25);  // χ²(6): σ of the mean √(12/4000) = 0.055
}

}  // namespace
}  // namespace mimic::backend::smoother
