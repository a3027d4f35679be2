// Consistency of the whole pipeline (renderer, frontend, filter) on short simulated runs: the
// start of paper_markers (standing, then turning toward the room), over several seeds. The
// pose NEES averaged over the seeds (Bar-Shalom's ANEES) must lie inside its two-sided 95 %
// chi-square bounds, on average over the frames and in most frames, for the position and for
// the orientation (3 dof each).
//
// The simulated sensors are set to the noise the filter assumes, as a consistency test must:
// the orientation sensor's error per axis is the filter's sigma_orientation (on quaternion
// components, so 2·sigma rad), instead of Table I's 1 deg of yaw, which the paper's isotropic
// R_q cannot represent (configs/paper.yaml keeps the paper's value); and the filter's
// accelerometer, gyro and image noise to what the simulation makes (below). With
// configs/paper.yaml's own, larger noises the filter is underconfident here (ANEES 1.25 for
// the position, 1.28 for the orientation); over the whole 63 s of paper_markers it is
// overconfident instead (position NEES about 19): see docs/filter.md.

#include <glog/logging.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/chi_square.h"
#include "core/dataset.h"
#include "tests/backend/estimator_run.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"

namespace mimic {
namespace {

constexpr char kScenario[] = "configs/scenarios/paper_markers.yaml";
constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kDuration_s = 4.0;
constexpr int kSeeds = 10;
constexpr double kConfidence = 0.95;
constexpr double kDof = 3.0;
constexpr double kMinFractionInside = 0.8;  // 95 % bounds; neighbouring frames are correlated
// Frames before this are skipped: the start pose is exact (P = 0) and the first frames'
// NEES divides by a near-zero P.
constexpr int kFirstFrame = 5;
// The rms error of a patch match in these renderings: the known features' matches against
// their true projections on paper_markers, 0.08-0.36 px per axis (configs/paper.yaml's 1 px is
// the paper's, for real images).
constexpr double kMatchSigma_px = 0.35;
// R^WO is the mean of 30 readings (1 s window) of 0.34 deg noise, 0.06 deg, plus the vision
// pose's own error over that second, about 0.1 deg (configs/paper.yaml's 0.01 rad is wider,
// for Table I's 1 deg of yaw).
constexpr double kAlignmentSigma_rad = 0.002;

struct AneesResult {
  double mean = 0.0;
  double fraction_inside = 0.0;
};

AneesResult Anees(const std::vector<std::vector<double>>& nees_per_seed, double lower, double upper) {
  AneesResult r;
  int frames = 0, inside = 0;
  const size_t n = nees_per_seed.front().size();
  for (size_t k = kFirstFrame; k < n; ++k) {
    double sum = 0.0;
    for (const auto& seed : nees_per_seed) sum += seed[k];
    const double average = sum / static_cast<double>(nees_per_seed.size());
    r.mean += average;
    ++frames;
    inside += (average >= lower && average <= upper) ? 1 : 0;
  }
  r.mean /= frames;
  r.fraction_inside = static_cast<double>(inside) / frames;
  return r;
}

TEST(PipelineConsistency, PoseNeesOverTenSeedsIsInsideTheChiSquareBounds) {
  tools::simulate::Scenario scenario = tools::simulate::LoadScenario(kScenario);
  scenario.duration_s = kDuration_s;
  scenario.markers.events.clear();  // their frames lie beyond the shortened duration
  tools::AppConfig config = tools::LoadAppConfig(kConfig);
  const double sigma_rad = 2.0 * config.filter.measurement.sigma_orientation;
  scenario.inertial_unit.orientation.pitch_roll_noise_rad = sigma_rad;
  scenario.inertial_unit.orientation.yaw_noise_rad = sigma_rad;
  // The filter's noise set to what the simulation makes: white noise density times the
  // square root of the rate for the IMU, the measured matching error for the image.
  const double sqrt_rate = std::sqrt(scenario.inertial_unit.imu.rate_hz);
  backend::FilterOptions& filter = config.filter;
  filter.measurement.sigma_accel_mps2 = scenario.inertial_unit.imu.accelerometer_noise_density * sqrt_rate;
  filter.measurement.sigma_gyro_radps = scenario.inertial_unit.imu.gyroscope_noise_density * sqrt_rate;
  filter.measurement.sigma_pixel_px = kMatchSigma_px;
  filter.initial_sigma_alignment_rad = kAlignmentSigma_rad;

  std::vector<std::vector<double>> position(kSeeds), orientation(kSeeds);
  size_t frames = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    test::ScopedTempDir temp("pipeline_consistency");
    tools::simulate::WriteSimulatedDataset(scenario, seed + 1, temp.Join("data"));
    const core::Dataset dataset = core::LoadDataset(temp.Join("data"));
    const test::EstimatorRun run = test::RunEstimator(dataset, config.filter, config.frontend);
    if (seed == 0) frames = run.frames.size();
    ASSERT_EQ(run.frames.size(), frames);
    for (size_t k = 0; k < run.frames.size(); ++k) {
      const test::FrameError& f = run.frames[k];
      ASSERT_TRUE(f.healthy) << "seed " << seed << " frame " << k;
      if (static_cast<int>(k) >= kFirstFrame) {
        ASSERT_TRUE(std::isfinite(f.position_nees) && std::isfinite(f.orientation_nees))
            << "seed " << seed << " frame " << k;
      }
      position[seed].push_back(f.position_nees);
      orientation[seed].push_back(f.orientation_nees);
    }
  }
  const double lower = core::ChiSquareQuantile((1.0 - kConfidence) / 2.0, kDof * kSeeds) / kSeeds;
  const double upper = core::ChiSquareQuantile((1.0 + kConfidence) / 2.0, kDof * kSeeds) / kSeeds;
  const AneesResult p = Anees(position, lower, upper);
  const AneesResult q = Anees(orientation, lower, upper);
  LOG(INFO) << "ANEES over " << kSeeds << " seeds, 95 % bounds [" << lower << ", " << upper
            << "]: position " << p.mean << " (" << 100.0 * p.fraction_inside
            << " % of frames inside), orientation " << q.mean << " (" << 100.0 * q.fraction_inside
            << " % inside)";
  EXPECT_GT(p.mean, lower);
  EXPECT_LT(p.mean, upper);
  EXPECT_GT(q.mean, lower);
  EXPECT_LT(q.mean, upper);
  EXPECT_GE(p.fraction_inside, kMinFractionInside);
  EXPECT_GE(q.fraction_inside, kMinFractionInside);
}

}  // namespace
}  // namespace mimic
