// faults_dropouts (issue 18): the gaps take out exactly the samples of their intervals from
// cam0, imu0 and orient0, frames are dropped at random at the configured fraction (within a
// binomial bound), every other sample is the clean run's to the byte, the ground truth stays
// complete, and the same seed gives the same bytes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "tests/test_data.h"
#include "tests/tools/simulate_fault_scenes.h"
#include "tests/tools/simulate_test_files.h"
#include "tools/simulate/dropouts.h"
#include "tools/simulate/scenario_camera.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/simulation.h"

namespace mimic::tools::simulate {
namespace {

constexpr std::uint64_t kSeed = 1;
// The last gap (orient0's) ends at 13.5 s; the inertial runs stop a little after it, the camera
// runs after the camera's gap (7.5-8.5 s).
constexpr double kInertialRunEnd_s = 13.6;
constexpr double kCameraRunEnd_s = 8.6;
// Runs that check no images render few: a frame every half second, or every 0.1 s.
constexpr double kInertialRunCameraRate_hz = 2.0;
constexpr double kDeterminismRunCameraRate_hz = 10.0;
// A binomial count lies within this many standard deviations of its mean except with
// probability 1e-4: for one fixed seed the check is deterministic, and a seed that failed it
// would be a broken draw, not bad luck.
constexpr double kBinomialSigmas = 3.9;

// faults_dropouts cut at `end_s`, cheaply.
Scenario DropoutRun(double end_s) {
  Scenario s = test::CheapRun(test::kFaultsDropouts);
  s.duration_s = end_s;
  return s;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The stamp (first field) of a CSV row.
core::Timestamp_ns StampOf(const std::string& row) { return std::stoll(row.substr(0, row.find(','))); }

// The rows of `clean_csv` outside the gaps, and how many were inside: what `faulted_csv` must be.
std::vector<std::string> RowsOutside(const std::string& clean_csv, const std::vector<TimeGapOptions>& gaps,
                                     int* inside) {
  std::vector<std::string> rows;
  *inside = 0;
  for (const std::string& line : Lines(clean_csv)) {
    if (!line.empty() && line[0] != '#' && InAnyGap(gaps, StampOf(line))) {
      ++*inside;
    } else {
      rows.push_back(line);
    }
  }
  return rows;
}

// How many samples of a stream at rate_hz a gap holds: its duration times the rate, for the
// gaps of faults_dropouts (a whole number of periods each).
int SamplesIn(const TimeGapOptions& gap, double rate_hz) {
  const double samples = gap.duration_s * rate_hz;
  EXPECT_NEAR(samples, std::round(samples), 1e-9) << "the test needs whole periods";
  return static_cast<int>(std::llround(samples));
}

TEST(SimulateDropouts, TheInertialGapsTakeOutExactlyTheirSamples) {
  test::ScopedTempDir temp("simulate_dropouts_inertial");
  Scenario faulted = DropoutRun(kInertialRunEnd_s);
  faulted.camera.rate_hz = kInertialRunCameraRate_hz;
  const SimulationSummary summary = Simulate(faulted, kSeed, temp.Join("faulted"));
  Simulate(test::WithoutSceneFaults(faulted), kSeed, temp.Join("clean"));
  const DropoutOptions& d = faulted.faults.dropouts;
  ASSERT_EQ(d.imu_gaps.size(), 1u);
  ASSERT_EQ(d.orientation_gaps.size(), 1u);
  struct Stream {
    const char* csv;
    const std::vector<TimeGapOptions>& gaps;
    double rate_hz;
    int summary_dropped;
  };
  const InertialUnitOptions& unit = faulted.inertial_unit;
  for (const Stream& s : {Stream{"mav0/imu0/data.csv", d.imu_gaps, unit.imu.rate_hz, summary.inertial_samples_dropped},
                          Stream{"mav0/orient0/data.csv", d.orientation_gaps, unit.orientation.rate_hz,
                                 summary.orientation_samples_dropped}}) {
    SCOPED_TRACE(s.csv);
    int inside = 0;
    const std::vector<std::string> expected = RowsOutside(test::ReadAll(temp.Join("clean/") + s.csv), s.gaps, &inside);
    // 0.5 s at 200 Hz and at 30 Hz: 100 and 15 samples.
    EXPECT_EQ(inside, SamplesIn(s.gaps[0], s.rate_hz));
    EXPECT_EQ(s.summary_dropped, inside);
    // Every other row is the clean run's, to the byte (the streams are drawn whole, then thinned).
    EXPECT_EQ(Lines(test::ReadAll(temp.Join("faulted/") + s.csv)), expected);
  }
  // The ground truth is complete.
  const std::string truth = "mav0/state_groundtruth_estimate0/data.csv";
  EXPECT_EQ(test::ReadAll(temp.Join("faulted/") + truth), test::ReadAll(temp.Join("clean/") + truth));
}

TEST(SimulateDropouts, TheCameraGapAndTheRandomDropsTakeOutTheirFrames) {
  test::ScopedTempDir temp("simulate_dropouts_camera");
  const Scenario faulted_s = DropoutRun(kCameraRunEnd_s);
  const SimulationSummary summary = Simulate(faulted_s, kSeed, temp.Join("faulted"));
  const DropoutOptions& d = faulted_s.faults.dropouts;
  ASSERT_EQ(d.camera_gaps.size(), 1u);
  const core::Dataset faulted = core::LoadDataset(temp.Join("faulted"));
  std::set<core::Timestamp_ns> kept;
  for (const core::CameraFrameRef& f : faulted.frames) kept.insert(f.t_ns);
  // Every frame of the schedule is kept, in the gap, or dropped at random.
  const std::vector<core::Timestamp_ns> schedule = SampleTimes_ns(faulted_s.camera.rate_hz, kCameraRunEnd_s);
  int in_gap = 0, in_gap_kept = 0, outside = 0, dropped = 0;
  for (const core::Timestamp_ns t_ns : schedule) {
    if (d.camera_gaps[0].Contains(t_ns)) {
      ++in_gap;
      in_gap_kept += static_cast<int>(kept.count(t_ns));
      continue;
    }
    ++outside;
    if (!kept.count(t_ns)) ++dropped;
  }
  // 1 s at 30 Hz: 30 frames, none of them in the dataset.
  EXPECT_EQ(in_gap, SamplesIn(d.camera_gaps[0], faulted_s.camera.rate_hz));
  EXPECT_EQ(in_gap_kept, 0);
  EXPECT_EQ(summary.frames_dropped_in_gaps, in_gap);
  EXPECT_EQ(summary.frames_dropped_at_random, dropped);
  EXPECT_EQ(static_cast<int>(faulted.frames.size()), outside - dropped);
  EXPECT_EQ(summary.frames, outside - dropped);
  // The random drops: Binomial(outside, fraction).
  const double p = d.camera_drop_fraction;
  const double mean = outside * p, sd = std::sqrt(outside * p * (1.0 - p));
  std::cout << "[ figures  ] camera gap: " << in_gap << " frames; at random " << dropped << " of " << outside
            << " frames dropped (expected " << mean << " +- " << sd << ")\n";
  EXPECT_LE(std::abs(dropped - mean), kBinomialSigmas * sd);
  // A kept frame is the one a run without the dropouts has, to the byte (each frame has its
  // own noise stream): every tenth is rendered again without them.
  const ScenarioCamera clean(test::WithoutSceneFaults(faulted_s), kSeed);
  constexpr size_t kEvery = 10;
  for (size_t i = 0; i < faulted.frames.size(); i += kEvery) {
    const core::CameraFrameRef& f = faulted.frames[i];
    const size_t k = static_cast<size_t>(std::find(schedule.begin(), schedule.end(), f.t_ns) - schedule.begin());
    ASSERT_LT(k, schedule.size()) << f.t_ns;
    const cv::Mat image = cv::imread(f.path, cv::IMREAD_GRAYSCALE);
    EXPECT_EQ(cv::countNonZero(image != clean.Render(k)), 0) << "frame " << k;
  }
  // The dropped frames left no image behind.
  EXPECT_EQ(test::FilesUnder(temp.Join("faulted/mav0/cam0/data")).size(), faulted.frames.size());
}

// Over many seeds the drops keep their fraction, frame by frame independent of the seed's
// neighbours; a seed's pattern is its own.
TEST(SimulateDropouts, TheRandomDropsFollowTheSeed) {
  const Scenario s = LoadScenario(test::kFaultsDropouts);
  const DropoutOptions& d = s.faults.dropouts;
  const std::vector<core::Timestamp_ns> times = SampleTimes_ns(s.camera.rate_hz, s.duration_s);
  constexpr int kSeeds = 50;
  int outside = 0, dropped = 0;
  std::set<std::vector<bool>> patterns;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    std::vector<bool> pattern;
    for (size_t k = 0; k < times.size(); ++k) {
      const FrameDrop drop = CameraFrameDrop(d, seed, k, times[k], false);
      pattern.push_back(drop == FrameDrop::kKept);
      if (drop == FrameDrop::kGap) continue;
      ++outside;
      dropped += static_cast<int>(drop == FrameDrop::kRandom);
    }
    patterns.insert(pattern);
  }
  const double p = d.camera_drop_fraction;
  std::cout << "[ figures  ] " << dropped << " of " << outside << " frames dropped over " << kSeeds
            << " seeds (fraction " << static_cast<double>(dropped) / outside << ", configured " << p << ")\n";
  EXPECT_LE(std::abs(dropped - outside * p), kBinomialSigmas * std::sqrt(outside * p * (1.0 - p)));
  EXPECT_EQ(patterns.size(), static_cast<size_t>(kSeeds));
  // A protected frame (a marker event's) is never dropped at random; a gap's frame always is.
  for (size_t k = 0; k < times.size(); ++k) {
    EXPECT_NE(CameraFrameDrop(d, kSeed, k, times[k], true), FrameDrop::kRandom);
  }
  EXPECT_EQ(CameraFrameDrop(d, kSeed, 0, core::SecondsToNanoseconds(d.camera_gaps[0].start_s), true),
            FrameDrop::kGap);
}

TEST(SimulateDropouts, TheSameSeedGivesTheSameBytes) {
  test::ScopedTempDir temp("simulate_dropouts_determinism");
  Scenario s = DropoutRun(kCameraRunEnd_s);
  s.camera.rate_hz = kDeterminismRunCameraRate_hz;  // fewer frames; the drops' draws are per frame index
  Simulate(s, kSeed, temp.Join("a"));
  Simulate(s, kSeed, temp.Join("b"));
  EXPECT_TRUE(test::FilesUnder(temp.Join("a")) == test::FilesUnder(temp.Join("b")));
  EXPECT_FALSE(test::ReadAll(temp.Join("a/mav0/cam0/data.csv")).empty());
}

}  // namespace
}  // namespace mimic::tools::simulate
