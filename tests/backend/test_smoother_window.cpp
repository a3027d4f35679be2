// The sliding-window smoother, the consistency monitor and the keyframe feed against a
// simulated ground truth:
// - a synthetic scene (random points 2-5 m in front, four known features defining W) seen
//   through EuRoC's distorted camera along a smooth 6 s trajectory, with keyframes every
//   0.15 s, noisy projections, noisy orientation readings and 200 Hz accelerometer samples;
//   the filter's inputs are the truth perturbed by draws from their stated covariance;
// - the settled keyframes and points must be much closer to the truth than the inputs;
// - the monitor must call that filter consistent, and the same filter stating a covariance
//   100x too small inconsistent within one NEES window;
// - SmootherFeed's keyframe selection by time and parallax on hand-built frames.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "backend/accel_measurement.h"
#include "backend/smoother/consistency_monitor.h"
#include "backend/smoother/keyframe_input.h"
#include "backend/smoother/sliding_window_smoother.h"
#include "backend/smoother/smoother_feed.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"
#include "core/rotation.h"
#include "tests/backend/calibration_truth.h"
#include "tests/test_calibrations.h"

namespace mimic::backend::smoother {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// ---- The simulation -------------------------------------------------------------------------

constexpr double kDuration_s = 6.0;
constexpr core::Timestamp_ns kKeyframePeriod_ns = 150'000'000;  // 0.15 s
constexpr core::Timestamp_ns kAccelPeriod_ns = 5'000'000;       // 200 Hz
constexpr int kUnknownPoints = 40;
constexpr int kKnownPoints = 4;  // held fixed: they define W (position, scale and heading)
constexpr double kMinDepth_m = 2.0, kMaxDepth_m = 5.0;
// Points are spawned at pixels in the central part of the first view so that most stay in view
// as the camera moves; observations need a margin from the border (the filter's patches do).
constexpr double kSpawnBorderFraction = 0.2;
constexpr double kImageMargin_px = 10.0;
constexpr int kMinVisiblePoints = 15;  // a sanity bound on the simulated views

// Simulated noise; the smoother's options are set to the same values.
constexpr double kSigmaPixel_px = 0.5;
constexpr double kSigmaAccel_mps2 = 0.1;
constexpr double kSigmaGyro_radps = 0.03;  // per 200 Hz sample, as imu0's noise density gives
// The true body rate by central differences of TrueOrientation over ±kRateStep_s (error
// O(step²), far below the gyro noise).
constexpr double kRateStep_s = 1e-5;
constexpr double kGravity_mps2 = 9.81;

// The filter's errors (one sigma per axis), which its stated covariance matches.
constexpr double kSigmaFilterPosition_m = 0.02;
constexpr double kSigmaFilterOrientation_rad = 0.5 * kDegToRad;
constexpr double kSigmaFilterVelocity_mps = 0.05;
// The points' errors are drawn independently of the measurements, so the smoother's own point
// error (about 1.4 cm per axis here) adds to its difference from the filter instead of being
// part of it, as it would be for a real filter (whose error f − x splits into the smoother's
// s − x and an uncorrelated f − s, so cov(f − s) = P_f − P_s). The pooled NEES over ~1000
// degrees of freedom has only ~10 % headroom below its 0.99 quantile, so the filter's point
// sigma is chosen large enough for that excess to be ~2 %: 10 cm.
constexpr double kSigmaFilterPoint_m = 0.10;

// The camera path: each coordinate a sinusoid (amplitude, angular frequency, phase), so that
// velocity and acceleration are known in closed form. About half a metre of travel and
// rotations of ±7-17° about every axis.
struct Sinusoid {
  double amplitude, omega, phase;
  double At(double t) const { return amplitude * std::sin(omega * t + phase); }
  double Rate(double t) const { return amplitude * omega * std::cos(omega * t + phase); }
  double Accel(double t) const { return -amplitude * omega * omega * std::sin(omega * t + phase); }
};
constexpr Sinusoid kPosition[3] = {{0.40, 0.9, 0.0}, {0.20, 1.3, 0.5}, {0.30, 0.7, 1.0}};
constexpr Sinusoid kRotation[3] = {{0.12, 0.8, 0.0}, {0.30, 0.6, 0.4}, {0.20, 1.0, 0.2}};

Eigen::Vector3d EvaluateAxes(const Sinusoid (&s)[3], double t, double (Sinusoid::*f)(double) const) {
  return Eigen::Vector3d((s[0].*f)(t), (s[1].*f)(t), (s[2].*f)(t));
}
Eigen::Vector3d TruePosition(double t) { return EvaluateAxes(kPosition, t, &Sinusoid::At); }
Eigen::Vector3d TrueVelocity(double t) { return EvaluateAxes(kPosition, t, &Sinusoid::Rate); }
Eigen::Vector3d TrueAcceleration(double t) { return EvaluateAxes(kPosition, t, &Sinusoid::Accel); }
Eigen::Quaterniond TrueOrientation(double t) {
  return core::QuatFromRotationVector(EvaluateAxes(kRotation, t, &Sinusoid::At));
}
const Eigen::Vector3d kTrueBias_W(0.03, -0.02, 0.04);  // m/s², within the start prior's 0.1

Eigen::Vector3d Gaussian3(std::mt19937* rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
}

struct TruePoint {
  int id = 0;
  Eigen::Vector3d p_W;
  bool known = false;
};

struct Simulation {
  std::vector<TruePoint> points;
  std::vector<KeyframeInput> keyframes;
  std::vector<Eigen::Vector3d> true_p_WI;
  std::vector<Eigen::Quaterniond> true_q_WI;
};

// Everything random is drawn from `seed`; `covariance_scale` scales the covariances the filter
// states (1: matching its errors; 0.01: overconfident) without changing the errors themselves.
// The images are formed by `imaging_camera` when given (a calibration fault: the smoother is
// told `camera`), else by `camera`.
Simulation Simulate(const core::CameraModel& camera, const SmootherOptions& options,
                    double covariance_scale, unsigned seed,
                    const core::CameraModel* imaging_camera = nullptr) {
  const core::CameraModel& imaging = imaging_camera != nullptr ? *imaging_camera : camera;
  std::mt19937 rng(seed);
  Simulation sim;
  // Points: random pixels of the first view, random depths.
  const Eigen::Vector3d p0 = TruePosition(0.0);
  const Eigen::Quaterniond q0 = TrueOrientation(0.0);
  std::uniform_real_distribution<double> u(kSpawnBorderFraction * camera.width_px(),
                                           (1.0 - kSpawnBorderFraction) * camera.width_px());
  std::uniform_real_distribution<double> v(kSpawnBorderFraction * camera.height_px(),
                                           (1.0 - kSpawnBorderFraction) * camera.height_px());
  std::uniform_real_distribution<double> depth(kMinDepth_m, kMaxDepth_m);
  for (int i = 0; i < kKnownPoints + kUnknownPoints; ++i) {
    TruePoint p;
    p.id = i;
    p.known = i < kKnownPoints;
    p.p_W = p0 + q0 * (camera.Unproject(Eigen::Vector2d(u(rng), v(rng))) * depth(rng));
    sim.points.push_back(p);
  }

  // The accelerometer, once for the whole run (a sample on a keyframe belongs to both
  // intervals, with the same noise): s = a − g + b + n (alignment exact, δθ = 0).
  const Eigen::Vector3d g_W = GravityInWorld(kGravity_mps2);
  std::vector<WorldAccelSample> accel;
  std::vector<RateSample> gyro;  // ω^I = rotation vector of q(t − h)⁻¹ q(t + h) / 2h, plus noise
  for (core::Timestamp_ns t = 0; core::NanosecondsToSeconds(t) <= kDuration_s; t += kAccelPeriod_ns) {
    const double t_s = core::NanosecondsToSeconds(t);
    accel.push_back({t, TrueAcceleration(t_s) - g_W + kTrueBias_W + Gaussian3(&rng, kSigmaAccel_mps2)});
    const Eigen::Vector3d w_I = core::RotationVectorFromQuat(
                                    TrueOrientation(t_s - kRateStep_s).conjugate() *
                                    TrueOrientation(t_s + kRateStep_s)) /
                                (2.0 * kRateStep_s);
    gyro.push_back({t, w_I + Gaussian3(&rng, kSigmaGyro_radps)});
  }

  const double stated_p = covariance_scale * kSigmaFilterPosition_m * kSigmaFilterPosition_m;
  const double stated_theta =
      covariance_scale * kSigmaFilterOrientation_rad * kSigmaFilterOrientation_rad;
  const double stated_point = covariance_scale * kSigmaFilterPoint_m * kSigmaFilterPoint_m;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int k = 0; k * kKeyframePeriod_ns <= core::SecondsToNanoseconds(kDuration_s); ++k) {
    KeyframeInput in;
    in.frame = k;
    in.t_ns = k * kKeyframePeriod_ns;
    const double t = core::NanosecondsToSeconds(in.t_ns);
    const Eigen::Vector3d p_true = TruePosition(t);
    const Eigen::Quaterniond q_true = TrueOrientation(t);
    sim.true_p_WI.push_back(p_true);
    sim.true_q_WI.push_back(q_true);

    // The filter: q_true = q(dθ) ⊗ q_est, dθ ~ N(0, P_θ) (the filter's convention).
    in.filter.p_WI_m = p_true + Gaussian3(&rng, kSigmaFilterPosition_m);
    in.filter.q_WI =
        core::QuatFromRotationVector(Gaussian3(&rng, kSigmaFilterOrientation_rad)).conjugate() *
        q_true;
    in.filter.v_W_mps = TrueVelocity(t) + Gaussian3(&rng, kSigmaFilterVelocity_mps);
    in.filter.b_W_mps2 = Eigen::Vector3d::Zero();  // the filter's start value
    in.filter.P_p_W_m2 = stated_p * I;
    in.filter.P_theta_W_rad2 = stated_theta * I;

    std::normal_distribution<double> pixel_noise(0.0, kSigmaPixel_px);
    for (const TruePoint& p : sim.points) {
      const Eigen::Vector3d y_I = q_true.conjugate() * (p.p_W - p_true);
      Eigen::Vector2d uv;
      if (!imaging.Project(y_I, &uv) || !imaging.IsInImage(uv, kImageMargin_px)) continue;
      PointEstimate e;
      e.id = p.id;
      e.known = p.known;
      e.p_W_m = p.known ? p.p_W : Eigen::Vector3d(p.p_W + Gaussian3(&rng, kSigmaFilterPoint_m));
      e.P_p_W_m2 = p.known ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(stated_point * I);
      in.points.push_back(e);
      in.observations.push_back(
          {p.id, uv + Eigen::Vector2d(pixel_noise(rng), pixel_noise(rng))});
    }

    in.z_q_WI =
        core::QuatFromRotationVector(Gaussian3(&rng, std::sqrt(options.noise.orientation_covariance_W_rad2(0, 0)))) * q_true;
    if (k > 0) {
      // (previous keyframe, t]: starting with the sample at the previous keyframe.
      for (const WorldAccelSample& s : accel) {
        if (s.t_ns >= in.t_ns - kKeyframePeriod_ns && s.t_ns <= in.t_ns) in.accel.push_back(s);
      }
      for (const RateSample& s : gyro) {
        if (s.t_ns >= in.t_ns - kKeyframePeriod_ns && s.t_ns <= in.t_ns) in.gyro.push_back(s);
      }
    }
    sim.keyframes.push_back(std::move(in));
  }
  return sim;
}

SmootherOptions TestOptions() {
  SmootherOptions o;
  o.noise.sigma_pixel_px = kSigmaPixel_px;
  o.noise.sigma_accel_mps2 = kSigmaAccel_mps2;
  o.noise.sigma_gyro_radps = kSigmaGyro_radps;
  o.noise.gravity_mps2 = kGravity_mps2;
  o.start_prior.sigma_velocity_mps = kSigmaFilterVelocity_mps;  // the first input's error
  // A solve time limit would make the result depend on the machine's load; the iteration
  // limit (the default 10) bounds the work instead.
  o.solver.max_solve_time_s = 10.0;
  return o;
}

struct SmootherRun {
  std::vector<SettledKeyframe> settled;
  std::vector<ConsistencyReport> reports;
};

SmootherRun RunSmoother(const Simulation& sim, const core::CameraModel& camera,
                const SmootherOptions& options) {
  SmootherRun run;
  SlidingWindowSmoother smoother(options, camera);
  ConsistencyMonitor monitor(options.consistency, options.start_prior.sigma_focal_scale);
  for (const KeyframeInput& in : sim.keyframes) {
    std::optional<SettledKeyframe> settled = smoother.Add(in);
    if (!settled) continue;
    run.reports.push_back(monitor.Add(*settled));
    run.settled.push_back(std::move(*settled));
  }
  return run;
}

constexpr unsigned kSeed = 7;

class SmootherWindowTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    camera_ = test::EurocCamera().release();
    options_ = new SmootherOptions(TestOptions());
    consistent_sim_ = new Simulation(Simulate(*camera_, *options_, 1.0, kSeed));
    consistent_run_ = new SmootherRun(RunSmoother(*consistent_sim_, *camera_, *options_));
  }
  static void TearDownTestSuite() {
    delete consistent_run_;
    delete consistent_sim_;
    delete options_;
    delete camera_;
  }
  static core::CameraModel* camera_;
  static SmootherOptions* options_;
  static Simulation* consistent_sim_;
  static SmootherRun* consistent_run_;
};
core::CameraModel* SmootherWindowTest::camera_ = nullptr;
SmootherOptions* SmootherWindowTest::options_ = nullptr;
Simulation* SmootherWindowTest::consistent_sim_ = nullptr;
SmootherRun* SmootherWindowTest::consistent_run_ = nullptr;

TEST_F(SmootherWindowTest, SimulationSeesEnoughPoints) {
  for (const KeyframeInput& in : consistent_sim_->keyframes) {
    EXPECT_GE(static_cast<int>(in.observations.size()), kMinVisiblePoints) << "frame " << in.frame;
  }
  const int expected_settled =
      static_cast<int>(consistent_sim_->keyframes.size()) - options_->window_keyframes;
  EXPECT_EQ(static_cast<int>(consistent_run_->settled.size()), expected_settled);
}

// The settled keyframes' errors against the truth: less than half the inputs' (RMS over the
// run), for positions, orientations and the points the smoother shares with the filter.
TEST_F(SmootherWindowTest, SettledEstimatesAreMuchCloserToTruthThanInputs) {
  constexpr double kImprovementFactor = 0.5;
  const Simulation& sim = *consistent_sim_;
  double input_p2 = 0.0, smoother_p2 = 0.0, input_theta2 = 0.0, smoother_theta2 = 0.0;
  double input_point2 = 0.0, smoother_point2 = 0.0;
  int points = 0;
  for (const SettledKeyframe& s : consistent_run_->settled) {
    const int k = static_cast<int>(s.input.frame);
    ASSERT_EQ(s.estimate.frame, s.input.frame);
    const Eigen::Vector3d& p_true = sim.true_p_WI[k];
    const Eigen::Quaterniond& q_true = sim.true_q_WI[k];
    input_p2 += (s.input.filter.p_WI_m - p_true).squaredNorm();
    smoother_p2 += (s.estimate.p_WI_m - p_true).squaredNorm();
    input_theta2 += core::RotationVectorFromQuat(q_true * s.input.filter.q_WI.conjugate()).squaredNorm();
    smoother_theta2 += core::RotationVectorFromQuat(q_true * s.estimate.q_WI.conjugate()).squaredNorm();
    for (const PointEstimate& e : s.input.points) {
      const auto it = s.shared_points.find(e.id);
      if (it == s.shared_points.end()) continue;
      const Eigen::Vector3d& truth = sim.points[e.id].p_W;
      input_point2 += (e.p_W_m - truth).squaredNorm();
      smoother_point2 += (it->second - truth).squaredNorm();
      ++points;
    }
  }
  const double n = static_cast<double>(consistent_run_->settled.size());
  ASSERT_GT(n, 0.0);
  ASSERT_GT(points, 0);
  const double input_p = std::sqrt(input_p2 / n), smoother_p = std::sqrt(smoother_p2 / n);
  const double input_theta = std::sqrt(input_theta2 / n);
  const double smoother_theta = std::sqrt(smoother_theta2 / n);
  const double input_point = std::sqrt(input_point2 / points);
  const double smoother_point = std::sqrt(smoother_point2 / points);
  EXPECT_LT(smoother_p, kImprovementFactor * input_p)
      << "position RMS: smoother " << smoother_p << " m, inputs " << input_p << " m";
  EXPECT_LT(smoother_theta, kImprovementFactor * input_theta)
      << "orientation RMS: smoother " << smoother_theta << " rad, inputs " << input_theta << " rad";
  EXPECT_LT(smoother_point, kImprovementFactor * input_point)
      << "point RMS: smoother " << smoother_point << " m, inputs " << input_point << " m ("
      << points << " point estimates)";
  std::cout << "position RMS " << smoother_p << " / " << input_p << " m, orientation RMS "
            << smoother_theta << " / " << input_theta << " rad, points " << smoother_point
            << " / " << input_point << " m over " << points << "\n";
}

// A filter whose errors are drawn from its stated covariance: at least 95 % of the reports say
// "consistent", none "inconsistent".
TEST_F(SmootherWindowTest, MonitorCallsConsistentFilterConsistent) {
  constexpr double kMinConsistentFraction = 0.95;
  const std::vector<ConsistencyReport>& reports = consistent_run_->reports;
  ASSERT_FALSE(reports.empty());
  int consistent = 0;
  for (const ConsistencyReport& r : reports) {
    EXPECT_NE(r.level, ConsistencyLevel::kInconsistent)
        << "frame " << r.frame << ": " << r.reason << ", NEES " << r.nees.statistic << " / "
        << r.nees.dof << " dof (bound " << r.nees.inconsistent_bound << ")";
    if (r.level == ConsistencyLevel::kConsistent) ++consistent;
  }
  EXPECT_GE(consistent, kMinConsistentFraction * reports.size())
      << consistent << " of " << reports.size() << " consistent";
  // The per-report figures, for diagnosis when the verdicts are off.
  if (!HasFailure()) return;
  for (const ConsistencyReport& r : reports) {
    std::cout << "frame " << r.frame << " " << ToString(r.level) << " nees " << r.nees.statistic
              << "/" << r.nees.dof << " (doubtful " << r.nees.doubtful_bound << ") pose "
              << r.pose_nees << " features " << r.feature_nees << "/" << r.features << "\n";
  }
}

// The same errors, but the filter states a covariance 100x too small: once the NEES window
// holds window_keyframes settled keyframes at the latest, every report is "inconsistent".
TEST_F(SmootherWindowTest, MonitorCallsOverconfidentFilterInconsistent) {
  constexpr double kOverconfidence = 0.01;  // stated covariance / true error covariance
  const Simulation sim = Simulate(*camera_, *options_, kOverconfidence, kSeed);
  const SmootherRun run = RunSmoother(sim, *camera_, *options_);
  const int window = options_->consistency.window_keyframes;
  ASSERT_GE(static_cast<int>(run.reports.size()), window);
  for (size_t i = window - 1; i < run.reports.size(); ++i) {
    const ConsistencyReport& r = run.reports[i];
    EXPECT_EQ(r.level, ConsistencyLevel::kInconsistent)
        << "report " << i << " (frame " << r.frame << "): NEES " << r.nees.statistic << " / "
        << r.nees.dof << " dof";
    EXPECT_NE(r.reason.find("nees"), std::string::npos) << "report " << i << ": " << r.reason;
  }
}

// The calibration the smoother is told has fu, fv 5 % above the camera that formed the images
// (configs/scenarios/faults_focal_5pct.yaml's fault).
constexpr double kCalibrationFocalScale = 1.05;  // told f / true f

Simulation SimulateFocalFault(const core::CameraModel& told, const SmootherOptions& options) {
  core::CameraCalibration truth = test::EurocCalibration();
  truth.fu_px /= kCalibrationFocalScale;
  truth.fv_px /= kCalibrationFocalScale;
  const auto imaging_camera = core::MakeCamera(truth);
  return Simulate(told, options, 1.0, kSeed, imaging_camera.get());
}

// Under a weak prior (σ_s = 5 %) the data alone decide: s must come out at the true ratio 1/1.05.
TEST_F(SmootherWindowTest, FocalScaleUnderAWeakPriorIsTheTrueRatio) {
  constexpr double kWeakPrior = 0.05;
  constexpr double kTolerance = 0.005;  // on s, a tenth of the fault
  SmootherOptions options = *options_;
  options.start_prior.sigma_focal_scale = kWeakPrior;
  const SmootherRun run = RunSmoother(SimulateFocalFault(*camera_, options), *camera_, options);
  ASSERT_FALSE(run.reports.empty());
  EXPECT_NEAR(run.reports.back().focal_scale, 1.0 / kCalibrationFocalScale, kTolerance);
}

// Under the calibration's prior the estimate is pulled toward 1, but the monitor, which weighs
// ŝ − 1 by what the measurements added to the prior, calls the calibration inconsistent. With
// the right calibration s stays within 3 σ_s of 1 (the consistent run's reports, all
// "consistent" or "doubtful" above, include this test).
TEST_F(SmootherWindowTest, MonitorCallsAWrongFocalLengthInconsistent) {
  const SmootherRun run = RunSmoother(SimulateFocalFault(*camera_, *options_), *camera_, *options_);
  ASSERT_FALSE(run.reports.empty());
  const ConsistencyReport& last = run.reports.back();
  EXPECT_LT(last.focal_scale, 1.0) << "s must move toward the truth 1/1.05";
  EXPECT_GT(last.focal_scale_sigma, 0.0);
  EXPECT_EQ(last.calibration.dof, 1);
  EXPECT_EQ(last.calibration.level, ConsistencyLevel::kInconsistent)
      << "s " << last.focal_scale << ", d² " << last.calibration.statistic << " (bound "
      << last.calibration.inconsistent_bound << ")";
  EXPECT_NE(last.reason.find("calibration"), std::string::npos) << last.reason;

  const double sigma = options_->start_prior.sigma_focal_scale;
  ASSERT_GT(sigma, 0.0);
  constexpr double kMaxSigmas = 3.0;
  // The statistic's value from the truth it derives from: the known fault and the window's
  // information (tests/backend/calibration_truth.h).
  const test::CalibrationTruth truth = test::CalibrationFromTruth(
      1.0 / kCalibrationFocalScale, sigma, last.focal_scale_sigma, kMaxSigmas);
  ASSERT_GT(truth.explained, 0.0);
  std::cout << "[ measured ] focal fault: s - 1 " << last.focal_scale - 1.0 << " (expected "
            << truth.expected_offset << " +- " << truth.offset_sd << "), d2 "
            << last.calibration.statistic << " (expected " << truth.d2_low << " to "
            << truth.d2_high << ")\n";
  EXPECT_NEAR(last.focal_scale - 1.0, truth.expected_offset, kMaxSigmas * truth.offset_sd);
  EXPECT_GE(last.calibration.statistic, truth.d2_low);
  EXPECT_LE(last.calibration.statistic, truth.d2_high);
  // The posterior mean's spread is at most the prior's σ: within kMaxSigmas of it.
  for (const ConsistencyReport& r : consistent_run_->reports) {
    EXPECT_LT(std::abs(r.focal_scale - 1.0), kMaxSigmas * sigma) << "frame " << r.frame;
  }
}

// ---- ConsistencyMonitor on hand-built keyframes ------------------------------------------

// The calibration test: d² = (ŝ − 1)² / (σ_s² − P) on 1 dof, P = Var(s), against the χ²
// quantiles (0.99: 6.63, 0.9999: 15.1); no verdict while the measurements have removed less
// than min_calibration_information of σ_s², and no test when the smoother holds s (σ_s = 0)
// or has no variance of it.
TEST(ConsistencyMonitor, CalibrationTestOfFocalScale) {
  ConsistencyOptions options;
  ASSERT_DOUBLE_EQ(options.min_calibration_information, 0.05);
  constexpr double kSigma = 0.005;
  constexpr double kPrior = kSigma * kSigma;
  const auto report = [&](double focal_scale, std::optional<double> variance, double sigma) {
    ConsistencyMonitor monitor(options, sigma);
    SettledKeyframe s;
    s.input.filter.P_p_W_m2 = Eigen::Matrix3d::Identity();
    s.input.filter.P_theta_W_rad2 = Eigen::Matrix3d::Identity();
    s.focal_scale = focal_scale;
    s.focal_scale_variance = variance;
    return monitor.Add(s);
  };
  // Half of σ_s² explained: σ_s² − P = 1.25e-5.
  const ConsistencyReport small = report(1.002, 0.5 * kPrior, kSigma);  // 4e-6 / 1.25e-5
  EXPECT_NEAR(small.calibration.statistic, 0.32, 1e-9);
  EXPECT_EQ(small.calibration.dof, 1);
  EXPECT_NEAR(small.focal_scale_sigma, std::sqrt(0.5) * kSigma, 1e-12);
  EXPECT_EQ(small.level, ConsistencyLevel::kConsistent);
  const ConsistencyReport moderate = report(0.99, 0.5 * kPrior, kSigma);  // 1e-4 / 1.25e-5 = 8
  EXPECT_NEAR(moderate.calibration.statistic, 8.0, 1e-9);
  EXPECT_EQ(moderate.level, ConsistencyLevel::kDoubtful);
  EXPECT_EQ(moderate.reason, "calibration");
  // A strong prior and weak data shrink ŝ toward 1, and σ_s² − P with it: 0.7 % off with 10 %
  // of σ_s² explained is 4.9e-5 / 2.5e-6 = 19.6.
  const ConsistencyReport shrunk = report(0.993, 0.9 * kPrior, kSigma);
  EXPECT_NEAR(shrunk.calibration.statistic, 19.6, 1e-9);
  EXPECT_EQ(shrunk.level, ConsistencyLevel::kInconsistent);
  EXPECT_EQ(shrunk.reason, "calibration");
  EXPECT_NEAR(shrunk.focal_scale, 0.993, 1e-12);
  // 3 % of σ_s² explained: below min_calibration_information, no verdict.
  const ConsistencyReport uninformed = report(0.99, 0.97 * kPrior, kSigma);
  EXPECT_EQ(uninformed.calibration.level, ConsistencyLevel::kConsistent);
  EXPECT_EQ(uninformed.level, ConsistencyLevel::kConsistent);
  const ConsistencyReport no_variance = report(0.95, std::nullopt, kSigma);
  EXPECT_EQ(no_variance.calibration.dof, 0);
  EXPECT_EQ(no_variance.level, ConsistencyLevel::kConsistent);
  const ConsistencyReport held = report(0.95, 0.5 * kPrior, 0.0);
  EXPECT_EQ(held.calibration.dof, 0);
  EXPECT_EQ(held.level, ConsistencyLevel::kConsistent);
  // Without a minimum, a window that learnt nothing of s (P = σ_s²) still gives no verdict
  // (not 0/0).
  options.min_calibration_information = 0.0;
  const ConsistencyReport nothing_learnt = report(1.0, kPrior, kSigma);
  EXPECT_TRUE(std::isfinite(nothing_learnt.calibration.statistic));
  EXPECT_EQ(nothing_learnt.level, ConsistencyLevel::kConsistent);
}

// d² = Δpᵀ P_p⁻¹ Δp + Δθᵀ P_θ⁻¹ Δθ for the pose and Δp_fᵀ P_f⁻¹ Δp_f per shared point, with
// values chosen so that each term is a whole number.
TEST(ConsistencyMonitor, NeesOfHandExample) {
  SettledKeyframe s;
  s.input.frame = 3;
  s.input.t_ns = 0;
  s.input.filter.p_WI_m = Eigen::Vector3d(0.1, 0.0, 0.0);
  s.input.filter.P_p_W_m2 = Eigen::Vector3d(0.01, 0.04, 0.09).asDiagonal();
  s.input.filter.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.3, -0.2, 0.1));
  s.input.filter.P_theta_W_rad2 = 1e-4 * Eigen::Matrix3d::Identity();
  s.estimate.p_WI_m = Eigen::Vector3d(0.0, 0.0, 0.3);  // Δp = (−0.1, 0, 0.3): 1 + 0 + 1
  // q_smoother = q(Δθ) ⊗ q_filter with Δθ = (0.02, 0, 0): 0.02² / 1e-4 = 4.
  s.estimate.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.02, 0.0, 0.0)) * s.input.filter.q_WI;
  PointEstimate point;
  point.id = 11;
  point.p_W_m = Eigen::Vector3d(1.0, 2.0, 3.0);
  point.P_p_W_m2 = 0.01 * Eigen::Matrix3d::Identity();
  s.input.points.push_back(point);
  s.shared_points[11] = Eigen::Vector3d(1.1, 2.0, 3.0);  // 0.1² / 0.01 = 1
  ConsistencyOptions options;
  ConsistencyMonitor monitor(options, StartPriorOptions{}.sigma_focal_scale);
  const ConsistencyReport r = monitor.Add(s);
  EXPECT_EQ(r.frame, 3);
  EXPECT_NEAR(r.pose_nees, 6.0, 1e-9);
  EXPECT_NEAR(r.feature_nees, 1.0, 1e-9);
  EXPECT_EQ(r.features, 1);
  EXPECT_NEAR(r.nees.statistic, 7.0, 1e-9);
  EXPECT_EQ(r.nees.dof, 9);
  // One keyframe is below min_window_keyframes: no NEES verdict yet.
  EXPECT_EQ(r.level, ConsistencyLevel::kConsistent);
}

// The filter's innovations are pooled over nis_window_s (header: "it pools the filter's
// normalized innovations squared per sensor stream over nis_window_s"), here 2 s of keyframes
// every 0.15 s: 14 keyframes (0, 0.15, ..., 1.95 s), more than the NEES window of 8.
TEST(ConsistencyMonitor, InnovationsPooledOverNisWindow) {
  ConsistencyOptions options;
  ASSERT_DOUBLE_EQ(options.nis_window_s, 2.0);
  ASSERT_EQ(options.window_keyframes, 8);
  constexpr int kImageDofPerKeyframe = 2;
  constexpr int kKeyframes = 20;
  const int expected_pooled = static_cast<int>(std::floor(options.nis_window_s /
                                                          core::NanosecondsToSeconds(kKeyframePeriod_ns) +
                                                          1e-9)) + 1;  // 14 keyframes
  ConsistencyMonitor monitor(options, StartPriorOptions{}.sigma_focal_scale);
  ConsistencyReport last;
  for (int k = 0; k < kKeyframes; ++k) {
    SettledKeyframe s;
    s.input.frame = k;
    s.input.t_ns = k * kKeyframePeriod_ns;
    s.input.innovations.image.Add(1.0, kImageDofPerKeyframe);
    last = monitor.Add(s);
  }
  EXPECT_EQ(last.nis_image.dof, expected_pooled * kImageDofPerKeyframe)
      << "pooled " << last.nis_image.dof / kImageDofPerKeyframe << " keyframes, "
      << expected_pooled << " lie within nis_window_s";
}

// ---- SmootherFeed ---------------------------------------------------------------------------

constexpr core::Timestamp_ns kMs = 1'000'000;  // ns per millisecond

// Frames whose features 0..kFeatures−1 all sit at `offset` from a base grid: the parallax
// between two such frames is |offset₁ − offset₂|.
constexpr int kFeatures = 9;
FeedFrame Frame(std::int64_t index, core::Timestamp_ns t_ns, const Eigen::Vector2d& offset) {
  FeedFrame f;
  f.frame = index;
  f.t_ns = t_ns;
  for (int i = 0; i < kFeatures; ++i) {
    f.observations.push_back({i, Eigen::Vector2d(40.0 * i, 30.0 * i) + offset});
  }
  f.innovations.image.Add(1.0, 2);  // one image update per frame, to count them
  return f;
}

// The one keyframe AddFrame hands out, or nullopt (none, or more than one).
std::optional<KeyframeInput> Single(std::vector<KeyframeInput> ready) {
  if (ready.size() != 1) return std::nullopt;
  return std::move(ready.front());
}

TEST(SmootherFeed, KeyframesRespectIntervalsAndParallax) {
  // Set here rather than taken from the defaults, which the frame times below are built on.
  KeyframeSelectionOptions selection;
  selection.min_parallax_px = 12.0;
  selection.min_interval_s = 0.1;
  selection.max_interval_s = 0.2;
  // The orientation sensor on (so keyframes wait for R^WO), but no reading is given.
  SmootherFeed feed(selection, Eigen::Quaterniond::Identity(), /*use_orientation=*/true,
                    /*use_accelerometer=*/false, /*use_gyroscope=*/false, /*max_pending_keyframes=*/1);
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  const Eigen::Vector2d far(50.0, 0.0);  // well beyond min_parallax_px

  // The first frame is a keyframe; before R^WO is settled it waits.
  EXPECT_TRUE(feed.AddFrame(Frame(0, 0, zero)).empty());
  EXPECT_EQ(feed.pending_keyframes(), 1);
  feed.SetAlignment(Eigen::Quaterniond::Identity());
  // Once aligned it comes out first; frame 1, 50 ms later, is no keyframe.
  std::optional<KeyframeInput> k = Single(feed.AddFrame(Frame(1, 50 * kMs, zero)));
  ASSERT_TRUE(k);
  EXPECT_EQ(feed.pending_keyframes(), 0);
  EXPECT_EQ(k->frame, 0);
  EXPECT_FALSE(k->z_q_WI);      // no orientation reading
  EXPECT_TRUE(k->accel.empty());  // accelerometer off
  EXPECT_EQ(k->innovations.image.updates, 1);  // its own frame's

  // Sooner than min_interval_s: never, even with a large parallax.
  EXPECT_TRUE(feed.AddFrame(Frame(2, 60 * kMs, far)).empty());  // 60 ms
  // 98 ms: the feed allows 1 ms of slack for frame stamps rounded to the nanosecond.
  EXPECT_TRUE(feed.AddFrame(Frame(3, 98 * kMs, far)).empty());  // 98 ms
  // Past min_interval_s but below min_parallax_px: no.
  EXPECT_TRUE(feed.AddFrame(Frame(4, 110 * kMs, Eigen::Vector2d(5.0, 0.0))).empty());  // 110 ms
  // Exactly min_parallax_px (|(12, 0)| = 12 exactly): a keyframe.
  k = Single(feed.AddFrame(Frame(5, 120 * kMs, Eigen::Vector2d(12.0, 0.0))));  // 120 ms
  ASSERT_TRUE(k);
  EXPECT_EQ(k->frame, 5);
  EXPECT_EQ(k->innovations.image.updates, 5) << "frames 1-5 since the last keyframe";

  // The parallax is measured from the last keyframe (offset 12), not from the first one:
  // offset 23.9 is 11.9 px from it (but 23.9 px from frame 0).
  EXPECT_TRUE(feed.AddFrame(Frame(6, 310 * kMs, Eigen::Vector2d(23.9, 0.0))).empty());  // 190 ms
  // max_interval_s passed: a keyframe with no parallax at all.
  k = Single(feed.AddFrame(Frame(7, 321 * kMs, Eigen::Vector2d(12.0, 0.0))));  // 201 ms
  ASSERT_TRUE(k);
  EXPECT_EQ(k->frame, 7);

  // Features not matched in both count as no parallax: only the time rule applies.
  FeedFrame unmatched = Frame(8, 430 * kMs, far);  // 109 ms
  for (FeatureObservation& o : unmatched.observations) o.feature_id += 100;
  EXPECT_TRUE(feed.AddFrame(unmatched).empty());
  // The smoother is behind: no keyframe, even when one is due.
  EXPECT_TRUE(feed.AddFrame(Frame(9, 550 * kMs, far), /*allow_keyframe=*/false).empty());  // 229 ms
  k = Single(feed.AddFrame(Frame(10, 560 * kMs, zero)));  // 239 ms
  ASSERT_TRUE(k);
  EXPECT_EQ(k->frame, 10);
  EXPECT_EQ(k->innovations.image.updates, 3) << "frames 8-10, the refused one included";
}

// Without the orientation sensor and the accelerometer nothing needs R^WO (a vision-only run,
// mimic_teleop --no-inertial --smoother): the first keyframe comes out at once.
TEST(SmootherFeed, VisionOnlyKeyframesDoNotWaitForTheAlignment) {
  SmootherFeed feed(KeyframeSelectionOptions{}, Eigen::Quaterniond::Identity(),
                    /*use_orientation=*/false, /*use_accelerometer=*/false,
                    /*use_gyroscope=*/true, /*max_pending_keyframes=*/1);
  EXPECT_TRUE(feed.aligned());
  std::optional<KeyframeInput> k = Single(feed.AddFrame(Frame(0, 0, Eigen::Vector2d::Zero())));
  ASSERT_TRUE(k);
  EXPECT_EQ(k->frame, 0);
  EXPECT_EQ(feed.pending_keyframes(), 0);
}

// Keyframes before the alignment keep their sensors in O and come out turned into W with the
// settled R^WO, in order, each with its own orientation reading and the forces between it
// and the previous keyframe as the orientation sensor had them then. When more would have to
// wait than max_pending_keyframes, or the caller has no room, the feed gives up waiting:
// nothing is pending or taken until the alignment, and it starts there afresh.
constexpr int kMaxPending = 3;
SmootherFeed AlignmentFeed() {
  KeyframeSelectionOptions selection;
  selection.min_parallax_px = 12.0;
  selection.min_interval_s = 0.1;
  selection.max_interval_s = 0.2;
  return SmootherFeed(selection, Eigen::Quaterniond::Identity(), /*use_orientation=*/true,
                      /*use_accelerometer=*/true, /*use_gyroscope=*/false, kMaxPending);
}

TEST(SmootherFeed, KeyframesBeforeTheAlignmentWaitForIt) {
  const Eigen::Quaterniond q_WO = core::QuatFromRotationVector(Eigen::Vector3d(0.0, 0.6, 0.0));
  // A new orientation reading with each frame (no rate, so R^OS is the last reading).
  const std::vector<Eigen::Quaterniond> q_OS = {
      core::QuatFromRotationVector(Eigen::Vector3d(0.1, -0.2, 0.3)),
      core::QuatFromRotationVector(Eigen::Vector3d(-0.4, 0.1, 0.2)),
      core::QuatFromRotationVector(Eigen::Vector3d(0.3, 0.5, -0.1))};
  const Eigen::Vector3d f_S(0.2, 9.8, -0.1);
  SmootherFeed feed = AlignmentFeed();
  std::vector<KeyframeInput> ready;
  for (int k = 0; k < 3; ++k) {
    const core::Timestamp_ns t_k = k * 200 * kMs;
    feed.AddOrientation({t_k, q_OS[k]});
    // The samples up to the next frame, 5 ms apart, after this frame's reading.
    for (core::Timestamp_ns t = t_k; t < t_k + 200 * kMs; t += kAccelPeriod_ns) {
      if (t > 0) feed.AddInertial({t, Eigen::Vector3d::Zero(), f_S});
      if (t == t_k) {
        if (k == 2) feed.SetAlignment(q_WO);  // settled just before frame 2
        std::vector<KeyframeInput> out = feed.AddFrame(Frame(k, t_k, Eigen::Vector2d::Zero()));
        EXPECT_EQ(feed.pending_keyframes(), k < 2 ? k + 1 : 0);
        for (KeyframeInput& x : out) ready.push_back(std::move(x));
      }
    }
  }
  ASSERT_EQ(ready.size(), 3u);
  EXPECT_EQ(feed.dropped_keyframes(), 0);
  for (int k = 0; k < 3; ++k) {
    const KeyframeInput& kf = ready[static_cast<std::size_t>(k)];
    EXPECT_EQ(kf.frame, k);
    ASSERT_TRUE(kf.z_q_WI);
    EXPECT_LT(core::RotationVectorFromQuat(*kf.z_q_WI * (q_WO * q_OS[k]).conjugate()).norm(), 1e-12)
        << "keyframe " << k << ": its own reading, turned into W";
    EXPECT_EQ(kf.innovations.image.updates, 1);
  }
  EXPECT_TRUE(ready[0].accel.empty());  // no sample at or before 0 ms
  for (int k = 1; k < 3; ++k) {
    const std::vector<WorldAccelSample>& a = ready[static_cast<std::size_t>(k)].accel;
    // From the last sample at or before the previous keyframe (none before frame 0) to 200 k ms.
    ASSERT_EQ(a.size(), k == 1 ? 40u : 41u) << "keyframe " << k;
    EXPECT_EQ(a.back().t_ns, k * 200 * kMs);
    for (const WorldAccelSample& x : a) {
      // Each frame's reading came before the sample at the frame's time.
      const Eigen::Quaterniond q_OS_then = x.t_ns == k * 200 * kMs ? q_OS[k] : q_OS[k - 1];
      EXPECT_LT((x.s_W_mps2 - q_WO * (q_OS_then * f_S)).norm(), 1e-12) << "sample at " << x.t_ns;
    }
  }
}

TEST(SmootherFeed, GivesUpWaitingWhenTheAlignmentTakesTooLong) {
  const Eigen::Quaterniond q_WO = core::QuatFromRotationVector(Eigen::Vector3d(0.0, -0.3, 0.0));
  const Eigen::Vector3d f_S(0.0, 9.81, 0.0);
  for (const bool room : {true, false}) {
    SCOPED_TRACE(room ? "more than max_pending_keyframes due" : "no room in the caller's queue");
    SmootherFeed feed = AlignmentFeed();
    feed.AddOrientation({0, Eigen::Quaterniond::Identity()});
    core::Timestamp_ns t_sample = kAccelPeriod_ns;
    const auto frame = [&](int k, bool allow) {
      const core::Timestamp_ns t_k = k * 200 * kMs;
      for (; t_sample <= t_k; t_sample += kAccelPeriod_ns) {
        feed.AddInertial({t_sample, Eigen::Vector3d::Zero(), f_S});
      }
      return feed.AddFrame(Frame(k, t_k, Eigen::Vector2d::Zero()), allow);
    };
    const int waiting = room ? kMaxPending : 1;
    for (int k = 0; k < waiting; ++k) EXPECT_TRUE(frame(k, true).empty());
    EXPECT_EQ(feed.pending_keyframes(), waiting);
    // One more keyframe due: beyond kMaxPending, or refused by the caller.
    EXPECT_TRUE(frame(waiting, room).empty());
    EXPECT_EQ(feed.pending_keyframes(), 0);
    EXPECT_EQ(feed.dropped_keyframes(), waiting);
    // Still unaligned, with room: it does not start waiting again.
    const FeedFrame due = Frame(waiting + 1, (waiting + 1) * 200 * kMs, Eigen::Vector2d::Zero());
    EXPECT_FALSE(feed.WouldTakeKeyframe(due));
    EXPECT_TRUE(frame(waiting + 1, true).empty());
    EXPECT_EQ(feed.pending_keyframes(), 0);
    // Aligned: the next frame is the first keyframe, as if the feed had started there.
    feed.SetAlignment(q_WO);
    const std::optional<KeyframeInput> k = Single(frame(waiting + 2, true));
    ASSERT_TRUE(k);
    EXPECT_EQ(k->frame, waiting + 2);
    EXPECT_EQ(k->innovations.image.updates, 1);
    ASSERT_FALSE(k->accel.empty());
    EXPECT_EQ(k->accel.front().t_ns, (waiting + 1) * 200 * kMs);  // the latest kept sample
    EXPECT_EQ(k->accel.back().t_ns, (waiting + 2) * 200 * kMs);
    EXPECT_EQ(feed.dropped_keyframes(), waiting);
  }
}

// The samples of a keyframe: from the last one at or before the previous keyframe through the
// last at or before this one, turned into W with R̂^WO R^OS.
TEST(SmootherFeed, KeyframeAccelCoversSincePreviousKeyframe) {
  KeyframeSelectionOptions selection;
  const Eigen::Quaterniond q_WO = core::QuatFromRotationVector(Eigen::Vector3d(0.1, -0.4, 0.2));
  const Eigen::Quaterniond q_OS = core::QuatFromRotationVector(Eigen::Vector3d(-0.3, 0.2, 0.5));
  SmootherFeed feed(selection, Eigen::Quaterniond::Identity(), /*use_orientation=*/true,
                    /*use_accelerometer=*/true, /*use_gyroscope=*/true, /*max_pending_keyframes=*/0);
  feed.AddOrientation({0, q_OS});
  feed.SetAlignment(q_WO);
  const Eigen::Vector3d f_S(0.5, 9.7, -0.3);
  std::vector<core::Timestamp_ns> sample_times;
  for (core::Timestamp_ns t = 2 * kMs; t <= 500 * kMs; t += kAccelPeriod_ns) {
    sample_times.push_back(t);
  }
  size_t next = 0;
  const auto feed_until = [&](core::Timestamp_ns t_ns) {
    while (next < sample_times.size() && sample_times[next] <= t_ns) {
      feed.AddInertial({sample_times[next], Eigen::Vector3d::Zero(), f_S});  // no rotation
      ++next;
    }
  };
  feed_until(100 * kMs);
  ASSERT_EQ(feed.AddFrame(Frame(0, 100 * kMs, Eigen::Vector2d::Zero())).size(), 1u);
  feed_until(301 * kMs);
  const std::optional<KeyframeInput> k = Single(feed.AddFrame(Frame(1, 301 * kMs, Eigen::Vector2d::Zero())));
  ASSERT_TRUE(k);
  ASSERT_FALSE(k->accel.empty());
  // Samples at 2, 7, ..., 97 ms precede the first keyframe; 97 ms is the last one at or before it.
  EXPECT_EQ(k->accel.front().t_ns, 97 * kMs);
  EXPECT_EQ(k->accel.back().t_ns, 297 * kMs);
  EXPECT_EQ(k->accel.size(), 41u);  // 97, 102, ..., 297 ms
  for (const WorldAccelSample& s : k->accel) {
    EXPECT_LT((s.s_W_mps2 - q_WO * (q_OS * f_S)).norm(), 1e-12);
  }
  ASSERT_TRUE(k->z_q_WI);
  EXPECT_LT(core::RotationVectorFromQuat(*k->z_q_WI * (q_WO * q_OS).conjugate()).norm(), 1e-12);
}

TEST(MedianParallax, HandExample) {
  const std::vector<FeatureObservation> a = {
      {1, {0.0, 0.0}}, {2, {10.0, 0.0}}, {3, {0.0, 0.0}}, {4, {5.0, 5.0}}};
  // Matched: 1 moved by (3, 4) = 5 px, 2 by (0, 1) = 1 px, 3 by (0, 20) = 20 px; 5 is new and
  // 4 is lost. Median of {1, 5, 20} = 5.
  const std::vector<FeatureObservation> b = {
      {1, {3.0, 4.0}}, {2, {10.0, 1.0}}, {3, {0.0, 20.0}}, {5, {100.0, 100.0}}};
  EXPECT_DOUBLE_EQ(MedianParallax_px(a, b), 5.0);
  EXPECT_DOUBLE_EQ(MedianParallax_px(b, a), 5.0);
  EXPECT_DOUBLE_EQ(MedianParallax_px(a, {}), 0.0);
  EXPECT_DOUBLE_EQ(MedianParallax_px(a, {{7, {1.0, 1.0}}}), 0.0);  // nothing matched
}

}  // namespace
}  // namespace mimic::backend::smoother
