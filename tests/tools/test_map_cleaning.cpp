// mimic_refine's cleaning of the map (tools/refine/map_cleaning.h) on a hand-made problem with
// a known truth: a camera sliding 1 m sideways past a wall of points 2-4 m away (four known
// ones fix W), seen with 0.5 px of pixel noise, and three points built to fail one test each:
// - one 300 m away (its rays span about 0.2°: no parallax);
// - one 20 m away (its rays span about 3°, above the parallax bound, but its depth σ is
//   decimetres: the sigma test);
// - one 3 m away whose track has one observation 40 px off (the residuals test).
// Each must be removed for its reason, every other point kept, within 4 of its own σ of the
// truth; the corrupted point must leave the problem and the loose ones stay in it.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "backend/smoother/keyframe_input.h"
#include "backend/smoother/smoother_graph.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"
#include "tests/test_calibrations.h"
#include "tools/refine/map_cleaning.h"

namespace mimic::tools::refine {
namespace {

namespace smoother = backend::smoother;

constexpr double kSigmaPixel_px = 0.5;
constexpr int kKeyframes = 11;
constexpr double kBaseline_m = 1.0;  // the camera's travel along x^W, keyframes evenly spaced
constexpr double kSigmaPose_m = 0.005;         // the filter's pose error (and stated sigma)
constexpr double kSigmaPointStart_m = 0.05;    // the filter's point error
constexpr double kPointPriorSigma_m = 1.0;     // as refine.point_prior_sigma_m
constexpr double kOutlierOffset_px = 40.0;     // the corrupted observation
constexpr int kGoodPoints = 12;
constexpr double kMaxErrorSigmas = 4.0;

constexpr int kFarId = 100;        // no parallax
constexpr int kLooseId = 101;      // parallax, but a loose depth
constexpr int kCorruptedId = 102;  // one wrong observation

struct TruePoint {
  int id;
  Eigen::Vector3d p_W;
  bool known;
};

std::vector<TruePoint> Scene() {
  std::vector<TruePoint> points;
  // The camera looks along +z^W from (x, 0, 0), x in [0, 1]; W's known corners at 3 m.
  constexpr double kKnownXY[4][2] = {{-0.4, -0.3}, {0.9, -0.3}, {-0.4, 0.4}, {0.9, 0.4}};
  constexpr double kKnownDepth_m = 3.0;
  int id = 0;
  for (const auto& xy : kKnownXY) {
    points.push_back({id++, Eigen::Vector3d(xy[0], xy[1], kKnownDepth_m), true});
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-0.3, 1.3), y(-0.5, 0.5), z(2.0, 4.0);
  for (int i = 0; i < kGoodPoints; ++i) points.push_back({id++, Eigen::Vector3d(x(rng), y(rng), z(rng)), false});
  points.push_back({kFarId, Eigen::Vector3d(0.5, 0.1, 300.0), false});
  points.push_back({kLooseId, Eigen::Vector3d(0.5, -0.1, 20.0), false});
  points.push_back({kCorruptedId, Eigen::Vector3d(0.2, 0.2, 3.0), false});
  return points;
}

// The keyframes of the slide: the filter's poses and points perturbed from the truth, the
// observations the truth's projections plus noise, and the corrupted point's middle
// observation 40 px off.
std::vector<smoother::KeyframeInput> Keyframes(const std::vector<TruePoint>& scene,
                                               const core::CameraModel& camera) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  auto gaussian3 = [&](double sigma) -> Eigen::Vector3d { return Eigen::Vector3d(n(rng), n(rng), n(rng)) * sigma; };
  std::vector<smoother::PointEstimate> estimates;
  for (const TruePoint& p : scene) {
    smoother::PointEstimate e;
    e.id = p.id;
    e.known = p.known;
    e.p_W_m = p.known ? p.p_W : Eigen::Vector3d(p.p_W + gaussian3(kSigmaPointStart_m));
    e.P_p_W_m2 = kPointPriorSigma_m * kPointPriorSigma_m * Eigen::Matrix3d::Identity();
    estimates.push_back(e);
  }
  std::vector<smoother::KeyframeInput> keyframes;
  for (int k = 0; k < kKeyframes; ++k) {
    smoother::KeyframeInput in;
    in.frame = k;
    in.t_ns = (k + 1) * 100'000'000;
    const Eigen::Vector3d p_true(kBaseline_m * k / (kKeyframes - 1), 0.0, 0.0);
    in.filter.p_WI_m = p_true + gaussian3(kSigmaPose_m);
    in.filter.P_p_W_m2 = kSigmaPose_m * kSigmaPose_m * Eigen::Matrix3d::Identity();
    in.points = estimates;
    for (const TruePoint& p : scene) {
      Eigen::Vector2d uv;
      EXPECT_TRUE(camera.Project(p.p_W - p_true, &uv) && camera.IsInImage(uv, 0.0)) << p.id;
      uv += Eigen::Vector2d(n(rng), n(rng)) * kSigmaPixel_px;
      if (p.id == kCorruptedId && k == kKeyframes / 2) uv.x() += kOutlierOffset_px;
      in.observations.push_back({p.id, uv});
    }
    keyframes.push_back(std::move(in));
  }
  return keyframes;
}

smoother::SmootherOptions VisionOnly() {
  smoother::SmootherOptions o;
  o.noise.sigma_pixel_px = kSigmaPixel_px;
  o.noise.use_orientation = false;
  o.noise.use_accelerometer = false;
  o.noise.use_gyroscope = false;
  o.start_prior.sigma_focal_scale = 0.0;  // the calibration is the truth here
  return o;
}

class MapCleaningTest : public ::testing::Test {
 protected:
  void SetUp() override {
    camera_ = test::EurocCamera();
    graph_ = std::make_unique<smoother::SmootherGraph>(VisionOnly(), *camera_);
    for (const smoother::KeyframeInput& in : Keyframes(scene_, *camera_)) graph_->AddKeyframe(in);
    options_.solver.max_solve_time_s = 1.0e3;  // bounded by iterations, not by the machine's load
    outcome_ = SolveAndClean(graph_.get(), options_, nullptr);
  }

  const std::vector<TruePoint> scene_ = Scene();
  std::unique_ptr<core::CameraModel> camera_;
  std::unique_ptr<smoother::SmootherGraph> graph_;
  smoother::RefineOptions options_;  // the config's defaults: 2°, 3 σ, 0.05 m
  CleaningOutcome outcome_;
};

TEST_F(MapCleaningTest, EachBadPointIsRemovedForItsReason) {
  ASSERT_FALSE(outcome_.solves.empty());
  EXPECT_TRUE(outcome_.solves.back().IsSolutionUsable());
  EXPECT_TRUE(outcome_.marginal_covariance);
  const std::map<int, RemovalReason> expected = {{kFarId, RemovalReason::kParallax},
                                                 {kLooseId, RemovalReason::kSigma},
                                                 {kCorruptedId, RemovalReason::kResiduals}};
  EXPECT_EQ(outcome_.removed.size(), expected.size());
  for (const auto& [id, reason] : expected) {
    const auto it = outcome_.removed.find(id);
    ASSERT_NE(it, outcome_.removed.end()) << "point " << id << " kept";
    EXPECT_EQ(RemovalReasonName(it->second.reason), std::string(RemovalReasonName(reason))) << id;
  }
  // The figures behind each verdict.
  const smoother::PointDiagnostics& far = outcome_.removed.at(kFarId).diagnostics;
  EXPECT_LT(far.parallax_rad, options_.min_triangulation_angle_deg * M_PI / 180.0);
  const smoother::PointDiagnostics& loose = outcome_.removed.at(kLooseId).diagnostics;
  EXPECT_GT(loose.parallax_rad, options_.min_triangulation_angle_deg * M_PI / 180.0);
  ASSERT_TRUE(loose.covariance_W_m2.has_value());
  EXPECT_GT(LargestSigma(*loose.covariance_W_m2), options_.max_point_sigma_m);
  const smoother::PointDiagnostics& corrupted = outcome_.removed.at(kCorruptedId).diagnostics;
  EXPECT_GT(corrupted.max_residual_sigma, 0.5 * kOutlierOffset_px / kSigmaPixel_px);
  EXPECT_GT(corrupted.rms_residual_sigma, options_.max_reprojection_rms_sigma);
}

TEST_F(MapCleaningTest, GoodPointsAreKeptNearTheTruth) {
  ASSERT_EQ(outcome_.kept.size(), static_cast<size_t>(kGoodPoints));
  const std::map<int, Eigen::Vector3d> points = graph_->Points();
  for (const TruePoint& p : scene_) {
    if (p.known || outcome_.removed.count(p.id)) continue;
    const auto kept = outcome_.kept.find(p.id);
    ASSERT_NE(kept, outcome_.kept.end()) << p.id;
    ASSERT_TRUE(kept->second.covariance_W_m2.has_value()) << p.id;
    const double sigma_m = LargestSigma(*kept->second.covariance_W_m2);
    EXPECT_LE(sigma_m, options_.max_point_sigma_m) << p.id;
    // Consistent residuals: about 1 σ RMS with the simulated noise.
    EXPECT_LT(kept->second.rms_residual_sigma, 2.0) << p.id;
    EXPECT_LT((points.at(p.id) - p.p_W).norm(), kMaxErrorSigmas * sigma_m) << p.id;
  }
}

// The corrupted point left the problem and the problem was solved again without it; the loose
// ones stayed in it (their bearings still constrain the poses), only out of the map.
TEST_F(MapCleaningTest, OnlyTheCorruptedPointLeavesTheProblem) {
  EXPECT_EQ(outcome_.solves.size(), 2u);
  EXPECT_EQ(outcome_.removed.at(kCorruptedId).removed_after_solve, 1);
  EXPECT_EQ(outcome_.removed.at(kFarId).removed_after_solve, 0);
  EXPECT_EQ(outcome_.removed.at(kLooseId).removed_after_solve, 0);
  const std::map<int, Eigen::Vector3d> points = graph_->Points();
  EXPECT_EQ(points.count(kCorruptedId), 0u);
  EXPECT_EQ(points.count(kFarId), 1u);
  EXPECT_EQ(points.count(kLooseId), 1u);
  EXPECT_EQ(graph_->ObservationCount(kCorruptedId), 0);
}

// With a keyframe that sees one point only (two residuals for its six pose parameters) the
// problem is rank-deficient and has no marginal covariance: the sigma test then uses each
// point's covariance given the poses, and the verdicts stay the same.
TEST(MapCleaning, RankDeficientProblemTestsEachPointGivenThePoses) {
  const std::unique_ptr<core::CameraModel> camera = test::EurocCamera();
  const std::vector<TruePoint> scene = Scene();
  smoother::SmootherGraph graph(VisionOnly(), *camera);
  std::vector<smoother::KeyframeInput> keyframes = Keyframes(scene, *camera);
  smoother::KeyframeInput lone = keyframes.back();
  lone.frame += 1;
  lone.t_ns += 100'000'000;
  constexpr int kFirstUnknownId = 4;  // after the four known ones
  ASSERT_FALSE(scene[kFirstUnknownId].known);
  lone.observations = {lone.observations[kFirstUnknownId]};
  ASSERT_EQ(lone.observations[0].feature_id, kFirstUnknownId);
  keyframes.push_back(lone);
  for (const smoother::KeyframeInput& in : keyframes) graph.AddKeyframe(in);
  smoother::RefineOptions options;
  options.solver.max_solve_time_s = 1.0e3;
  const CleaningOutcome outcome = SolveAndClean(&graph, options, nullptr);
  EXPECT_FALSE(outcome.marginal_covariance);
  ASSERT_EQ(outcome.removed.size(), 3u);
  EXPECT_EQ(outcome.removed.at(kFarId).reason, RemovalReason::kParallax);
  EXPECT_EQ(outcome.removed.at(kLooseId).reason, RemovalReason::kSigma);
  EXPECT_EQ(outcome.removed.at(kCorruptedId).reason, RemovalReason::kResiduals);
  EXPECT_EQ(outcome.kept.size(), static_cast<size_t>(kGoodPoints));
  for (const auto& [id, d] : outcome.kept) {
    EXPECT_TRUE(d.covariance_conditional) << id;
    ASSERT_TRUE(d.covariance_W_m2.has_value()) << id;
  }
}

// A removed point takes its residuals (reprojections and prior) with it and never re-enters,
// even when a later keyframe observes it again.
TEST(SmootherGraph, RemovedPointLeavesForGood) {
  const std::unique_ptr<core::CameraModel> camera = test::EurocCamera();
  smoother::SmootherGraph graph(VisionOnly(), *camera);
  const std::vector<smoother::KeyframeInput> keyframes = Keyframes(Scene(), *camera);
  for (int k = 0; k + 1 < kKeyframes; ++k) graph.AddKeyframe(keyframes[k]);
  const int blocks = graph.num_residual_blocks();
  const int observations = graph.ObservationCount(kFarId);
  ASSERT_EQ(observations, kKeyframes - 1);
  graph.RemovePoint(kFarId);
  EXPECT_EQ(graph.num_residual_blocks(), blocks - observations - 1);  // and its prior
  EXPECT_EQ(graph.Points().count(kFarId), 0u);
  graph.AddKeyframe(keyframes.back());
  EXPECT_EQ(graph.Points().count(kFarId), 0u);
  EXPECT_EQ(graph.ObservationCount(kFarId), 0);
}

}  // namespace
}  // namespace mimic::tools::refine
