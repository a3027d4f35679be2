// Filter consistency against the simulator's truth (issue 24, item 4): unlike
// tests/backend/test_ekf_consistency.cpp, whose truth comes from the filter's own motion model
// and projection, the truth here is the simulator's: its scripted motion (waypoints and gait),
// its ray-cast camera with blur, distortion and pixel noise, and its orientation sensor and
// accelerometer models. The filter runs with configs/sensor_spec.yaml, the configuration whose
// noise models are meant to match those sensors (docs/filter.md quotes its NEES on
// faults_clean: 3.8 / 3.3 over 15 s, expected mean 3). tests/backend/test_pipeline_consistency.cpp
// checks the pipeline over 10 seeds with the simulated sensors set to configs/paper.yaml's
// noise; this one keeps the simulator's sensors as they are and the configuration built for them.
//
// The statistic: the average NEES over the frames after the bootstrap, position and
// orientation separately (3 dof each). Consecutive frames' errors are correlated (the filter's
// error decorrelates over about a second, the time its motion model's noise and the sensors
// take to replace the estimate), so the run counts as K = (its length) / (1 s) independent
// blocks and the average NEES of a consistent filter lies inside chi-square(3 K) / K's
// two-sided 99 % interval. The first 10 s of faults_clean (standing, looking left, looking
// right) give K = 9 and [1.31, 5.52] around the expected 3. Measured: position 4.77,
// orientation 3.13. configs/paper.yaml on the same data is overconfident (14.0 / 12.1) and
// fails, as does a covariance reported 4 times too large (position 1.19) or the orientation's
// rotation-vector covariance taken without the factor 2 of dθ = 2 vec(dq) (12.5).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "core/chi_square.h"
#include "core/dataset.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/simulate/scenario.h"
#include "tools/teleop/pipeline.h"

namespace mimic::tools::teleop {
namespace {

constexpr char kScenario[] = "configs/scenarios/faults_clean.yaml";
constexpr char kSensorSpecConfig[] = "configs/sensor_spec.yaml";
// Standing 3 s facing the screen, looking left (yaw +35 deg, 3-5.5 s) and right (7-10 s).
constexpr double kRun_s = 10.0;
// The time over which the filter's error decorrelates (see the header comment).
constexpr double kCorrelation_s = 1.0;
constexpr double kConfidence = 0.99;
constexpr int kDof = 3;

// e^T P^-1 e, or NaN when P is not positive definite.
double Nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success) return std::nan("");
  return e.dot(llt.solve(e));
}

// The true pose at t, interpolated between the ground-truth samples around it (linear in
// position, slerp in orientation); none outside the samples' span.
std::optional<core::StampedPose> TruthAt(const core::Dataset& dataset, core::Timestamp_ns t_ns) {
  const auto& gt = dataset.ground_truth;
  const auto after = std::lower_bound(gt.begin(), gt.end(), t_ns,
                                      [](const core::EurocGroundTruthSample& s, core::Timestamp_ns t) {
                                        return s.pose.t_ns < t;
                                      });
  if (after == gt.end()) return std::nullopt;
  if (after->pose.t_ns == t_ns) return after->pose;
  if (after == gt.begin()) return std::nullopt;
  const core::StampedPose& a = std::prev(after)->pose;
  const core::StampedPose& b = after->pose;
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  core::StampedPose p;
  p.t_ns = t_ns;
  p.p_RB = (1.0 - f) * a.p_RB + f * b.p_RB;
  p.q_RB = a.q_RB.slerp(f, b.q_RB);
  return p;
}

struct AverageNees {
  double position = 0.0;
  double orientation = 0.0;
  int frames = 0;
  double span_s = 0.0;  // from the first to the last frame counted
};

// Against the dataset's truth: e_p = p_true - p_est and the rotation-vector error in W,
// log(q_true q_est^-1) (pose_covariance.csv's P_theta is defined in W).
AverageNees AverageOverRun(const core::Dataset& dataset, const RunFolder& run) {
  AverageNees a;
  core::Timestamp_ns first_ns = 0, last_ns = 0;
  EXPECT_EQ(run.pose_covariance->size(), run.trajectory.size());
  for (std::size_t i = 0; i < run.trajectory.size() && i < run.pose_covariance->size(); ++i) {
    const core::StampedPose& est = run.trajectory[i];
    const PoseCovariance& cov = (*run.pose_covariance)[i];
    EXPECT_EQ(cov.t_ns, est.t_ns);
    const std::optional<core::StampedPose> truth = TruthAt(dataset, est.t_ns);
    if (!truth) continue;  // past the last ground-truth sample
    const double nees_p = Nees(truth->p_RB - est.p_RB, cov.P_p_W_m2);
    const Eigen::AngleAxisd dtheta(truth->q_RB * est.q_RB.inverse());
    const double nees_theta = Nees(dtheta.angle() * dtheta.axis(), cov.P_theta_W_rad2);
    // The bootstrap frame's pose is given (P = 0): no NEES there.
    if (!std::isfinite(nees_p) || !std::isfinite(nees_theta)) continue;
    if (a.frames == 0) first_ns = est.t_ns;
    last_ns = est.t_ns;
    a.position += nees_p;
    a.orientation += nees_theta;
    ++a.frames;
  }
  if (a.frames > 0) {
    a.position /= a.frames;
    a.orientation /= a.frames;
  }
  a.span_s = core::NanosecondsToSeconds(last_ns - first_ns);
  return a;
}

TEST(SimulatedConsistency, SensorSpecNeesOnFaultsCleanInsideChiSquareBounds) {
  test::ScopedTempDir dir("simulated_consistency");
  const test::ScenarioRun r = test::RunScenarioStart(kScenario, kRun_s, kSensorSpecConfig, dir.Join("data"));
  const RunFolder& run = r.run;
  ASSERT_TRUE(run.pose_covariance.has_value());

  const AverageNees nees = AverageOverRun(r.dataset, run);
  // Every frame but the bootstrap one has a covariance to test.
  ASSERT_GE(nees.frames, static_cast<int>(run.trajectory.size()) - 1);
  const double blocks = std::floor(nees.span_s / kCorrelation_s);
  ASSERT_GE(blocks, 4.0);
  const core::ChiSquareInterval sum = core::TwoSidedChiSquareInterval(kDof * blocks, kConfidence);
  const double lower = sum.lower / blocks, upper = sum.upper / blocks;  // of the average NEES
  EXPECT_GT(nees.position, lower);
  EXPECT_LT(nees.position, upper);
  EXPECT_GT(nees.orientation, lower);
  EXPECT_LT(nees.orientation, upper);
  RecordProperty("position_anees", std::to_string(nees.position));
  RecordProperty("orientation_anees", std::to_string(nees.orientation));
  std::printf("average NEES over %d frames (%.2f s): position %.3f, orientation %.3f; bounds [%.3f, %.3f]\n",
              nees.frames, nees.span_s, nees.position, nees.orientation, lower, upper);
}

}  // namespace
}  // namespace mimic::tools::teleop
