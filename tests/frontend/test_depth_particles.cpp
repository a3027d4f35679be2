// Depth initialization against a known truth: a feature at 2.0 m along its ray, seen by a
// camera translating sideways, measured with 1 px noise (or found in rendered images).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <opencv2/imgproc.hpp>

#include "frontend/active_search.h"
#include "frontend/depth_particles.h"
#include "frontend/image_patch.h"

namespace mimic::frontend {
namespace {

// Davison's camera without distortion, in the interface frame I (x left, y up, z forward):
// u = u0 - f x / z, v = v0 - f y / z.
constexpr double kFocalPx = 195.0;
constexpr double kU0Px = 162.0;
constexpr double kV0Px = 125.0;
constexpr double kTrueDepthM = 2.0;
constexpr double kStepM = 0.01;       // sideways per frame: 0.3 m/s at 30 Hz
constexpr double kPixelSigmaPx = 1.0; // measurement noise
// Innovation covariance of every particle: the pixel noise plus as much again from the
// camera's pose uncertainty.
constexpr double kInnovationVariancePx2 = 2.0;

Eigen::Vector2d Project(const Eigen::Vector3d& y_I) {
  return {kU0Px - kFocalPx * y_I.x() / y_I.z(), kV0Px - kFocalPx * y_I.y() / y_I.z()};
}

Eigen::Vector3d Ray(const Eigen::Vector2d& uv) {
  return Eigen::Vector3d(-(uv.x() - kU0Px) / kFocalPx, -(uv.y() - kV0Px) / kFocalPx, 1.0).normalized();
}

// The camera at frame k sits at k * kStepM along x (to its left), with the orientation of
// frame 0, where the feature was detected at the origin.
Eigen::Vector3d CameraPosition(int k) { return Eigen::Vector3d(kStepM * k, 0.0, 0.0); }

std::vector<std::optional<PredictedMeasurement>> Predict(const DepthParticles& particles,
                                                         const Eigen::Vector3d& ray, int k) {
  std::vector<std::optional<PredictedMeasurement>> out;
  for (double depth_m : particles.depths_m()) {
    PredictedMeasurement p;
    p.h_px = Project(depth_m * ray - CameraPosition(k));
    p.S_px2 = Eigen::Matrix2d::Identity() * kInnovationVariancePx2;
    out.push_back(p);
  }
  return out;
}

TEST(DepthParticles, PriorIsUniformOverTheRange) {
  const DepthInitOptions options;
  const DepthParticles particles(options);
  ASSERT_EQ(particles.num_particles(), 100);
  EXPECT_DOUBLE_EQ(particles.depths_m().front(), 0.5 + 0.0225);  // centre of the first 4.5 cm cell
  EXPECT_DOUBLE_EQ(particles.depths_m().back(), 5.0 - 0.0225);
  for (double w : particles.weights()) EXPECT_NEAR(w, 0.01, 1e-15);
  // Cell centres plus the cells' own spread give exactly the continuous uniform's moments.
  const DepthEstimate e = particles.Estimate();
  EXPECT_NEAR(e.mean_m, 2.75, 1e-12);
  EXPECT_NEAR(e.variance_m2, 4.5 * 4.5 / 12.0, 1e-12);
  EXPECT_EQ(particles.status(), DepthInitStatus::kInitializing);
}

// Runs one feature until it is promoted or abandoned; returns the frames used.
int RunSimulatedRay(DepthParticles* particles, const Eigen::Vector2d& uv0, std::mt19937* rng) {
  const Eigen::Vector3d ray = Ray(uv0);
  const Eigen::Vector3d point = kTrueDepthM * ray;
  std::normal_distribution<double> noise(0.0, kPixelSigmaPx);
  int k = 0;
  while (particles->status() == DepthInitStatus::kInitializing) {
    ++k;
    const Eigen::Vector2d z = Project(point - CameraPosition(k)) + Eigen::Vector2d(noise(*rng), noise(*rng));
    EXPECT_EQ(particles->Update(Predict(*particles, ray, k), z), DepthUpdate::kApplied) << "frame " << k;
  }
  return k;
}

TEST(DepthParticles, PromotesWithinAFewFramesWithAConsistentEstimate) {
  // Davison's rule (std/mean < 0.3) fires early, while the depth is still uncertain: the
  // promoted Gaussian must then cover the truth (the EKF refines it afterwards).
  const DepthInitOptions options;
  std::mt19937 rng(42);
  int worst_frames = 0;
  double worst_sigmas = 0.0, sum_abs_error = 0.0;
  constexpr int kTrials = 50;
  for (int trial = 0; trial < kTrials; ++trial) {
    DepthParticles particles(options);
    const int frames = RunSimulatedRay(&particles, Eigen::Vector2d(130.0, 100.0), &rng);
    ASSERT_EQ(particles.status(), DepthInitStatus::kPromoted) << "trial " << trial;
    const DepthEstimate e = particles.Estimate();
    EXPECT_LT(e.std_over_mean, options.max_std_over_mean);
    EXPECT_LE(frames, 8) << "trial " << trial;
    EXPECT_EQ(particles.measurements_applied(), frames);
    const double sigmas = std::abs(e.mean_m - kTrueDepthM) / std::sqrt(e.variance_m2);
    EXPECT_LT(sigmas, 3.0) << "trial " << trial << ": " << e.mean_m << " m";
    worst_frames = std::max(worst_frames, frames);
    worst_sigmas = std::max(worst_sigmas, sigmas);
    sum_abs_error += std::abs(e.mean_m - kTrueDepthM);
  }
  std::printf("promoted after at most %d frames; mean |error| %.3f m; worst %.2f sigma\n", worst_frames,
              sum_abs_error / kTrials, worst_sigmas);
}

TEST(DepthParticles, ConvergesToWithinFivePercent) {
  // Kept initializing until std/mean < 1.5 %, the estimate ends within 5 % of the truth.
  DepthInitOptions options;
  options.max_std_over_mean = 0.015;
  options.max_frames = 100;
  std::mt19937 rng(7);
  int worst_frames = 0;
  double worst_error = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    DepthParticles particles(options);
    const int frames = RunSimulatedRay(&particles, Eigen::Vector2d(200.0, 140.0), &rng);
    ASSERT_EQ(particles.status(), DepthInitStatus::kPromoted) << "trial " << trial;
    const double error = std::abs(particles.Estimate().mean_m - kTrueDepthM) / kTrueDepthM;
    EXPECT_LT(error, 0.05) << "trial " << trial;
    EXPECT_LT(particles.num_particles(), 30);  // pruned
    worst_frames = std::max(worst_frames, frames);
    worst_error = std::max(worst_error, error);
  }
  std::printf("std/mean < 1.5 %% after at most %d frames; worst error %.1f %%\n", worst_frames, 100.0 * worst_error);
}

TEST(DepthParticles, InconsistentMeasurementsAreNotAppliedAndTheFeatureIsAbandoned) {
  // The "feature" slides 5 px per frame across the epipolar line: no depth explains it.
  const DepthInitOptions options;
  const Eigen::Vector2d uv0(130.0, 100.0);
  const Eigen::Vector3d ray = Ray(uv0);
  DepthParticles particles(options);
  for (int k = 1; k <= options.max_frames; ++k) {
    ASSERT_EQ(particles.status(), DepthInitStatus::kInitializing);
    const Eigen::Vector2d z = Project(kTrueDepthM * ray - CameraPosition(k)) + Eigen::Vector2d(0.0, 5.0 * k);
    EXPECT_EQ(particles.Update(Predict(particles, ray, k), z), DepthUpdate::kInconsistent);
  }
  EXPECT_EQ(particles.status(), DepthInitStatus::kAbandoned);
  EXPECT_EQ(particles.frames(), options.max_frames);
  EXPECT_EQ(particles.measurements_applied(), 0);
  EXPECT_EQ(particles.num_particles(), 100);  // untouched
}

TEST(DepthParticles, AbandonedWhenNeverMatched) {
  DepthInitOptions options;
  options.max_frames = 5;
  DepthParticles particles(options);
  for (int k = 0; k < 5; ++k) particles.UpdateWithoutMeasurement();
  EXPECT_EQ(particles.status(), DepthInitStatus::kAbandoned);
  EXPECT_STREQ(ToString(particles.status()), "abandoned");
}

TEST(DepthParticles, ParticlesThatDoNotProjectArePruned) {
  const DepthInitOptions options;
  const Eigen::Vector3d ray = Ray(Eigen::Vector2d(130.0, 100.0));
  DepthParticles particles(options);
  auto predictions = Predict(particles, ray, 1);
  for (size_t i = 0; i < predictions.size(); i += 2) predictions[i].reset();
  const Eigen::Vector2d z = Project(kTrueDepthM * ray - CameraPosition(1));
  ASSERT_EQ(particles.Update(predictions, z), DepthUpdate::kApplied);
  EXPECT_LE(particles.num_particles(), 50);
  double total = 0.0;
  for (double w : particles.weights()) total += w;
  EXPECT_NEAR(total, 1.0, 1e-12);
}

// End to end with images: a textured plane 2 m ahead, fronto-parallel, so the sideways motion
// shifts the whole image by f b / Z; the patch is searched in the union of the particles'
// ellipses and the match drives the particles.
TEST(DepthParticles, ConvergesFromMatchesInRenderedImages) {
  constexpr double kPlaneZM = 2.0;
  cv::Mat noise(240, 320, CV_32FC1);
  cv::RNG cv_rng(3);
  cv_rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat texture;
  cv::GaussianBlur(noise, texture, cv::Size(0, 0), 2.0);
  cv::normalize(texture, texture, 20.0, 235.0, cv::NORM_MINMAX);
  auto render = [&](int k) {
    const double du_px = kFocalPx * kStepM * k / kPlaneZM;
    cv::Mat out, grey;
    cv::warpAffine(texture, out, cv::Matx23d(1, 0, du_px, 0, 1, 0), texture.size(), cv::INTER_CUBIC,
                   cv::BORDER_REFLECT);
    out.convertTo(grey, CV_8UC1);
    return grey;
  };
  const Eigen::Vector2d uv0(150.0, 110.0);
  const PatchTemplate patch(CopyPatch(render(0), 150, 110, 11));
  const Eigen::Vector3d ray = Ray(uv0);
  const double true_depth_m = kPlaneZM / ray.z();  // along the ray
  const MatchingOptions matching;
  auto run = [&](const DepthInitOptions& options) {
    DepthParticles particles(options);
    int k = 0;
    while (particles.status() == DepthInitStatus::kInitializing) {
      ++k;
      const auto predictions = Predict(particles, ray, k);
      const MatchResult match = SearchEllipses(render(k), patch, predictions, matching);
      EXPECT_TRUE(match.matched()) << "frame " << k << ": " << ToString(match.outcome);
      if (match.matched()) {
        particles.Update(predictions, match.uv_px);
      } else {
        particles.UpdateWithoutMeasurement();
      }
    }
    const DepthEstimate e = particles.Estimate();
    std::printf("rendered, std/mean < %.3f: %s after %d frames at %.3f m (truth %.3f m), std %.3f m\n",
                options.max_std_over_mean, ToString(particles.status()), k, e.mean_m, true_depth_m,
                std::sqrt(e.variance_m2));
    EXPECT_EQ(particles.status(), DepthInitStatus::kPromoted);
    return std::make_pair(k, e);
  };
  const auto [promoted_after, promoted] = run(DepthInitOptions());
  EXPECT_LE(promoted_after, 8);
  EXPECT_LT(std::abs(promoted.mean_m - true_depth_m), 3.0 * std::sqrt(promoted.variance_m2));
  DepthInitOptions tight;
  tight.max_std_over_mean = 0.015;
  tight.max_frames = 100;
  const auto [converged_after, converged] = run(tight);
  EXPECT_GT(converged_after, promoted_after);
  EXPECT_NEAR(converged.mean_m, true_depth_m, 0.05 * true_depth_m);
}

}  // namespace
}  // namespace mimic::frontend
