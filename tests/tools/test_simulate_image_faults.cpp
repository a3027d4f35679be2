// faults_lights and faults_cover (issue 18), and the camera gain step: the frames the dataset
// gets (ScenarioCamera renders exactly those) against the same frames without the fault, with
// the same seed and so the same noise draws. Expected values are the scenario's numbers.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/core.hpp>

#include "tests/tools/simulate_fault_scenes.h"
#include "tools/simulate/scenario_camera.h"

namespace mimic::tools::simulate {
namespace {

constexpr std::uint64_t kSeed = 1;

// The first frame at or after t_s.
size_t FrameAt(const ScenarioCamera& camera, double t_s) {
  const std::vector<core::Timestamp_ns>& times = camera.frame_times_ns();
  size_t k = 0;
  while (k < times.size() && times[k] < core::SecondsToNanoseconds(t_s)) ++k;
  return k;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(a != b) == 0; }

// The brightness ratio mean(faulted) / mean(clean) of frame k.
double BrightnessRatio(const ScenarioCamera& faulted, const ScenarioCamera& clean, size_t k) {
  return test::MeanGrey(faulted.Render(k)) / test::MeanGrey(clean.Render(k));
}

// The tolerance on a brightness ratio against the light level. Both frames have the same noise
// draws n and 8-bit rounding, so mean(dim) / mean(clean) = (L mean(r) + mean(n) + e_dim) /
// (mean(r) + mean(n) + e_clean) for the radiance r: the shared noise mean over 76800 pixels
// is ~sigma / 277 = 0.007 grey, the rounding errors average to ~0.001 grey, and the clamping
// at 0 of the darkest dimmed pixels (albedo 15 at level 0.4 is 4.5 grey, 2.25 sigma above 0)
// adds less than 0.01 grey on a mean of ~40: together well under 1e-3 of the ratio. 2e-3
// leaves room for the clamping at 255 a gain would add (none here: the brightest albedo 240
// stays below 255 - 7 sigma).
constexpr double kRatioTolerance = 2e-3;

TEST(SimulateImageFaults, TheLightsDimToTheLevelDuringTheHoldAndComeBack) {
  const Scenario lights = test::CheapRun(test::kFaultsLights);
  const LightChangeOptions& l = lights.faults.image.light_change;
  const ScenarioCamera dimmed(lights, kSeed), clean(test::WithoutSceneFaults(lights), kSeed);
  // The hold, [start + ramp, start + ramp + hold]: its first, middle and last frames.
  const double hold_start_s = l.start_s + l.ramp_s, hold_end_s = hold_start_s + l.hold_s;
  double worst = 0.0;
  for (const double t_s : {hold_start_s, 0.5 * (hold_start_s + hold_end_s), hold_end_s - 1e-3}) {
    const double ratio = BrightnessRatio(dimmed, clean, FrameAt(dimmed, t_s));
    std::cout << "[ figures  ] brightness ratio at " << t_s << " s: " << ratio << " (level " << l.level << ")\n";
    EXPECT_NEAR(ratio, l.level, kRatioTolerance) << "t = " << t_s;
    worst = std::max(worst, std::abs(ratio - l.level));
  }
  std::cout << "[ figures  ] hold: worst |ratio - level| = " << worst << "\n";
  // Half-way down each ramp the light is half-way between 1 and the level (a linear ramp).
  for (const double t_s : {l.start_s + 0.5 * l.ramp_s, hold_end_s + 0.5 * l.ramp_s}) {
    const size_t k = FrameAt(dimmed, t_s);
    const double t_frame_s = core::NanosecondsToSeconds(dimmed.frame_times_ns()[k]);
    const double ramp_fraction = t_frame_s < hold_start_s ? (t_frame_s - l.start_s) / l.ramp_s
                                                          : (l.end_s() - t_frame_s) / l.ramp_s;
    EXPECT_NEAR(BrightnessRatio(dimmed, clean, k), 1.0 + ramp_fraction * (l.level - 1.0), kRatioTolerance)
        << "t = " << t_frame_s;
  }
  // Before the dimming and after the light is back the frames are the clean ones, byte for byte.
  const size_t before = FrameAt(dimmed, l.start_s) - 1, after = FrameAt(dimmed, l.end_s());
  EXPECT_TRUE(SameBytes(dimmed.Render(before), clean.Render(before)));
  EXPECT_TRUE(SameBytes(dimmed.Render(after), clean.Render(after)));
  EXPECT_FALSE(SameBytes(dimmed.Render(before + 2), clean.Render(before + 2)));  // the ramp has begun
}

// An auto-exposure step during the hold: from its time on the frames are the dimmed ones
// times the gain.
TEST(SimulateImageFaults, AnExposureStepMultipliesTheFramesFromItsTime) {
  Scenario stepped = test::CheapRun(test::kFaultsLights);
  constexpr double kStep_s = 7.5, kGain = 2.0;  // mid-hold; 0.4 x 2 keeps 240 below 255
  stepped.faults.image.exposure_step = {kStep_s, kGain};
  const double level = stepped.faults.image.light_change.level;
  const ScenarioCamera camera(stepped, kSeed), clean(test::WithoutSceneFaults(stepped), kSeed);
  const size_t first = FrameAt(camera, kStep_s);
  EXPECT_NEAR(BrightnessRatio(camera, clean, first - 1), level, kRatioTolerance);
  EXPECT_NEAR(BrightnessRatio(camera, clean, first), level * kGain, kRatioTolerance);
  EXPECT_NEAR(BrightnessRatio(camera, clean, first + 30), level * kGain, kRatioTolerance);
  // The step alone, on the clean scenario, before any frame's time: every frame is scaled.
  Scenario gain_only = test::CheapRun(test::kFaultsClean);
  constexpr double kDimGain = 0.5;
  gain_only.faults.image.exposure_step = {0.0, kDimGain};
  const ScenarioCamera half(gain_only, kSeed), full(test::WithoutSceneFaults(gain_only), kSeed);
  EXPECT_NEAR(BrightnessRatio(half, full, 0), kDimGain, kRatioTolerance);
}

// faults_cover: near-black frames, with the sensor noise still on, for exactly the cover's
// frames.
TEST(SimulateImageFaults, ACoveredLensGivesNearBlackNoisyFrames) {
  const Scenario covered_s = test::CheapRun(test::kFaultsCover);
  const LensCoverOptions& c = covered_s.faults.image.lens_cover;
  const double sigma = covered_s.render.noise_sigma_grey;
  const ScenarioCamera covered(covered_s, kSeed), clean(test::WithoutSceneFaults(covered_s), kSeed);
  const size_t first = FrameAt(covered, c.start_s), end = FrameAt(covered, c.end_s());
  // 2 s at 30 Hz.
  EXPECT_EQ(end - first, static_cast<size_t>(std::llround(c.duration_s * covered_s.camera.rate_hz)));
  for (const size_t k : {first, (first + end) / 2, end - 1}) {
    SCOPED_TRACE(k);
    const cv::Mat image = covered.Render(k);
    const double clean_mean = test::MeanGrey(clean.Render(k));
    cv::Scalar mean, deviation;
    cv::meanStdDev(image, mean, deviation);
    // Each pixel is clamp(round(T r + n)): its mean is at most T r plus what clamping at 0
    // adds, E[max(0, -(x + n))] <= sigma / sqrt(2 pi) = 0.4 sigma, plus half a grey level of
    // rounding.
    const double bound = c.transmission * clean_mean + sigma / std::sqrt(2.0 * M_PI) + 0.5;
    std::cout << "[ figures  ] covered frame " << k << ": mean " << mean[0] << " grey (bound " << bound
              << ", clean " << clean_mean << "), standard deviation " << deviation[0] << "\n";
    EXPECT_LT(mean[0], bound);
    // The noise is on: even a zero signal leaves max(0, n) with a deviation of 0.58 sigma.
    EXPECT_GT(deviation[0], 0.5 * sigma);
  }
  EXPECT_TRUE(SameBytes(covered.Render(first - 1), clean.Render(first - 1)));
  EXPECT_TRUE(SameBytes(covered.Render(end), clean.Render(end)));
}

}  // namespace
}  // namespace mimic::tools::simulate
