// mimic_simulate's fault scenes (issue 18, the scenario's `faults:` subsections occluder,
// light_change, exposure_step, lens_cover and dropouts): their keys and units, bad values as
// errors naming the file and the key, the four scenario files (faults_clean plus one section),
// a round trip through the scenario writer, and files byte-identical to a run without them
// when they are off. The images and samples they make are tested in test_simulate_occluder,
// test_simulate_image_faults and test_simulate_dropouts.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "tests/child_process.h"
#include "tests/tools/simulate_fault_scenes.h"
#include "tests/tools/simulate_test_files.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scenario_writer.h"
#include "tools/simulate/simulation.h"

namespace mimic::tools::simulate {
namespace {

using ::testing::HasSubstr;

constexpr char kPaperRapid[] = "configs/scenarios/paper_rapid.yaml";  // a 4 s run
constexpr double kDegree = M_PI / 180.0;

// The message of loading paper_rapid.yaml (4 s, the user at the origin) with a `faults:`
// section of these lines added.
std::string ErrorWithFaults(const std::string& section_lines) {
  const std::string anchor = "duration_s: 4.0";
  return test::ScenarioErrorWith(kPaperRapid, anchor, anchor + "\nfaults:\n" + section_lines);
}

// Each of `values`, put between `before` and `after` in the section, is refused naming `key`.
void ExpectEachRefused(const std::string& before, const std::vector<std::string>& values, const std::string& after,
                       const std::string& key) {
  for (const std::string& value : values) {
    EXPECT_THAT(ErrorWithFaults(before + value + after), HasSubstr("key '" + key + "'")) << value;
  }
}

// ---- The sections ------------------------------------------------------------------------------

TEST(SimulateFaultScenes, TheScenariosReadTheirSectionsInTheirUnits) {
  const Scenario occluder = LoadScenario(test::kFaultsOccluder);
  ASSERT_TRUE(occluder.faults.occluder.enabled());
  EXPECT_TRUE(occluder.faults.occluder.size_m.isApprox(Eigen::Vector3d(0.5, 1.75, 0.3)));
  ASSERT_EQ(occluder.faults.occluder.waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(occluder.faults.occluder.first_s(), 5.0);
  EXPECT_DOUBLE_EQ(occluder.faults.occluder.last_s(), 10.0);
  EXPECT_NEAR(occluder.faults.occluder.waypoints[1].yaw_rad, 90.0 * kDegree, 1e-15);  // degrees in the file
  EXPECT_FALSE(occluder.faults.occluder.waypoints[1].stop);
  EXPECT_TRUE(occluder.faults.AnyScene());
  EXPECT_FALSE(occluder.faults.AnyCalibration());

  const LightChangeOptions light = LoadScenario(test::kFaultsLights).faults.image.light_change;
  EXPECT_DOUBLE_EQ(light.start_s, 5.0);
  EXPECT_DOUBLE_EQ(light.ramp_s, 1.0);
  EXPECT_DOUBLE_EQ(light.hold_s, 3.0);
  EXPECT_DOUBLE_EQ(light.level, 0.4);
  EXPECT_DOUBLE_EQ(light.end_s(), 10.0);

  const LensCoverOptions cover = LoadScenario(test::kFaultsCover).faults.image.lens_cover;
  EXPECT_DOUBLE_EQ(cover.start_s, 16.25);
  EXPECT_DOUBLE_EQ(cover.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(cover.transmission, 0.02);

  const DropoutOptions d = LoadScenario(test::kFaultsDropouts).faults.dropouts;
  ASSERT_EQ(d.camera_gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(d.camera_gaps[0].start_s, 7.5);
  EXPECT_DOUBLE_EQ(d.camera_gaps[0].duration_s, 1.0);
  ASSERT_EQ(d.imu_gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(d.imu_gaps[0].duration_s, 0.5);
  ASSERT_EQ(d.orientation_gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(d.orientation_gaps[0].duration_s, 0.5);
  EXPECT_DOUBLE_EQ(d.camera_drop_fraction, 0.1);

  // Without the sections nothing is on.
  const Scenario clean = LoadScenario(test::kFaultsClean);
  EXPECT_FALSE(clean.faults.AnyScene());
  EXPECT_FALSE(clean.faults.occluder.enabled());
  EXPECT_EQ(ErrorWithFaults("  light_change: {}\n  lens_cover: {}\n  exposure_step: {}\n  dropouts: {}\n"),
            "no error");  // empty sections: the defaults, which change nothing
  EXPECT_EQ(ErrorWithFaults("  exposure_step: {t_s: 1.0, gain: 2.0}\n  lens_cover: {start_s: 0.0, duration_s: 4.0}\n"),
            "no error");  // a fault may fill the run to its end
}

TEST(SimulateFaultScenes, BadValuesAreErrorsNamingTheKey) {
  // Light change: a level in (0, 1], durations not negative, inside the 4 s run.
  ExpectEachRefused("  light_change: {start_s: 0.5, level: ", {"0", "0.0", "-0.4", "1.5", ".nan"}, "}\n",
                    "faults.light_change.level");
  EXPECT_THAT(ErrorWithFaults("  light_change: {start_s: 0.5, level: 0.4}\n"),
              HasSubstr("key 'faults.light_change': the light change (start_s + 2 ramp_s + hold_s) ends at 5.5"));
  EXPECT_THAT(ErrorWithFaults("  light_change: {ramp_s: -1.0, level: 0.4}\n"),
              HasSubstr("key 'faults.light_change.ramp_s'"));
  EXPECT_THAT(ErrorWithFaults("  light_change: {hold_s: -0.5, level: 0.4}\n"),
              HasSubstr("key 'faults.light_change.hold_s'"));
  EXPECT_THAT(ErrorWithFaults("  light_change: {start_s: -1.0, ramp_s: 0.5, hold_s: 1.0, level: 0.4}\n"),
              HasSubstr("key 'faults.light_change.start_s'"));
  EXPECT_THAT(ErrorWithFaults("  light_change: {start: 1.0}\n"), HasSubstr("unknown key 'faults.light_change.start'"));
  // Gain step: a positive gain up to 16, inside the run.
  ExpectEachRefused("  exposure_step: {t_s: 1.0, gain: ", {"0", "-2.0", "17.0"}, "}\n", "faults.exposure_step.gain");
  EXPECT_THAT(ErrorWithFaults("  exposure_step: {t_s: 4.5, gain: 2.0}\n"),
              HasSubstr("key 'faults.exposure_step.t_s': the step at 4.5"));
  // Lens cover: a transmission in [0, 1), a duration not negative, inside the run.
  ExpectEachRefused("  lens_cover: {duration_s: 1.0, transmission: ", {"1.0", "1.5", "-0.1"}, "}\n",
                    "faults.lens_cover.transmission");
  EXPECT_THAT(ErrorWithFaults("  lens_cover: {start_s: 1.0, duration_s: -2.0}\n"),
              HasSubstr("key 'faults.lens_cover.duration_s'"));
  EXPECT_THAT(ErrorWithFaults("  lens_cover: {start_s: 3.0, duration_s: 2.0}\n"),
              HasSubstr("key 'faults.lens_cover.duration_s': the cover (start_s + duration_s) ends at 5"));
  // Gaps: a positive duration, a start not negative, in order and apart, inside the run.
  EXPECT_THAT(ErrorWithFaults("  dropouts:\n    camera_gaps:\n      - {start_s: 1.0, duration_s: -0.5}\n"),
              HasSubstr("key 'faults.dropouts.camera_gaps[0].duration_s'"));
  EXPECT_THAT(ErrorWithFaults("  dropouts:\n    imu_gaps:\n      - {start_s: 1.0, duration_s: 0.0}\n"),
              HasSubstr("key 'faults.dropouts.imu_gaps[0].duration_s': must be positive"));
  EXPECT_THAT(ErrorWithFaults("  dropouts:\n    imu_gaps:\n      - {start_s: -1.0, duration_s: 0.5}\n"),
              HasSubstr("key 'faults.dropouts.imu_gaps[0].start_s'"));
  EXPECT_THAT(ErrorWithFaults("  dropouts:\n    orientation_gaps:\n      - {start_s: 3.8, duration_s: 0.5}\n"),
              HasSubstr("key 'faults.dropouts.orientation_gaps[0].duration_s': the gap from 3.8"));
  EXPECT_THAT(ErrorWithFaults("  dropouts:\n    camera_gaps:\n      - {start_s: 5.0, duration_s: 0.5}\n"),
              HasSubstr("ends at 5.5"));  // wholly after the run
  EXPECT_THAT(ErrorWithFaults("  dropouts:\n    camera_gaps:\n      - {start_s: 1.0, duration_s: 1.0}\n"
                              "      - {start_s: 1.5, duration_s: 1.0}\n"),
              HasSubstr("key 'faults.dropouts.camera_gaps[1].start_s': gaps must be in time order and apart"));
  EXPECT_THAT(ErrorWithFaults("  dropouts:\n    camera_gaps:\n      - {start_s: 1.0}\n"),
              HasSubstr("key 'faults.dropouts.camera_gaps[0].duration_s'"));
  ExpectEachRefused("  dropouts: {camera_drop_fraction: ", {"1.0", "-0.1", "2"}, "}\n",
                    "faults.dropouts.camera_drop_fraction");
  // A camera gap must not take a marker event's frame (paper_markers': frame 1550 at 51.67 s).
  const std::string anchor = "duration_s: 63.5";
  const auto markers_with = [&anchor](const std::string& gap) {
    return test::ScenarioErrorWith("configs/scenarios/paper_markers.yaml", anchor,
                                   anchor + "\nfaults:\n  dropouts:\n    camera_gaps:\n      - " + gap + "\n");
  };
  EXPECT_THAT(markers_with("{start_s: 51.6, duration_s: 0.1}"),
              HasSubstr("key 'faults.dropouts.camera_gaps': a gap drops frame 1550, a marker event's"));
  EXPECT_EQ(markers_with("{start_s: 51.7, duration_s: 0.1}"), "no error");
  EXPECT_THAT(ErrorWithFaults("  dropouts: {camera_drop_rate: 0.1}\n"),
              HasSubstr("unknown key 'faults.dropouts.camera_drop_rate'"));
}

// paper_rapid's user stands at the origin; the room and boxes are paper_markers'.
TEST(SimulateFaultScenes, AnOccluderMustWalkInsideTheRoomClearOfBoxesAndTheUser) {
  const auto occluder = [](const std::string& size, const std::string& waypoints) {
    return ErrorWithFaults("  occluder:\n    size_m: " + size + "\n    waypoints:\n" + waypoints);
  };
  const std::string person = "[0.5, 1.75, 0.3]";
  EXPECT_EQ(occluder(person, "      - {t_s: 0.5, x_m: -0.3, z_m: 1.3}\n      - {t_s: 3.0, x_m: 1.0, z_m: 1.3}\n"),
            "no error");
  EXPECT_THAT(occluder(person, "      - {t_s: 0.5, x_m: 0.0, z_m: 1.3}\n      - {t_s: 4.5, x_m: 1.0, z_m: 1.3}\n"),
              HasSubstr("key 'faults.occluder.waypoints[1].t_s': the occluder's walk ends at 4.5"));
  EXPECT_THAT(occluder(person, "      - {t_s: 0.5, x_m: 0.0, z_m: 1.3}\n      - {t_s: 3.0, x_m: 3.4, z_m: 1.3}\n"),
              HasSubstr("key 'faults.occluder.waypoints': the occluder leaves the room"));
  // The known box stands at x 0-0.3 m, z 0.75-1.0 m.
  EXPECT_THAT(occluder(person, "      - {t_s: 0.5, x_m: 0.15, z_m: 0.9}\n"),
              HasSubstr("the occluder walks into box 'known_box'"));
  // The interface is at the origin (and the known box to the left of this path).
  EXPECT_THAT(occluder(person, "      - {t_s: 0.5, x_m: -0.26, z_m: 1.3}\n      - {t_s: 3.0, x_m: -0.26, z_m: 0.1}\n"),
              HasSubstr("the occluder comes within 0.05"));
  EXPECT_THAT(occluder("[0.5, 3.5, 0.3]", "      - {t_s: 0.5, x_m: 0.0, z_m: 1.3}\n"),
              HasSubstr("key 'faults.occluder.size_m"));
  EXPECT_THAT(occluder("[0.5, 2.99, 0.3]", "      - {t_s: 0.5, x_m: 0.0, z_m: 1.3}\n"),
              HasSubstr("key 'faults.occluder.size_m': the occluder is 2.99"));
  EXPECT_THAT(occluder("[0.5, 0.0, 0.3]", "      - {t_s: 0.5, x_m: 0.0, z_m: 1.3}\n"),
              HasSubstr("key 'faults.occluder.size_m[1]'"));
  EXPECT_THAT(occluder(person, "      - {t_s: 1.5, x_m: 0.0, z_m: 1.3}\n      - {t_s: 1.5, x_m: 1.0, z_m: 1.3}\n"),
              HasSubstr("key 'faults.occluder.waypoints[1].t_s': waypoint times must increase strictly"));
  EXPECT_THAT(occluder(person, "      - {t_s: -1.0, x_m: 0.0, z_m: 1.3}\n"),
              HasSubstr("key 'faults.occluder.waypoints[0].t_s'"));
  EXPECT_THAT(ErrorWithFaults("  occluder:\n    size_m: [0.5, 1.75, 0.3]\n"),
              HasSubstr("key 'faults.occluder.waypoints'"));
  EXPECT_THAT(occluder(person, "      - {t_s: 0.5, x_m: 0.0, z_m: 1.3, speed_mps: 1.0}\n"),
              HasSubstr("unknown key 'faults.occluder.waypoints[0].speed_mps'"));
}

// mimic_simulate itself: exit status 2, the file and the key in the message, nothing written.
TEST(SimulateFaultScenes, ABadFaultValueIsBadInputForTheTool) {
  test::ScopedTempDir temp("simulate_fault_scenes_tool");
  const std::string bad = temp.Join("bad_lights.yaml");
  std::string text = test::ReadAll(test::kFaultsLights);
  const std::string level = "level: 0.4";
  ASSERT_NE(text.find(level), std::string::npos);
  text.replace(text.find(level), level.size(), "level: 1.4");
  std::ofstream(bad) << text;
  const std::string out = temp.Join("out"), log = temp.Join("stderr.log");
  test::ChildProcess child(test::BinaryPath("mimic_simulate"), {"--scenario", bad, "--out", out}, log);
  ASSERT_TRUE(child.started());
  EXPECT_EQ(child.Wait(60.0), 2);
  EXPECT_THAT(test::ReadAll(log), HasSubstr(bad + ": key 'faults.light_change.level': value 1.4"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

// ---- The scenario files ------------------------------------------------------------------------

// faults_occluder, faults_lights and faults_dropouts are faults_clean plus their section;
// faults_cover is faults_clean run 6 s longer (its comment says why) plus its section.
TEST(SimulateFaultScenes, TheScenariosAreFaultsCleanPlusTheirSection) {
  const Scenario clean = LoadScenario(test::kFaultsClean);
  for (const char* path : {test::kFaultsOccluder, test::kFaultsLights, test::kFaultsCover, test::kFaultsDropouts}) {
    SCOPED_TRACE(path);
    const Scenario s = LoadScenario(path);
    EXPECT_TRUE(s.faults.AnyScene());
    EXPECT_FALSE(s.faults.AnyCalibration());
    Scenario reference = clean;
    reference.duration_s = s.duration_s;
    EXPECT_EQ(ScenarioYaml(test::WithoutSceneFaults(s), ""), ScenarioYaml(reference, ""));
  }
  EXPECT_DOUBLE_EQ(LoadScenario(test::kFaultsCover).duration_s, 21.0);
  EXPECT_DOUBLE_EQ(LoadScenario(test::kFaultsOccluder).duration_s, clean.duration_s);
}

// The cover: the user keeps walking about 0.5 m and turning up to 30 deg while the
// lens is covered.
TEST(SimulateFaultScenes, WhileTheLensIsCoveredTheUserWalksAndTurns) {
  const Scenario s = LoadScenario(test::kFaultsCover);
  const LensCoverOptions& cover = s.faults.image.lens_cover;
  const MotionModel motion(s.motion);
  constexpr double kStep_s = 0.01;
  double path_m = 0.0;
  Eigen::Vector3d previous = motion.StateAt(cover.start_s).p_WI_m;
  for (double t = cover.start_s + kStep_s; t <= cover.end_s() + 1e-9; t += kStep_s) {
    const Eigen::Vector3d p = motion.StateAt(t).p_WI_m;
    path_m += std::hypot(p.x() - previous.x(), p.z() - previous.z());  // on the floor plane
    previous = p;
  }
  const Eigen::Matrix3d R_start = motion.StateAt(cover.start_s).R_WI, R_end = motion.StateAt(cover.end_s()).R_WI;
  const double turn_deg = Eigen::AngleAxisd(R_start.transpose() * R_end).angle() / kDegree;
  std::cout << "[ figures  ] while covered the interface walks " << path_m << " m and turns " << turn_deg
            << " deg\n";
  EXPECT_GT(path_m, 0.4);
  EXPECT_LT(path_m, 0.6);
  EXPECT_GT(turn_deg, 10.0);
  EXPECT_LE(turn_deg, 30.0);
}

// ---- The scenario writer -----------------------------------------------------------------------

void ExpectSameSceneFaults(const FaultOptions& a, const FaultOptions& b) {
  ASSERT_EQ(a.occluder.waypoints.size(), b.occluder.waypoints.size());
  EXPECT_TRUE(a.occluder.size_m == b.occluder.size_m);
  for (size_t i = 0; i < a.occluder.waypoints.size(); ++i) {
    const OccluderWaypointOptions &wa = a.occluder.waypoints[i], &wb = b.occluder.waypoints[i];
    EXPECT_EQ(wa.t_s, wb.t_s);
    EXPECT_EQ(wa.x_m, wb.x_m);
    EXPECT_EQ(wa.z_m, wb.z_m);
    EXPECT_NEAR(wa.yaw_rad, wb.yaw_rad, 1e-15);  // through degrees
    EXPECT_EQ(wa.stop, wb.stop);
  }
  const ImageFaultOptions &ia = a.image, &ib = b.image;
  EXPECT_EQ(ia.light_change.start_s, ib.light_change.start_s);
  EXPECT_EQ(ia.light_change.ramp_s, ib.light_change.ramp_s);
  EXPECT_EQ(ia.light_change.hold_s, ib.light_change.hold_s);
  EXPECT_EQ(ia.light_change.level, ib.light_change.level);
  EXPECT_EQ(ia.exposure_step.t_s, ib.exposure_step.t_s);
  EXPECT_EQ(ia.exposure_step.gain, ib.exposure_step.gain);
  EXPECT_EQ(ia.lens_cover.start_s, ib.lens_cover.start_s);
  EXPECT_EQ(ia.lens_cover.duration_s, ib.lens_cover.duration_s);
  EXPECT_EQ(ia.lens_cover.transmission, ib.lens_cover.transmission);
  const auto same_gaps = [](const std::vector<TimeGapOptions>& x, const std::vector<TimeGapOptions>& y) {
    ASSERT_EQ(x.size(), y.size());
    for (size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].start_s, y[i].start_s);
      EXPECT_EQ(x[i].duration_s, y[i].duration_s);
    }
  };
  same_gaps(a.dropouts.camera_gaps, b.dropouts.camera_gaps);
  same_gaps(a.dropouts.imu_gaps, b.dropouts.imu_gaps);
  same_gaps(a.dropouts.orientation_gaps, b.dropouts.orientation_gaps);
  EXPECT_EQ(a.dropouts.camera_drop_fraction, b.dropouts.camera_drop_fraction);
}

// Written out and read back.
Scenario RoundTrip(const Scenario& s, const test::ScopedTempDir& temp) {
  const std::string path = temp.Join("written.yaml");
  WriteScenarioFile(s, "round trip", path);
  return LoadScenario(path);
}

TEST(SimulateFaultScenes, EveryKeyRoundTripsThroughTheScenarioWriter) {
  test::ScopedTempDir temp("simulate_fault_scenes_writer");
  for (const char* path : {test::kFaultsOccluder, test::kFaultsLights, test::kFaultsCover, test::kFaultsDropouts}) {
    SCOPED_TRACE(path);
    const Scenario s = LoadScenario(path);
    ExpectSameSceneFaults(RoundTrip(s, temp).faults, s.faults);
  }
  // Every fault at once, at values that are no file's, with the calibration faults too.
  Scenario all = LoadScenario(test::kFaultsOccluder);
  all.faults.image = LoadScenario(test::kFaultsLights).faults.image;
  all.faults.image.light_change.level = 0.55;
  all.faults.image.exposure_step = {7.25, 1.75};
  all.faults.image.lens_cover = {11.125, 0.75, 0.0};
  all.faults.dropouts = LoadScenario(test::kFaultsDropouts).faults.dropouts;
  all.faults.dropouts.imu_gaps.push_back({12.5, 0.125});
  all.faults.dropouts.camera_drop_fraction = 0.0625;
  all.faults.camera_focal_scale = 1.05;
  all.faults.camera_stamp_offset_s = 0.04;
  all.faults.camera_stamp_drift_s_per_s = 0.001;
  const Scenario back = RoundTrip(all, temp);
  ExpectSameSceneFaults(back.faults, all.faults);
  EXPECT_EQ(back.faults.camera_focal_scale, all.faults.camera_focal_scale);
  EXPECT_EQ(back.faults.camera_stamp_offset_s, all.faults.camera_stamp_offset_s);
  EXPECT_EQ(back.faults.camera_stamp_drift_s_per_s, all.faults.camera_stamp_drift_s_per_s);
  // A scenario without faults gets no section.
  EXPECT_EQ(ScenarioYaml(LoadScenario(test::kFaultsClean), "").find("faults:"), std::string::npos);
}

// ---- Off means off -----------------------------------------------------------------------------

TEST(SimulateFaultScenes, SectionsAtTheirDefaultsWriteTheFilesOfAScenarioWithoutThem) {
  constexpr double kDuration_s = 0.1;
  test::ScopedTempDir temp("simulate_fault_scenes_defaults");
  const std::string with_defaults = temp.Join("defaults.yaml");
  std::ofstream(with_defaults) << test::ReadAll(test::kFaultsClean)
                               << "faults:\n"
                                  "  light_change: {start_s: 0.0, ramp_s: 1.0, hold_s: 3.0, level: 1.0}\n"
                                  "  exposure_step: {t_s: 0.0, gain: 1.0}\n"
                                  "  lens_cover: {start_s: 0.0, duration_s: 0.0, transmission: 0.02}\n"
                                  "  dropouts: {camera_drop_fraction: 0.0}\n";
  Scenario without = test::CheapRun(test::kFaultsClean), with = test::CheapRun(with_defaults);
  without.duration_s = with.duration_s = kDuration_s;
  EXPECT_FALSE(with.faults.Any());
  Simulate(without, 1, temp.Join("without"));
  Simulate(with, 1, temp.Join("with"));
  EXPECT_TRUE(test::FilesUnder(temp.Join("without")) == test::FilesUnder(temp.Join("with")));
}

}  // namespace
}  // namespace mimic::tools::simulate
