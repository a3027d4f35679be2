// mimic_simulate's injected calibration faults (the scenario's `faults:` section, for the
// consistency monitor of issue #7): the section's keys and their errors, a focal-length fault
// that changes cam0/sensor.yaml and nothing else, and a mounting fault that turns the
// orientation and inertial samples into the tilted S while every sensor.yaml keeps the nominal
// mounting. The expected values come from the scenario's numbers and the motion model, not
// from an earlier run of the code.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "core/dataset.h"
#include "tests/test_data.h"
#include "tests/tools/simulate_test_files.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/orientation_sensor.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"

namespace mimic::tools::simulate {
namespace {

using ::testing::HasSubstr;

// Tests run from the project root (tests/CMakeLists.txt).
constexpr char kPaperMarkers[] = "configs/scenarios/paper_markers.yaml";
constexpr char kPaperRapid[] = "configs/scenarios/paper_rapid.yaml";
constexpr char kFaultsClean[] = "configs/scenarios/faults_clean.yaml";
constexpr char kFaultsFocal[] = "configs/scenarios/faults_focal_5pct.yaml";
constexpr char kFaultsMount[] = "configs/scenarios/faults_mount_3deg.yaml";

// What the fault files say (their `faults:` sections) and paper_markers' true camera.
constexpr double kFocalScale = 1.05;
constexpr double kMountErrorZ_deg = 3.0;
constexpr double kTrueFocal_px = 195.0;
constexpr double kTrueCu_px = 162.0;
constexpr double kTrueCv_px = 125.0;
constexpr double kFaultFilesDuration_s = 15.0;

constexpr double kDegree = M_PI / 180.0;
// Doubles through the CSVs (shortest round-trip) and a few rotations: far below this.
constexpr double kTolerance = 1e-9;

// The message of loading paper_rapid.yaml with a `faults:` section of these lines added.
std::string ErrorWithFaults(const std::string& section_lines) {
  const std::string anchor = "duration_s: 4.0";
  return test::ScenarioErrorWith(kPaperRapid, anchor, anchor + "\nfaults:\n" + section_lines);
}

// ---- The section ---------------------------------------------------------------------------

TEST(SimulateFaults, WithoutTheSectionNothingIsInjected) {
  const Scenario s = LoadScenario(kPaperRapid);
  EXPECT_EQ(s.faults.camera_focal_scale, 1.0);
  EXPECT_TRUE(s.faults.orientation_mount_error_S_rad.isZero(0.0));
  EXPECT_FALSE(s.faults.Any());
}

TEST(SimulateFaults, TheSectionIsReadInItsUnits) {
  EXPECT_EQ(ErrorWithFaults("  camera_focal_scale: 0.51\n  orientation_mount_error_deg: [20.0, -20.0, 9.9]\n"),
            "no error");
  EXPECT_EQ(ErrorWithFaults("  camera_focal_scale: 1.99\n"), "no error");
  EXPECT_EQ(ErrorWithFaults("  {}\n"), "no error");  // an empty section: the defaults

  const Scenario focal = LoadScenario(kFaultsFocal);
  EXPECT_DOUBLE_EQ(focal.faults.camera_focal_scale, kFocalScale);
  EXPECT_TRUE(focal.faults.orientation_mount_error_S_rad.isZero(0.0));
  const Scenario mount = LoadScenario(kFaultsMount);
  EXPECT_EQ(mount.faults.camera_focal_scale, 1.0);
  // Degrees in the file, radians in the options.
  EXPECT_TRUE(mount.faults.orientation_mount_error_S_rad.isApprox(Eigen::Vector3d(0.0, 0.0, kMountErrorZ_deg * kDegree),
                                                                  1e-15));
  EXPECT_TRUE(mount.faults.Any());
  EXPECT_FALSE(LoadScenario(kFaultsClean).faults.Any());
}

TEST(SimulateFaults, BadValuesAreErrorsNamingTheKey) {
  EXPECT_THAT(ErrorWithFaults("  camera_focal_scal: 1.05\n"), HasSubstr("unknown key 'faults.camera_focal_scal'"));
  EXPECT_THAT(ErrorWithFaults("  camera_focal_scale: wide\n"),
              HasSubstr("key 'faults.camera_focal_scale': expected a number"));
  EXPECT_THAT(ErrorWithFaults("  camera_focal_scale: .inf\n"),
              HasSubstr("key 'faults.camera_focal_scale': expected a finite number"));
  EXPECT_THAT(ErrorWithFaults("  camera_focal_scale: .nan\n"),
              HasSubstr("key 'faults.camera_focal_scale': expected a finite number"));
  // The interval is open: both ends are refused.
  for (const char* bad : {"0.5", "2.0", "0.2", "3.0", "-1.05", "0"}) {
    EXPECT_THAT(ErrorWithFaults(std::string("  camera_focal_scale: ") + bad + "\n"),
                HasSubstr("key 'faults.camera_focal_scale': value"))
        << bad;
  }
  EXPECT_THAT(ErrorWithFaults("  orientation_mount_error_deg: [0.0, 3.0]\n"),
              HasSubstr("key 'faults.orientation_mount_error_deg': expected 3 numbers"));
  EXPECT_THAT(ErrorWithFaults("  orientation_mount_error_deg: 3.0\n"),
              HasSubstr("key 'faults.orientation_mount_error_deg': expected a list"));
  EXPECT_THAT(ErrorWithFaults("  orientation_mount_error_deg: [0.0, .nan, 0.0]\n"),
              HasSubstr("key 'faults.orientation_mount_error_deg[1]': expected a finite number"));
  EXPECT_THAT(ErrorWithFaults("  orientation_mount_error_deg: [0.0, 0.0, -.inf]\n"),
              HasSubstr("key 'faults.orientation_mount_error_deg[2]': expected a finite number"));
  // The norm must be below 30 deg: sqrt(20^2 + 20^2 + 10^2) = 30 exactly is refused.
  EXPECT_THAT(ErrorWithFaults("  orientation_mount_error_deg: [20.0, 20.0, 10.0]\n"),
              HasSubstr("key 'faults.orientation_mount_error_deg': the rotation's norm 30 deg"));
  EXPECT_THAT(ErrorWithFaults("  orientation_mount_error_deg: [0.0, 45.0, 0.0]\n"),
              HasSubstr("key 'faults.orientation_mount_error_deg'"));
  // Camera stamps: late only (an early stamp could go below 0), by at most 0.5 s, with a
  // drift of at most 1 %.
  for (const char* bad : {"-0.01", "0.6", "1"}) {
    EXPECT_THAT(ErrorWithFaults(std::string("  camera_stamp_offset_s: ") + bad + "\n"),
                HasSubstr("key 'faults.camera_stamp_offset_s'"))
        << bad;
  }
  for (const char* bad : {"-1e-4", "0.02", ".nan"}) {
    EXPECT_THAT(ErrorWithFaults(std::string("  camera_stamp_drift_s_per_s: ") + bad + "\n"),
                HasSubstr("key 'faults.camera_stamp_drift_s_per_s'"))
        << bad;
  }
  EXPECT_THAT(test::ScenarioErrorWith(kPaperRapid, "duration_s: 4.0", "duration_s: 4.0\nfaults: 1.05"),
              HasSubstr("key 'faults': expected a map"));
}

// ---- The scenario files ------------------------------------------------------------------------

TEST(SimulateFaults, TheFaultScenariosAreTheFirst15sOfPaperMarkers) {
  const Scenario paper = LoadScenario(kPaperMarkers);
  const MotionModel paper_motion(paper.motion);
  for (const char* path : {kFaultsClean, kFaultsFocal, kFaultsMount}) {
    SCOPED_TRACE(path);
    const Scenario s = LoadScenario(path);
    EXPECT_DOUBLE_EQ(s.duration_s, kFaultFilesDuration_s);
    EXPECT_EQ(s.seed, paper.seed);
    EXPECT_TRUE(s.markers.events.empty());
    EXPECT_EQ(s.markers.map.objects.size(), paper.markers.map.objects.size());
    // The true camera and the nominal mounting are paper_markers' (the faults are elsewhere).
    EXPECT_DOUBLE_EQ(s.camera.fu_px, kTrueFocal_px);
    EXPECT_DOUBLE_EQ(s.camera.fv_px, kTrueFocal_px);
    EXPECT_TRUE(s.camera.radtan == paper.camera.radtan);
    EXPECT_TRUE(s.inertial_unit.q_IS.coeffs() == paper.inertial_unit.q_IS.coeffs());
    EXPECT_DOUBLE_EQ(s.inertial_unit.orientation.yaw_offset_O_rad, paper.inertial_unit.orientation.yaw_offset_O_rad);
    // The same motion, to the bit, over the 15 s.
    const MotionModel motion(s.motion);
    for (double t = 0.0; t <= s.duration_s; t += 0.05) {
      const InterfaceState a = motion.StateAt(t), b = paper_motion.StateAt(t);
      EXPECT_TRUE(a.p_WI_m == b.p_WI_m && a.R_WI == b.R_WI) << "t = " << t;
    }
  }
}

// faults_mount_3deg's error must be observable early: perpendicular to the axis the user
// rotates about in the first seconds (a constant error about that axis commutes with the
// motion and the filter's R^WO alignment absorbs it).
TEST(SimulateFaults, TheMountErrorIsPerpendicularToTheEarlyRotation) {
  const Scenario s = LoadScenario(kFaultsMount);
  const MotionModel motion(s.motion);
  const Eigen::Vector3d axis_S = s.faults.orientation_mount_error_S_rad.normalized();
  // The look left and right, before the user looks down at 11 s.
  constexpr double kFrom_s = 3.0, kTo_s = 10.0, kStep_s = 0.01;
  double along = 0.0, total = 0.0;
  for (double t = kFrom_s; t <= kTo_s; t += kStep_s) {
    const InterfaceState state = motion.StateAt(t);
    const Eigen::Vector3d w_S = (state.R_WI * s.inertial_unit.q_IS.toRotationMatrix()).transpose() * state.w_W_radps;
    along += std::pow(w_S.dot(axis_S), 2);
    total += w_S.squaredNorm();
  }
  EXPECT_GT(total, 0.0);
  // The rate about the error's axis carries less than 1 % of the rotation's energy.
  EXPECT_LT(along / total, 0.01);
}

// ---- Simulated runs ---------------------------------------------------------------------------

// The scenario at `path`, cut to `duration_s` and rendered cheaply (one ray per pixel, no
// blur): these tests compare files and samples, not image quality.
Scenario ShortRun(const std::string& path, double duration_s) {
  Scenario s = LoadScenario(path);
  s.duration_s = duration_s;
  s.render.samples_per_pixel = 1;
  s.render.exposure_s = 0.0;
  return s;
}

constexpr char kCameraYaml[] = "mav0/cam0/sensor.yaml";
constexpr char kImuCsv[] = "mav0/imu0/data.csv";
constexpr char kOrientationCsv[] = "mav0/orient0/data.csv";

// The files of `a` and `b` that differ.
std::set<std::string> DifferingFiles(const std::string& a, const std::string& b) {
  const std::map<std::string, std::string> fa = test::FilesUnder(a), fb = test::FilesUnder(b);
  std::set<std::string> differ;
  for (const auto& [name, bytes] : fa) {
    if (!fb.count(name) || fb.at(name) != bytes) differ.insert(name);
  }
  for (const auto& [name, bytes] : fb) {
    if (!fa.count(name)) differ.insert(name);
  }
  return differ;
}

TEST(SimulateFaults, FocalScaleChangesTheRecordedFocalLengthAndNothingElse) {
  constexpr double kDuration_s = 0.2;  // 7 frames
  constexpr std::uint64_t kSeed = 3;
  test::ScopedTempDir temp("simulate_faults_focal");
  Simulate(ShortRun(kFaultsClean, kDuration_s), kSeed, temp.Join("clean"));
  Simulate(ShortRun(kFaultsFocal, kDuration_s), kSeed, temp.Join("focal"));

  const core::Dataset clean = core::LoadDataset(temp.Join("clean"));
  const core::Dataset focal = core::LoadDataset(temp.Join("focal"));
  EXPECT_DOUBLE_EQ(clean.camera.fu_px, kTrueFocal_px);
  EXPECT_DOUBLE_EQ(clean.camera.fv_px, kTrueFocal_px);
  EXPECT_DOUBLE_EQ(focal.camera.fu_px, kTrueFocal_px * kFocalScale);
  EXPECT_DOUBLE_EQ(focal.camera.fv_px, kTrueFocal_px * kFocalScale);
  EXPECT_DOUBLE_EQ(focal.camera.cu_px, kTrueCu_px);
  EXPECT_DOUBLE_EQ(focal.camera.cv_px, kTrueCv_px);
  EXPECT_EQ(focal.camera.distortion, clean.camera.distortion);
  EXPECT_TRUE(focal.camera.radtan == clean.camera.radtan);
  EXPECT_EQ(focal.frames.size(), 7u);
  // The frames are rendered with the true camera: the same bytes as without the fault, as is
  // every other file.
  EXPECT_EQ(DifferingFiles(temp.Join("clean"), temp.Join("focal")), std::set<std::string>{kCameraYaml});
}

// The late camera: every cam0 stamp (and so every frame's file name) is the true one plus
// offset + drift · t, the images are the same bytes, and the inertial streams and the ground
// truth are untouched.
TEST(SimulateFaults, CameraStampOffsetMovesOnlyTheCameraStamps) {
  constexpr double kDuration_s = 0.2;  // 7 frames
  constexpr std::uint64_t kSeed = 3;
  constexpr double kOffset_s = 0.04;
  constexpr double kDrift = 0.001;
  test::ScopedTempDir temp("simulate_faults_stamps");
  Scenario late = ShortRun(kFaultsClean, kDuration_s);
  late.faults.camera_stamp_offset_s = kOffset_s;
  late.faults.camera_stamp_drift_s_per_s = kDrift;
  EXPECT_TRUE(late.faults.Any());
  Simulate(ShortRun(kFaultsClean, kDuration_s), kSeed, temp.Join("clean"));
  Simulate(late, kSeed, temp.Join("late"));
  const core::Dataset clean = core::LoadDataset(temp.Join("clean"));
  const core::Dataset shifted = core::LoadDataset(temp.Join("late"));
  ASSERT_EQ(shifted.frames.size(), clean.frames.size());
  for (size_t k = 0; k < clean.frames.size(); ++k) {
    const double t_s = static_cast<double>(clean.frames[k].t_ns) * 1e-9;
    EXPECT_EQ(shifted.frames[k].t_ns,
              clean.frames[k].t_ns + std::llround((kOffset_s + kDrift * t_s) * 1e9))
        << "frame " << k;
    EXPECT_EQ(test::ReadAll(shifted.frames[k].path), test::ReadAll(clean.frames[k].path)) << "frame " << k;
  }
  const std::set<std::string> differ = DifferingFiles(temp.Join("clean"), temp.Join("late"));
  for (const char* same : {kImuCsv, kOrientationCsv, "mav0/state_groundtruth_estimate0/data.csv",
                           kCameraYaml}) {
    EXPECT_EQ(differ.count(same), 0u) << same;
  }
  EXPECT_EQ(differ.count("mav0/cam0/data.csv"), 1u);
}

TEST(SimulateFaults, ExplicitDefaultsWriteTheFilesOfAScenarioWithoutTheSection) {
  constexpr double kDuration_s = 0.1;
  test::ScopedTempDir temp("simulate_faults_defaults");
  const std::string with_defaults = temp.Join("defaults.yaml");
  std::ofstream(with_defaults) << test::ReadAll(kFaultsClean)
                               << "faults:\n  camera_focal_scale: 1.0\n  orientation_mount_error_deg: [0.0, 0.0, 0.0]\n"
                               << "  camera_stamp_offset_s: 0.0\n  camera_stamp_drift_s_per_s: 0.0\n";
  Simulate(ShortRun(kFaultsClean, kDuration_s), 1, temp.Join("without"));
  Simulate(ShortRun(with_defaults, kDuration_s), 1, temp.Join("with"));
  EXPECT_TRUE(DifferingFiles(temp.Join("without"), temp.Join("with")).empty());
}

// 0-3 s standing, then the look left (yaw to 35 deg by 5.5 s).
constexpr double kMountRun_s = 6.0;
// A turned and tilted nominal mounting, so that the order q_IS (x) q(e) is tested too.
const Eigen::Vector3d kNominalMount_rotvec(0.4, -0.7, 1.1);

Eigen::Quaterniond RotationVectorQuat(const Eigen::Vector3d& v) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(v.norm(), v.normalized()));
}

// The clean and the mounting-fault scenario, cut short, with `nominal` as their q_IS.
std::pair<Scenario, Scenario> MountRuns(const Eigen::Quaterniond& nominal) {
  std::pair<Scenario, Scenario> runs{ShortRun(kFaultsClean, kMountRun_s), ShortRun(kFaultsMount, kMountRun_s)};
  runs.first.inertial_unit.q_IS = runs.second.inertial_unit.q_IS = nominal;
  return runs;
}

// The truth of faults_mount_3deg.yaml: S is mounted at q_IS (x) q(e), e = 3 deg about S's z.
Eigen::Quaterniond MountError() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(kMountErrorZ_deg * kDegree, Eigen::Vector3d::UnitZ()));
}

// Both sensor.yaml files of the dataset hold the nominal mounting.
void ExpectNominalMounting(const core::Dataset& d, const Eigen::Quaterniond& q_IS) {
  EXPECT_TRUE(d.inertial_calibration.T_BS.linear().isApprox(q_IS.toRotationMatrix(), 1e-12));
  EXPECT_TRUE(d.inertial_calibration.T_BS.translation().isZero(0.0));
  ASSERT_TRUE(d.has_orientation());
  EXPECT_TRUE(d.orientation_calibration->T_BS.linear().isApprox(q_IS.toRotationMatrix(), 1e-12));
}

struct MountDatasets {
  core::Dataset clean, fault;
};

// Simulates both runs with the same seed into temp/clean and temp/fault and loads them back;
// the fault's sensor.yaml files must keep the nominal q_IS.
MountDatasets SimulateMountRuns(const std::pair<Scenario, Scenario>& runs, const test::ScopedTempDir& temp) {
  const Scenario& fault_s = runs.second;
  Simulate(runs.first, fault_s.seed, temp.Join("clean"));
  Simulate(fault_s, fault_s.seed, temp.Join("fault"));
  MountDatasets d{core::LoadDataset(temp.Join("clean")), core::LoadDataset(temp.Join("fault"))};
  ExpectNominalMounting(d.fault, fault_s.inertial_unit.q_IS);
  return d;
}

TEST(SimulateFaults, MountErrorTurnsTheNoiseFreeSamplesIntoTheTiltedFrame) {
  const Eigen::Quaterniond q_IS = RotationVectorQuat(kNominalMount_rotvec);
  std::pair<Scenario, Scenario> runs = MountRuns(q_IS);
  for (Scenario* s : {&runs.first, &runs.second}) {
    OrientationSensorOptions& o = s->inertial_unit.orientation;
    o.pitch_roll_noise_rad = o.yaw_noise_rad = o.resolution_rad = 0.0;
    ImuOptions& imu = s->inertial_unit.imu;
    imu.gyroscope_noise_density = imu.gyroscope_random_walk = 0.0;
    imu.accelerometer_noise_density = imu.accelerometer_random_walk = 0.0;
    imu.initial_gyro_bias_S_radps.setZero();
    imu.initial_accel_bias_S_mps2.setZero();
  }
  test::ScopedTempDir temp("simulate_faults_mount_noise_free");
  const auto [clean, fault] = SimulateMountRuns(runs, temp);
  const Scenario& fault_s = runs.second;

  const Eigen::Quaterniond q_err = MountError();
  // Carries a vector from the nominal S into the true one.
  const Eigen::Matrix3d R_StrueS = q_err.toRotationMatrix().transpose();
  const MotionModel motion(fault_s.motion);
  const Eigen::Quaterniond q_OW = OrientationReference_WO(fault_s.inertial_unit.orientation).conjugate();
  const Eigen::Vector3d g_W(0.0, -fault_s.gravity_mps2, 0.0);

  ASSERT_EQ(fault.orientation.size(), clean.orientation.size());
  ASSERT_GT(fault.orientation.size(), 100u);
  for (size_t k = 0; k < fault.orientation.size(); ++k) {
    const core::OrientationSample& f = fault.orientation[k];
    const Eigen::Quaterniond q_WI(motion.StateAt(core::NanosecondsToSeconds(f.t_ns)).R_WI);
    EXPECT_LT(f.q_OS.angularDistance(q_OW * q_WI * q_IS * q_err), kTolerance) << "t = " << f.t_ns;
    EXPECT_LT(f.q_OS.angularDistance(clean.orientation[k].q_OS * q_err), kTolerance) << "t = " << f.t_ns;
  }
  // The run is not a standing user: the look left turns S by more than 30 deg.
  EXPECT_GT(fault.orientation.front().q_OS.angularDistance(fault.orientation.back().q_OS), 30.0 * kDegree);

  ASSERT_EQ(fault.inertial.size(), clean.inertial.size());
  for (size_t k = 0; k < fault.inertial.size(); ++k) {
    const core::InertialSample& f = fault.inertial[k];
    const core::InertialSample& c = clean.inertial[k];
    const InterfaceState state = motion.StateAt(core::NanosecondsToSeconds(f.t_ns));
    const Eigen::Matrix3d R_SW = (state.R_WI * q_IS.toRotationMatrix() * q_err.toRotationMatrix()).transpose();
    EXPECT_LT((f.w_S_radps - R_SW * state.w_W_radps).norm(), kTolerance) << "t = " << f.t_ns;
    EXPECT_LT((f.f_S_mps2 - R_SW * (state.a_W_mps2 - g_W)).norm(), kTolerance) << "t = " << f.t_ns;
    EXPECT_LT((f.w_S_radps - R_StrueS * c.w_S_radps).norm(), kTolerance) << "t = " << f.t_ns;
    EXPECT_LT((f.f_S_mps2 - R_StrueS * c.f_S_mps2).norm(), kTolerance) << "t = " << f.t_ns;
  }
  // Ground truth is the pose of I, which the mounting does not move.
  EXPECT_EQ(test::ReadAll(temp.Join("clean/mav0/state_groundtruth_estimate0/data.csv")),
            test::ReadAll(temp.Join("fault/mav0/state_groundtruth_estimate0/data.csv")));
}

// With the noise on and the same seed, both runs draw the same noise: the orientation error
// is applied in O (on the left) and the IMU's noise and biases are added in S after the
// rotation, so the fault shows exactly. (The Euler-angle rounding is turned off: rounding
// does not commute with a rotation on the right.)
TEST(SimulateFaults, MountErrorKeepsTheNoiseOfTheSameSeed) {
  const Eigen::Quaterniond q_IS = RotationVectorQuat(kNominalMount_rotvec);
  std::pair<Scenario, Scenario> runs = MountRuns(q_IS);
  runs.first.inertial_unit.orientation.resolution_rad = runs.second.inertial_unit.orientation.resolution_rad = 0.0;
  const Scenario& fault_s = runs.second;
  ASSERT_GT(fault_s.inertial_unit.orientation.yaw_noise_rad, 0.0);
  ASSERT_GT(fault_s.inertial_unit.imu.accelerometer_noise_density, 0.0);
  test::ScopedTempDir temp("simulate_faults_mount_noise");
  const auto [clean, fault] = SimulateMountRuns(runs, temp);

  const Eigen::Quaterniond q_err = MountError();
  ASSERT_EQ(fault.orientation.size(), clean.orientation.size());
  for (size_t k = 0; k < fault.orientation.size(); ++k) {
    EXPECT_LT(fault.orientation[k].q_OS.angularDistance(clean.orientation[k].q_OS * q_err), kTolerance)
        << "t = " << fault.orientation[k].t_ns;
  }
  // f_fault - f_clean = (R_err^T - I) f_ideal, with f_ideal the noise-free reading in the
  // nominal S from the motion model; likewise w.
  const MotionModel motion(fault_s.motion);
  const Eigen::Vector3d g_W(0.0, -fault_s.gravity_mps2, 0.0);
  const Eigen::Matrix3d turn = q_err.toRotationMatrix().transpose() - Eigen::Matrix3d::Identity();
  ASSERT_EQ(fault.inertial.size(), clean.inertial.size());
  for (size_t k = 0; k < fault.inertial.size(); ++k) {
    const core::InertialSample& f = fault.inertial[k];
    const core::InertialSample& c = clean.inertial[k];
    const InterfaceState state = motion.StateAt(core::NanosecondsToSeconds(f.t_ns));
    const Eigen::Matrix3d R_SW_nominal = (state.R_WI * q_IS.toRotationMatrix()).transpose();
    EXPECT_LT((f.w_S_radps - c.w_S_radps - turn * R_SW_nominal * state.w_W_radps).norm(), kTolerance);
    EXPECT_LT((f.f_S_mps2 - c.f_S_mps2 - turn * R_SW_nominal * (state.a_W_mps2 - g_W)).norm(), kTolerance);
  }
  // The images, the ground truth (the biases' draws too) and every sensor.yaml are the clean run's.
  EXPECT_EQ(DifferingFiles(temp.Join("clean"), temp.Join("fault")),
            (std::set<std::string>{kImuCsv, kOrientationCsv}));
}

}  // namespace
}  // namespace mimic::tools::simulate
