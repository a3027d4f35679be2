// mimic_simulate against truth (issue 3): rendered screen corners against the ground-truth
// projection, noise-free IMU integration against the ground-truth trajectory, the orientation
// sensor's noise statistics, determinism, and scenario errors that name their key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/rotation.h"
#include "tests/test_data.h"
#include "tests/tools/simulate_test_files.h"
#include "tools/simulate/ground_truth.h"
#include "tools/simulate/inertial_sensor.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/orientation_sensor.h"
#include "tools/simulate/random.h"
#include "tools/simulate/renderer.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scene.h"
#include "tools/simulate/simulation.h"

namespace mimic::tools::simulate {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Tests run from the project root (tests/CMakeLists.txt).
constexpr char kPaperMarkers[] = "configs/scenarios/paper_markers.yaml";
constexpr char kPaperRapid[] = "configs/scenarios/paper_rapid.yaml";

using test::FilesUnder;
using test::ReadAll;

// ---- Screen corners: rendered images against the ground-truth projection ------------------

// The corner search: Shi-Tomasi's strongest corner within this many px of the projection,
// refined by cv::cornerSubPix over a (2 * kSubPixHalfWindow + 1)^2 window.
constexpr int kSearchRadius_px = 5;
constexpr int kSubPixHalfWindow = 5;
// The window must be unoccluded screen or wall and this far inside the image.
constexpr int kBorderMargin_px = 12;
constexpr double kMaxCornerError_px = 0.5;
constexpr int kFrameStride = 10;

// True when the corner is seen unoccluded: the rays through the pixels around its projection
// all end on the screen's wall, and the ray toward the corner ends at the corner.
bool CornerVisible(const Scene& scene, const core::CameraModel& camera, const Pose& pose,
                   const Eigen::Vector3d& corner_W, const Eigen::Vector2d& uv) {
  const std::optional<RayHit> at = scene.CastRay(pose.p_WI_m, corner_W - pose.p_WI_m);
  if (!at || at->t < 1.0 - 1e-9) return false;  // something in front of the corner
  for (int dv = -kSubPixHalfWindow - 1; dv <= kSubPixHalfWindow + 1; dv += kSubPixHalfWindow + 1) {
    for (int du = -kSubPixHalfWindow - 1; du <= kSubPixHalfWindow + 1; du += kSubPixHalfWindow + 1) {
      const Eigen::Vector3d ray_I = camera.Unproject(uv + Eigen::Vector2d(du, dv));
      const std::optional<RayHit> hit = scene.CastRay(pose.p_WI_m, pose.R_WI * ray_I);
      if (!hit || hit->surface_id != scene.screen_surface_id()) return false;
    }
  }
  return true;
}

TEST(SimulateScreenCorners, RenderedCornersMatchTheGroundTruthProjection) {
  const Scenario scenario = LoadScenario(kPaperMarkers);
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(scenario.camera);
  const Scene scene(scenario.scene, scenario.seed);
  const MotionModel motion(scenario.motion);
  const Renderer renderer(scene, *camera, scenario.render);
  const PoseFunction pose_at = [&motion](double t) { return motion.PoseAt(t); };
  const std::vector<Eigen::Vector3d> corners = scene.ScreenCorners_W();
  const std::vector<core::Timestamp_ns> times = SampleTimes_ns(scenario.camera.rate_hz, scenario.duration_s);

  int measured = 0;
  double worst_px = 0.0, sum_px = 0.0;
  for (size_t k = 0; k < times.size(); k += kFrameStride) {
    const double t_s = core::NanosecondsToSeconds(times[k]);
    const Pose pose = motion.PoseAt(t_s);
    std::vector<Eigen::Vector2d> expected;
    for (const Eigen::Vector3d& corner : corners) {
      Eigen::Vector2d uv;
      if (camera->Project(pose.R_WI.transpose() * (corner - pose.p_WI_m), &uv) &&
          camera->IsInImage(uv, kBorderMargin_px) && CornerVisible(scene, *camera, pose, corner, uv)) {
        expected.push_back(uv);
      }
    }
    if (expected.empty()) continue;
    const cv::Mat image = renderer.RenderFrame(pose_at, t_s, StreamSeed(scenario.seed, RandomStream::kImageNoise, k));
    for (const Eigen::Vector2d& uv : expected) {
      const int side = 2 * kSearchRadius_px + 1;
      const cv::Rect roi(static_cast<int>(std::lround(uv.x())) - kSearchRadius_px,
                         static_cast<int>(std::lround(uv.y())) - kSearchRadius_px, side, side);
      std::vector<cv::Point2f> found;
      cv::goodFeaturesToTrack(image(roi), found, 1, 0.01, 1.0);
      ASSERT_EQ(found.size(), 1u) << "no corner near " << uv.transpose() << " in frame " << k;
      found[0] += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
      cv::cornerSubPix(image, found, cv::Size(kSubPixHalfWindow, kSubPixHalfWindow), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      const double error_px = (Eigen::Vector2d(found[0].x, found[0].y) - uv).norm();
      EXPECT_LE(error_px, kMaxCornerError_px) << "frame " << k << ", corner at " << uv.transpose();
      worst_px = std::max(worst_px, error_px);
      sum_px += error_px;
      ++measured;
    }
  }
  // Most of the scenario faces the screen: a test that measured few corners proves nothing.
  EXPECT_GE(measured, 300);
  RecordProperty("corners_measured", measured);
  std::cout << "screen corners: " << measured << " measured, mean error " << sum_px / measured
            << " px, worst " << worst_px << " px\n";
}

// ---- Noise-free imu0 integrated from the true initial state -------------------------------

// Strapdown integration of w_S, f_S from the true state at the first sample: orientation by
// the rotation vector over each step with the coning correction (w0 + w1)/2 dt +
// (w0 x w1) dt^2 / 12, velocity and position by the trapezoid and Simpson-like rules exact for
// an acceleration linear in time.
struct IntegratedState {
  Eigen::Quaterniond q_WS;
  Eigen::Vector3d p_W, v_W;
};

double IntegrationError_m(const MotionModel& motion, const InertialUnitOptions& unit, double gravity,
                          double t0_s, double duration_s) {
  InertialUnitOptions noise_free = unit;
  noise_free.imu.gyroscope_noise_density = 0.0;
  noise_free.imu.gyroscope_random_walk = 0.0;
  noise_free.imu.accelerometer_noise_density = 0.0;
  noise_free.imu.accelerometer_random_walk = 0.0;
  noise_free.imu.initial_gyro_bias_S_radps.setZero();
  noise_free.imu.initial_accel_bias_S_mps2.setZero();
  Rng rng(1);
  const InertialSimulation imu = SimulateInertialSensor(motion, noise_free, gravity, t0_s + duration_s, &rng);
  const Eigen::Vector3d g_W(0.0, -gravity, 0.0);
  const core::Timestamp_ns t0_ns = core::SecondsToNanoseconds(t0_s);
  size_t k = 0;
  while (imu.samples[k].t_ns < t0_ns) ++k;
  const core::EurocGroundTruthSample start = GroundTruthAt(motion, imu.biases, imu.samples[k].t_ns);
  IntegratedState x{start.pose.q_RB * unit.q_IS, start.pose.p_RB, start.v_RB_mps};
  double worst_m = 0.0;
  for (; k + 1 < imu.samples.size(); ++k) {
    const core::InertialSample& s0 = imu.samples[k];
    const core::InertialSample& s1 = imu.samples[k + 1];
    const double dt = core::NanosecondsToSeconds(s1.t_ns - s0.t_ns);
    const Eigen::Vector3d a0 = x.q_WS * s0.f_S_mps2 + g_W;
    const Eigen::Vector3d theta = 0.5 * (s0.w_S_radps + s1.w_S_radps) * dt +
                                  s0.w_S_radps.cross(s1.w_S_radps) * dt * dt / 12.0;
    x.q_WS = (x.q_WS * core::QuatFromRotationVector(theta)).normalized();
    const Eigen::Vector3d a1 = x.q_WS * s1.f_S_mps2 + g_W;
    x.p_W += x.v_W * dt + (2.0 * a0 + a1) * dt * dt / 6.0;
    x.v_W += 0.5 * (a0 + a1) * dt;
    const core::EurocGroundTruthSample truth = GroundTruthAt(motion, imu.biases, s1.t_ns);
    worst_m = std::max(worst_m, (x.p_W - truth.pose.p_RB).norm());
  }
  return worst_m;
}

TEST(SimulateInertial, NoiseFreeImuIntegratesToTheGroundTruthWithin1cmOver5s) {
  const Scenario scenario = LoadScenario(kPaperMarkers);
  const MotionModel motion(scenario.motion);
  // A tilted, turned mounting, so that the test also checks R_IS's direction.
  InertialUnitOptions unit = scenario.inertial_unit;
  unit.q_IS = core::QuatFromRotationVector(Eigen::Vector3d(0.3, -1.2, 2.0));
  // Windows with walking (gait), turning, looking down, and the backward walk of marker 3.
  for (const double t0_s : {12.0, 24.0, 31.0, 40.0, 56.5}) {
    const double error_m = IntegrationError_m(motion, unit, scenario.gravity_mps2, t0_s, 5.0);
    EXPECT_LT(error_m, 0.01) << "window from " << t0_s << " s";
    std::cout << "imu0 integration, 5 s from " << t0_s << " s: worst position error " << error_m * 1e3 << " mm\n";
  }
}

TEST(SimulateInertial, ImuAtRestMeasuresGravityAndTheBias) {
  const Scenario scenario = LoadScenario(kPaperRapid);
  const MotionModel motion(scenario.motion);
  const core::InertialSample ideal = IdealInertialSample(motion, scenario.inertial_unit.q_IS, 9.81, 0);
  EXPECT_TRUE(ideal.f_S_mps2.isApprox(Eigen::Vector3d(0.0, 9.81, 0.0), 1e-12));  // at rest, upright
  EXPECT_LT(ideal.w_S_radps.norm(), 1e-12);
}

// ---- The orientation sensor's noise ----------------------------------------------------------

TEST(SimulateOrientation, NoiseStatisticsMatchTheConfiguredOnesWithin10Percent) {
  const Scenario scenario = LoadScenario(kPaperMarkers);
  const MotionModel motion(scenario.motion);
  InertialUnitOptions unit = scenario.inertial_unit;
  unit.q_IS = core::QuatFromRotationVector(Eigen::Vector3d(-0.4, 0.9, 1.7));
  unit.orientation.rate_hz = 180.0;  // Table I's maximum, for many samples
  Rng rng(StreamSeed(scenario.seed, RandomStream::kOrientation, 0));
  const std::vector<core::OrientationSample> samples =
      SimulateOrientationSensor(motion, unit, scenario.duration_s, &rng);
  ASSERT_GT(samples.size(), 10000u);
  // The error rotation in O, q_meas = q(delta) q_true: components x, z are tilt, y heading.
  Eigen::Vector3d sum_squares = Eigen::Vector3d::Zero();
  for (const core::OrientationSample& s : samples) {
    const Eigen::Quaterniond q_true = TrueOrientation_OS(motion, unit, core::NanosecondsToSeconds(s.t_ns));
    const Eigen::Vector3d delta = core::RotationVectorFromQuat(s.q_OS * q_true.conjugate());
    sum_squares += delta.cwiseAbs2();
  }
  const Eigen::Vector3d rms = (sum_squares / static_cast<double>(samples.size())).cwiseSqrt();
  const double pitch_roll = unit.orientation.pitch_roll_noise_rad, yaw = unit.orientation.yaw_noise_rad;
  EXPECT_NEAR(rms.x(), pitch_roll, 0.1 * pitch_roll);
  EXPECT_NEAR(rms.z(), pitch_roll, 0.1 * pitch_roll);
  EXPECT_NEAR(rms.y(), yaw, 0.1 * yaw);
  std::cout << "orientation noise RMS [deg]: tilt x " << rms.x() * 180 / M_PI << ", heading "
            << rms.y() * 180 / M_PI << ", tilt z " << rms.z() * 180 / M_PI << " (" << samples.size()
            << " samples)\n";
  // Timing: Table I's rate.
  EXPECT_EQ(samples[1].t_ns - samples[0].t_ns, SampleTime_ns(1, 180.0));
}

TEST(SimulateOrientation, ReportedAnglesAreMultiplesOfTheResolution) {
  const double resolution = 0.03 * M_PI / 180.0;
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond q = core::QuatFromRotationVector(
        Eigen::Vector3d(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2)));
    const Eigen::Quaterniond quantized = QuantizeOrientation(q, resolution);
    const Eigen::Matrix3d R = quantized.toRotationMatrix();
    for (const double angle : {std::atan2(R(0, 2), R(2, 2)), std::asin(-R(1, 2)), std::atan2(R(1, 0), R(1, 1))}) {
      const double steps = angle / resolution;
      EXPECT_NEAR(steps, std::round(steps), 1e-6);
    }
    // Each of the three factors moves by at most half a step.
    EXPECT_LE(q.angularDistance(quantized), 1.5 * resolution + 1e-12);
  }
}

TEST(SimulateOrientation, NoiseFreeSensorReportsTheTrueAttitudeInItsOwnFrame) {
  const Scenario scenario = LoadScenario(kPaperMarkers);
  const MotionModel motion(scenario.motion);
  InertialUnitOptions unit = scenario.inertial_unit;
  unit.orientation.pitch_roll_noise_rad = unit.orientation.yaw_noise_rad = unit.orientation.resolution_rad = 0.0;
  unit.q_IS = core::QuatFromRotationVector(Eigen::Vector3d(0.5, 0.1, -0.3));
  Rng rng(1);
  const std::vector<core::OrientationSample> samples = SimulateOrientationSensor(motion, unit, 10.0, &rng);
  const Eigen::Quaterniond q_WO = OrientationReference_WO(unit.orientation);
  for (const core::OrientationSample& s : samples) {
    // The design's bootstrap: R_WI = R_WO R_OS R_SI.
    const Eigen::Matrix3d R_WI = motion.StateAt(core::NanosecondsToSeconds(s.t_ns)).R_WI;
    EXPECT_TRUE((q_WO * s.q_OS * unit.q_IS.conjugate()).toRotationMatrix().isApprox(R_WI, 1e-12));
  }
}

// ---- Determinism and output -------------------------------------------------------------------

TEST(SimulateDataset, TheSameSeedGivesIdenticalFilesAndAnotherSeedDoesNot) {
  Scenario scenario = LoadScenario(kPaperRapid);
  scenario.duration_s = 1.45;  // 44 frames, the last of them shaken and blurred
  test::ScopedTempDir temp("simulate_determinism");
  Simulate(scenario, 5, temp.Join("a"));
  Simulate(scenario, 5, temp.Join("b"));
  Simulate(scenario, 6, temp.Join("c"));
  const auto a = FilesUnder(temp.Join("a"));
  const auto b = FilesUnder(temp.Join("b"));
  const auto c = FilesUnder(temp.Join("c"));
  EXPECT_GT(a.size(), 44u);
  EXPECT_TRUE(a == b) << "the same seed gave different files";
  EXPECT_NE(a.at("mav0/cam0/data/0.png"), c.at("mav0/cam0/data/0.png"));
  EXPECT_NE(a.at("mav0/imu0/data.csv"), c.at("mav0/imu0/data.csv"));
  EXPECT_NE(a.at("mav0/orient0/data.csv"), c.at("mav0/orient0/data.csv"));
  // Nothing else beside the datasets (the staging folders are gone).
  EXPECT_EQ(std::distance(fs::directory_iterator(temp.path()), fs::directory_iterator()), 3);
}

TEST(SimulateDataset, WritesALoadableDatasetWithMarkersAndGroundTruth) {
  Scenario scenario = LoadScenario(kPaperMarkers);
  scenario.duration_s = 0.2;
  scenario.markers.events.clear();  // their frames lie beyond the shortened duration
  test::ScopedTempDir temp("simulate_dataset");
  const SimulationSummary summary = Simulate(scenario, 1, temp.Join("d"));
  const core::Dataset d = core::LoadDataset(temp.Join("d"));
  EXPECT_EQ(d.frames.size(), 7u);  // 0 .. 0.2 s at 30 Hz
  EXPECT_EQ(d.frames[1].t_ns, 33333333);
  EXPECT_EQ(d.camera.width_px, 320);
  ASSERT_TRUE(d.has_orientation());
  EXPECT_DOUBLE_EQ(d.orientation_calibration->yaw_noise_rad, M_PI / 180.0);
  EXPECT_EQ(d.inertial.size(), 41u);  // 200 Hz
  EXPECT_EQ(d.ground_truth.size(), 41u);
  EXPECT_EQ(d.markers.floor_markers.size(), 3u);
  ASSERT_EQ(d.markers.objects.size(), 1u);
  EXPECT_TRUE(d.markers.objects[0].p_W_m.isApprox(Eigen::Vector3d(0.0, -1.45, 1.0)));
  EXPECT_EQ(summary.frames, 7);
  // The interface starts at W's origin, aligned with W.
  EXPECT_LT(d.ground_truth[0].pose.p_RB.norm(), 1e-12);
  EXPECT_LT(d.ground_truth[0].pose.q_RB.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
}

TEST(SimulateDataset, RefusesToOverwriteAFolderThatIsNotADataset) {
  Scenario scenario = LoadScenario(kPaperRapid);
  scenario.duration_s = 0.1;
  test::ScopedTempDir temp("simulate_refuse");
  fs::create_directories(temp.Join("out"));
  std::ofstream(temp.Join("out/keep.txt")) << "mine";
  EXPECT_THROW(Simulate(scenario, 1, temp.Join("out"), /*replace_dataset=*/true), core::Error);
  EXPECT_EQ(ReadAll(temp.Join("out/keep.txt")), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(temp.path()), fs::directory_iterator()), 1);
  // A dataset is replaced only when asked to.
  Simulate(scenario, 1, temp.Join("dataset"));
  EXPECT_THROW(Simulate(scenario, 2, temp.Join("dataset")), core::Error);
  Simulate(scenario, 2, temp.Join("dataset"), /*replace_dataset=*/true);
  EXPECT_EQ(std::distance(fs::directory_iterator(temp.path()), fs::directory_iterator()), 2);
}

// ---- Scenario errors name their key -----------------------------------------------------------

// The message of loading paper_rapid.yaml with `from` replaced by `to`.
std::string ErrorWith(const std::string& from, const std::string& to) {
  return test::ScenarioErrorWith(kPaperRapid, from, to);
}

TEST(SimulateScenario, ErrorsNameTheKey) {
  EXPECT_THAT(ErrorWith("exposure_s: 0.02", "exposure_time_s: 0.02"),
              HasSubstr("unknown key 'render.exposure_time_s'"));
  EXPECT_THAT(ErrorWith("noise_sigma_grey: 2.0", "noise_sigma_grey: loud"),
              HasSubstr("'render.noise_sigma_grey': expected a number"));
  EXPECT_THAT(ErrorWith("samples_per_pixel: 4", "samples_per_pixel: 3"), HasSubstr("'render.samples_per_pixel'"));
  EXPECT_THAT(ErrorWith("yaw_noise_deg: 1.0", "yaw_noise_deg: -1.0"),
              HasSubstr("'inertial_unit.orientation.yaw_noise_deg': value -1 is out of range"));
  EXPECT_THAT(ErrorWith("rate_hz: 30.0                 # up to 180", "rate_hz: 200.0"),
              HasSubstr("'inertial_unit.orientation.rate_hz'"));
  EXPECT_THAT(ErrorWith("duration_s: 4.0", "length_s: 4.0"), HasSubstr("'duration_s': missing"));
  EXPECT_THAT(ErrorWith("{t_s: 1.4167,", "{t_s: 1.0,"), HasSubstr("'motion.waypoints[2].t_s'"));
  EXPECT_THAT(ErrorWith("center_m: [0.0, 0.0, 2.0]", "center_m: [0.0, 0.0, 1.9]"), HasSubstr("'scene.screen.center_m'"));
  EXPECT_THAT(ErrorWith("{name: cabinet,", "{name: known_box,"), HasSubstr("'scene.boxes[1].name'"));
  EXPECT_THAT(ErrorWith("{t_s: 4.0,    x_m: 0.2", "{t_s: 4.0,    x_m: 9.0"), HasSubstr("'motion.waypoints'"));
  EXPECT_THAT(ErrorWith("{t_s: 4.0,    x_m: 0.2", "{t_s: 4.0,    x_m: 3.2"), HasSubstr("enters box 'cabinet'"));
  EXPECT_THAT(ErrorWith("  distortion_model: radial-tangential", "  distortion_model: fisheye"),
              HasSubstr("'camera.distortion_model'"));
}

TEST(SimulateScenario, MarkerEventsMustHaveTheInterfaceOverTheMarker) {
  std::string text = ReadAll(kPaperMarkers);
  const std::string from = "{frame: 1700, marker_id: 2}";
  text.replace(text.find(from), from.size(), "{frame: 1600, marker_id: 2}");
  test::ScopedTempDir temp("simulate_bad_marker");
  std::ofstream(temp.Join("bad.yaml")) << text;
  try {
    LoadScenario(temp.Join("bad.yaml"));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'markers.events[1].frame'"));
  }
}

}  // namespace
}  // namespace mimic::tools::simulate
