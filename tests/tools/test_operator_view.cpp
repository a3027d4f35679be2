// The operator view (tools/teleop/operator_view.h): colours, ellipse extents and map pixels
// against values computed here from the layout, and the headless sinks on disk.

#include "tools/teleop/operator_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/config.h"
#include "core/error.h"
#include "tests/test_data.h"

namespace mimic::tools::teleop {
namespace {

namespace fs = std::filesystem;
using backend::FeatureReport;
using backend::FeatureTrackStatus;

// The layout every test uses: a 320x240 camera shown at 2x (640x480), and a map of
// x in [-4, 4] m, z in [-3, 4] m beside it, 480 px high, so 480 / 7 px per metre.
constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr double kScale = 2.0;
constexpr double kPxPerM = 480.0 / 7.0;
constexpr double kMapLeft = kWidth * kScale;  // the map panel's first column

OperatorViewOptions TestOptions() {
  OperatorViewOptions o;
  o.image_scale = kScale;
  o.map_x_min_m = -4.0;
  o.map_x_max_m = 4.0;
  o.map_z_min_m = -3.0;
  o.map_z_max_m = 4.0;
  o.draw_text = false;  // keep the pixels under test free of text
  return o;
}

cv::Mat GreyImage() { return cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(128)); }

backend::FrameResult BootstrappedResult() {
  backend::FrameResult r;
  r.bootstrapped = true;
  return r;
}

FeatureReport Feature(int id, FeatureTrackStatus status, const Eigen::Vector2d& predicted,
                      const Eigen::Matrix2d& S) {
  FeatureReport f;
  f.id = id;
  f.status = status;
  f.predicted_uv_px = predicted;
  f.S_px2 = S;
  return f;
}

cv::Vec3b Bgr(const cv::Scalar& s) {
  return cv::Vec3b(static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2]));
}

// A camera pixel's display pixel for a 2x nearest-neighbour scaling, computed here.
cv::Point2d Display(double u, double v) { return {(u + 0.5) * kScale - 0.5, (v + 0.5) * kScale - 0.5}; }

// True when some pixel within `radius` of p has the colour (ellipses are 1 px lines drawn on a
// pixel grid: the exact boundary point is within a pixel of a drawn one).
bool ColorNear(const cv::Mat& canvas, const cv::Point2d& p, const cv::Scalar& color, int radius = 1) {
  const cv::Vec3b want = Bgr(color);
  const int cx = static_cast<int>(std::lround(p.x));
  const int cy = static_cast<int>(std::lround(p.y));
  for (int y = cy - radius; y <= cy + radius; ++y) {
    for (int x = cx - radius; x <= cx + radius; ++x) {
      if (x < 0 || y < 0 || x >= canvas.cols || y >= canvas.rows) continue;
      if (canvas.at<cv::Vec3b>(y, x) == want) return true;
    }
  }
  return false;
}

cv::Vec3b At(const cv::Mat& canvas, const cv::Point2d& p) {
  return canvas.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
}

TEST(OperatorViewRenderer, CanvasIsCameraPanelPlusMapPanel) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  EXPECT_EQ(renderer.canvas_size(), cv::Size(static_cast<int>(kMapLeft + std::lround(8.0 * kPxPerM)), 480));
  EXPECT_NEAR(renderer.map_px_per_m(), kPxPerM, 1e-12);
}

TEST(OperatorViewRenderer, MeasuredFeatureIsRedAtItsMatch) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  FeatureReport f = Feature(1, FeatureTrackStatus::kMeasured, {100.0, 80.0}, Eigen::Matrix2d::Identity() * 4.0);
  f.matched_uv_px = {103.3, 78.6};
  r.features.push_back(f);
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {}, std::nullopt);
  EXPECT_EQ(At(canvas, Display(103.3, 78.6)), Bgr(view_colors::kMeasured));
  // Away from the features the camera image shows through, grey.
  EXPECT_EQ(At(canvas, Display(250.0, 200.0)), cv::Vec3b(128, 128, 128));
}

TEST(OperatorViewRenderer, StatusColoursFollowFig5) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  const Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  r.features.push_back(Feature(1, FeatureTrackStatus::kFailed, {40.0, 40.0}, S));
  r.features.push_back(Feature(2, FeatureTrackStatus::kNotTried, {140.0, 40.0}, S));
  r.features.push_back(Feature(3, FeatureTrackStatus::kInitializing, {240.0, 40.0}, S));
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {}, std::nullopt);
  EXPECT_EQ(At(canvas, Display(40.0, 40.0)), cv::Vec3b(255, 0, 0));    // blue
  EXPECT_EQ(At(canvas, Display(140.0, 40.0)), Bgr(view_colors::kNotTried));
  EXPECT_EQ(At(canvas, Display(240.0, 40.0)), cv::Vec3b(0, 255, 255));  // yellow
  EXPECT_EQ(Bgr(view_colors::kNotTried)[1], 200);                      // green
}

TEST(OperatorViewRenderer, FeaturesPredictedOutsideTheImageAreNotDrawn) {
  // A not-tried feature predicted 30 px left of the image with a 3σ ellipse reaching far into
  // it (σ = 40 px): Fig. 5 shows only the features in the image, so the panel stays grey.
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  const double sigma_px = 40.0;
  r.features.push_back(Feature(1, FeatureTrackStatus::kNotTried, Eigen::Vector2d(-30.0, kHeight / 2.0),
                               sigma_px * sigma_px * Eigen::Matrix2d::Identity()));
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {}, std::nullopt);
  const cv::Mat panel = canvas(cv::Rect(0, 0, static_cast<int>(kWidth * kScale), static_cast<int>(kHeight * kScale)));
  const cv::Mat expected(panel.size(), CV_8UC3, cv::Scalar(128, 128, 128));
  EXPECT_EQ(cv::norm(panel, expected, cv::NORM_INF), 0.0);
  // The same feature inside the image is drawn.
  r.features[0].predicted_uv_px = Eigen::Vector2d(10.0, kHeight / 2.0);
  const cv::Mat& drawn = renderer.Render(GreyImage(), r, {}, std::nullopt);
  EXPECT_TRUE(ColorNear(drawn, Display(10.0, kHeight / 2.0), view_colors::kNotTried));
}

TEST(OperatorViewRenderer, InnovationEllipseAtThreeSigma) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  // sigma_u = 5 px, sigma_v = 2 px: 3 sigma = 15 px and 6 px in the camera image.
  Eigen::Matrix2d S;
  S << 25.0, 0.0, 0.0, 4.0;
  r.features.push_back(Feature(1, FeatureTrackStatus::kFailed, {160.0, 120.0}, S));
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {}, std::nullopt);
  const cv::Scalar blue = view_colors::kFailed;
  EXPECT_TRUE(ColorNear(canvas, Display(175.0, 120.0), blue));
  EXPECT_TRUE(ColorNear(canvas, Display(145.0, 120.0), blue));
  EXPECT_TRUE(ColorNear(canvas, Display(160.0, 126.0), blue));
  EXPECT_TRUE(ColorNear(canvas, Display(160.0, 114.0), blue));
  // Not at 2 sigma nor at 4 sigma.
  EXPECT_FALSE(ColorNear(canvas, Display(170.0, 120.0), blue));
  EXPECT_FALSE(ColorNear(canvas, Display(180.0, 120.0), blue));
  EXPECT_FALSE(ColorNear(canvas, Display(160.0, 128.0), blue));
}

TEST(OperatorViewRenderer, RotatedEllipseBoundaryFollowsTheCovariance) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  Eigen::Matrix2d S;
  S << 30.0, 18.0, 18.0, 20.0;
  const Eigen::Vector2d c(150.0, 110.0);
  r.features.push_back(Feature(1, FeatureTrackStatus::kNotTried, c, S));
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {}, std::nullopt);
  // Along a direction d the 3-sigma boundary is at c + 3 d / sqrt(d' S^-1 d).
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                   Eigen::Vector2d(1, 1).normalized(), Eigen::Vector2d(1, -1).normalized()}) {
    const Eigen::Vector2d b = c + 3.0 * d / std::sqrt(d.dot(S.inverse() * d));
    EXPECT_TRUE(ColorNear(canvas, Display(b.x(), b.y()), view_colors::kNotTried)) << d.transpose();
    const Eigen::Vector2d inside = c + 0.7 * (b - c);
    EXPECT_FALSE(ColorNear(canvas, Display(inside.x(), inside.y()), view_colors::kNotTried)) << d.transpose();
  }
}

TEST(OperatorViewRenderer, MapPointAtItsPanelPixelWithThreeSigmaExtent) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  r.features.push_back(Feature(7, FeatureTrackStatus::kMeasured, {10.0, 10.0}, Eigen::Matrix2d::Identity()));
  backend::MapPointReport m;
  m.id = 7;
  m.p_W_m = Eigen::Vector3d(1.0, 0.5, 2.0);
  m.P_p_W_m2 = Eigen::Vector3d(0.01, 0.04, 0.0025).asDiagonal();  // sigma_x 0.1 m, sigma_z 0.05 m
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {m}, std::nullopt);
  // x^W grows to the left from the panel's right edge (x = 4 m), z^W upward from z = 4 m.
  const cv::Point2d p(kMapLeft + (4.0 - 1.0) * kPxPerM, (4.0 - 2.0) * kPxPerM);
  EXPECT_EQ(At(canvas, p), Bgr(view_colors::kMeasured));
  EXPECT_NEAR(renderer.MapToCanvas(1.0, 2.0).x, p.x, 1e-9);
  EXPECT_NEAR(renderer.MapToCanvas(1.0, 2.0).y, p.y, 1e-9);
  // 3 sigma_x = 0.3 m (to the left and right), 3 sigma_z = 0.15 m (up and down).
  EXPECT_TRUE(ColorNear(canvas, p + cv::Point2d(0.3 * kPxPerM, 0.0), view_colors::kMeasured));
  EXPECT_TRUE(ColorNear(canvas, p - cv::Point2d(0.3 * kPxPerM, 0.0), view_colors::kMeasured));
  EXPECT_TRUE(ColorNear(canvas, p + cv::Point2d(0.0, 0.15 * kPxPerM), view_colors::kMeasured));
  EXPECT_FALSE(ColorNear(canvas, p + cv::Point2d(0.2 * kPxPerM, 0.0), view_colors::kMeasured));
}

TEST(OperatorViewRenderer, RobotAndInterfaceOnTheMap) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  r.p_WI_m = Eigen::Vector3d(0.0, 0.0, 0.0);
  // The robot's start, p_W_WE = (-1.5, -1.5, 0): 1.5 m to the user's right.
  const Eigen::Vector3d p_W_robot(-1.5, -1.5, 0.0);
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {}, p_W_robot);
  EXPECT_EQ(At(canvas, {kMapLeft + 5.5 * kPxPerM, 4.0 * kPxPerM}), Bgr(view_colors::kRobot));
  // Facing z^W (I = W): the heading arrow points up the page from the origin.
  EXPECT_TRUE(ColorNear(canvas, {kMapLeft + 4.0 * kPxPerM, (4.0 - 0.3) * kPxPerM}, view_colors::kInterface));
}

TEST(OperatorViewRenderer, TrajectoryAccumulates) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  r.p_WI_m = Eigen::Vector3d(2.0, 0.0, -2.0);
  renderer.Render(GreyImage(), r, {}, std::nullopt);
  r.p_WI_m = Eigen::Vector3d(2.0, 0.0, -1.0);
  renderer.Render(GreyImage(), r, {}, std::nullopt);
  r.p_WI_m = Eigen::Vector3d(-2.0, 0.0, 3.0);  // far away: the old segment stays drawn
  const cv::Mat& canvas = renderer.Render(GreyImage(), r, {}, std::nullopt);
  EXPECT_TRUE(ColorNear(canvas, {kMapLeft + 2.0 * kPxPerM, 5.5 * kPxPerM}, view_colors::kTrajectory));
}

TEST(OperatorViewRenderer, RejectsAnImageOfTheWrongSizeOrType) {
  OperatorViewRenderer renderer(TestOptions(), cv::Size(kWidth, kHeight));
  EXPECT_THROW(renderer.Render(cv::Mat(10, 10, CV_8UC1), BootstrappedResult(), {}, std::nullopt), core::Error);
  EXPECT_THROW(renderer.Render(cv::Mat(kHeight, kWidth, CV_8UC3), BootstrappedResult(), {}, std::nullopt),
               core::Error);
}

TEST(OperatorViewRenderer, NonFiniteInputsAreSkipped) {
  OperatorViewOptions o = TestOptions();
  o.draw_text = true;
  OperatorViewRenderer renderer(o, cv::Size(kWidth, kHeight));
  backend::FrameResult r = BootstrappedResult();
  r.features.push_back(FeatureReport{});  // NaN prediction and S
  r.features.push_back(Feature(2, FeatureTrackStatus::kFailed, {1e12, -1e12}, Eigen::Matrix2d::Identity() * 1e20));
  backend::MapPointReport m;
  m.p_W_m = Eigen::Vector3d::Constant(std::nan(""));
  EXPECT_NO_THROW(renderer.Render(GreyImage(), r, {m}, Eigen::Vector3d(1e9, 0, 1e9)));
  // Skipped means not drawn: without the status text (which prints the numbers), the canvas
  // is pixel for pixel the one rendered without the non-finite and far-off inputs.
  o.draw_text = false;
  OperatorViewRenderer with_bad(o, cv::Size(kWidth, kHeight));
  OperatorViewRenderer without(o, cv::Size(kWidth, kHeight));
  const cv::Mat bad = with_bad.Render(GreyImage(), r, {m}, Eigen::Vector3d(1e9, 0, 1e9)).clone();
  const cv::Mat clean = without.Render(GreyImage(), BootstrappedResult(), {}, std::nullopt).clone();
  ASSERT_EQ(bad.size(), clean.size());
  EXPECT_EQ(cv::norm(bad, clean, cv::NORM_INF), 0.0);
}

// Pixels of exactly `color` in the map panel, where the status lines are (text is drawn
// without anti-aliasing, so its colour appears as given).
int MapPanelPixelsOf(const cv::Mat& canvas, const cv::Scalar& color) {
  cv::Mat mask;
  cv::inRange(canvas.colRange(static_cast<int>(kMapLeft), canvas.cols), color, color, mask);
  return cv::countNonZero(mask);
}

TEST(OperatorViewRenderer, HealthLineIsAmberWhenDoubtfulAndRedWhenInconsistent) {
  const cv::Scalar amber(0, 191, 255);  // BGR of amber, #FFBF00
  const cv::Scalar red(80, 80, 255);    // the view's light red for what stops the robot
  EXPECT_FALSE(HealthStatusLine(robot::EstimateHealth::kTracking).has_value());
  const std::optional<HealthLine> doubtful = HealthStatusLine(robot::EstimateHealth::kDoubtful);
  ASSERT_TRUE(doubtful.has_value());
  EXPECT_EQ(doubtful->text, "DOUBTFUL: robot slowed");
  EXPECT_EQ(doubtful->color, amber);
  const std::optional<HealthLine> inconsistent = HealthStatusLine(robot::EstimateHealth::kInconsistent);
  ASSERT_TRUE(inconsistent.has_value());
  EXPECT_EQ(inconsistent->text, "INCONSISTENT: robot stopped");
  EXPECT_EQ(inconsistent->color, red);
  EXPECT_EQ(HealthStatusLine(robot::EstimateHealth::kTrackingLost)->color, red);
  EXPECT_EQ(HealthStatusLine(robot::EstimateHealth::kFilterUnhealthy)->color, red);

  // Drawn: a healthy, tracking frame has neither colour; each verdict adds its own.
  OperatorViewOptions o = TestOptions();
  o.draw_text = true;
  const auto pixels_of = [&](robot::EstimateHealth health, const cv::Scalar& color) {
    OperatorViewRenderer renderer(o, cv::Size(kWidth, kHeight));
    OperatorViewFrame frame;
    frame.image = GreyImage();
    frame.result = BootstrappedResult();
    frame.health = health;
    return MapPanelPixelsOf(renderer.Render(frame), color);
  };
  EXPECT_EQ(pixels_of(robot::EstimateHealth::kTracking, amber), 0);
  EXPECT_EQ(pixels_of(robot::EstimateHealth::kTracking, red), 0);
  EXPECT_GT(pixels_of(robot::EstimateHealth::kDoubtful, amber), 0);
  EXPECT_EQ(pixels_of(robot::EstimateHealth::kDoubtful, red), 0);
  EXPECT_GT(pixels_of(robot::EstimateHealth::kInconsistent, red), 0);
  EXPECT_EQ(pixels_of(robot::EstimateHealth::kInconsistent, amber), 0);
}

TEST(OperatorViewOptions, ValidationNamesTheOption) {
  OperatorViewOptions o;
  o.image_scale = 0.0;
  try {
    Validate(o);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("view.image_scale"), std::string::npos) << e.what();
  }
  o = OperatorViewOptions();
  o.sink = ViewSink::kHeadless;
  EXPECT_THROW(Validate(o), core::Error);
  o.map_x_min_m = 5.0;
  o.video_file = "x.avi";
  EXPECT_THROW(Validate(o), core::Error);
}

TEST(OperatorViewOptions, LoadsTheViewSection) {
  test::ScopedTempDir dir("operator_view_config");
  const std::string file = dir.Join("view.yaml");
  std::ofstream(file) << "%YAML:1.0\nview:\n  sink: headless\n  video_file: out.avi\n  snapshot_every_frames: 5\n"
                         "  image_scale: 1.5\n  map_z_max_m: 6.0\n";
  const core::ConfigFile config = core::ConfigFile::Open(file);
  const OperatorViewOptions o = LoadOperatorViewOptions(config.Root().Section("view"));
  EXPECT_EQ(o.sink, ViewSink::kHeadless);
  EXPECT_EQ(o.video_file, "out.avi");
  EXPECT_EQ(o.snapshot_every_frames, 5);
  EXPECT_DOUBLE_EQ(o.image_scale, 1.5);
  EXPECT_DOUBLE_EQ(o.map_z_max_m, 6.0);
  EXPECT_NO_THROW(config.CheckAllKeysUsed());

  std::ofstream(file) << "%YAML:1.0\nview:\n  sink: headless\n";
  const core::ConfigFile bad = core::ConfigFile::Open(file);
  try {
    LoadOperatorViewOptions(bad.Root().Section("view"));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("view.sink"), std::string::npos) << e.what();
  }
}

OperatorViewFrame TestFrame(int i) {
  OperatorViewFrame f;
  f.image = GreyImage();
  f.result = BootstrappedResult();
  f.result.t_ns = i * 33333333LL;
  f.result.p_WI_m = Eigen::Vector3d(0.01 * i, 0.0, 0.02 * i);
  f.result.features.push_back(Feature(1, FeatureTrackStatus::kMeasured, {100.0 + i, 80.0}, Eigen::Matrix2d::Identity()));
  return f;
}

TEST(OperatorView, HeadlessWritesAReadableVideoAndSnapshots) {
  test::ScopedTempDir dir("operator_view_video");
  OperatorViewOptions o = TestOptions();
  o.sink = ViewSink::kHeadless;
  o.video_file = dir.Join("operator.avi");
  o.snapshot_dir = dir.Join("snapshots");
  o.snapshot_every_frames = 3;
  constexpr int kFrames = 7;
  cv::Size canvas_size;
  {
    OperatorView view(o, cv::Size(kWidth, kHeight));
    canvas_size = view.renderer().canvas_size();
    for (int i = 0; i < kFrames; ++i) view.Show(TestFrame(i));
    EXPECT_FALSE(fs::exists(o.video_file));  // still NAME.partial.avi
    view.Close();
    EXPECT_EQ(view.stats().frames, kFrames);
    EXPECT_EQ(view.stats().snapshots, 3);
  }
  ASSERT_TRUE(fs::exists(o.video_file));
  EXPECT_FALSE(fs::exists(dir.Join("operator.partial.avi")));
  cv::VideoCapture capture(o.video_file);
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  cv::Mat image;
  while (capture.read(image)) {
    EXPECT_EQ(image.size(), canvas_size);
    ++frames;
  }
  EXPECT_EQ(frames, kFrames);
  // Frames 0, 3 and 6, each showing its own frame: the feature measured at (100 + i, 80) px
  // is red there (the display pixel computed here for the 2x scaling), the image beside it
  // is grey, and the interface's heading arrow ends 0.3 m up the page from
  // p_WI = (0.01 i, 0, 0.02 i) on the map.
  for (const int i : {0, 3, 6}) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", i);
    const cv::Mat png = cv::imread(dir.Join(std::string("snapshots/") + name));
    ASSERT_FALSE(png.empty()) << name;
    ASSERT_EQ(png.size(), canvas_size);
    EXPECT_EQ(At(png, Display(100.0 + i, 80.0)), Bgr(view_colors::kMeasured)) << name;
    // 6 camera px to either side (12 display px) is outside the dot and its 3 sigma ellipse
    // (S = I: 3 camera px): a snapshot of frame 0 seen at frame 6's position is grey.
    for (const double du : {-6.0, 6.0}) {
      EXPECT_EQ(At(png, Display(100.0 + i + du, 80.0)), cv::Vec3b(128, 128, 128)) << name << " at " << du;
    }
    const double x_m = 0.01 * i, z_m = 0.02 * i;
    EXPECT_TRUE(ColorNear(png, {kMapLeft + (4.0 - x_m) * kPxPerM, (4.0 - z_m - 0.3) * kPxPerM},
                          view_colors::kInterface)) << name;
  }
  int files = 0;
  for (const auto& entry : fs::directory_iterator(o.snapshot_dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename().string().rfind(".partial", 0), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 3);
}

TEST(OperatorView, AsyncShowsEveryFrameWhenItKeepsUp) {
  test::ScopedTempDir dir("operator_view_async");
  OperatorViewOptions o = TestOptions();
  o.sink = ViewSink::kHeadless;
  o.video_file = dir.Join("operator.avi");
  constexpr int kFrames = 5;
  {
    AsyncOperatorView view(o, cv::Size(kWidth, kHeight), /*capacity=*/kFrames);
    for (int i = 0; i < kFrames; ++i) view.Submit(TestFrame(i));
    view.Close();
    EXPECT_EQ(view.stats().frames + view.stats().dropped, kFrames);
    EXPECT_EQ(view.stats().dropped, 0);
  }
  cv::VideoCapture capture(o.video_file);
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  cv::Mat image;
  while (capture.read(image)) ++frames;
  EXPECT_EQ(frames, kFrames);
}

TEST(OperatorView, BadOutputPathsGiveAClearError) {
  test::ScopedTempDir dir("operator_view_bad");
  OperatorViewOptions o = TestOptions();
  o.sink = ViewSink::kHeadless;
  o.video_file = dir.Join("no_such_folder/operator.avi");
  try {
    OperatorView view(o, cv::Size(kWidth, kHeight));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("view.video_file " + o.video_file), std::string::npos) << e.what();
  }
  // A snapshot folder below a regular file cannot be created.
  std::ofstream(dir.Join("a_file")) << "x";
  o.video_file.clear();
  o.snapshot_dir = dir.Join("a_file/snapshots");
  try {
    OperatorView view(o, cv::Size(kWidth, kHeight));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("view.snapshot_dir " + o.snapshot_dir), std::string::npos) << e.what();
  }
}

TEST(OperatorView, WindowWithoutADisplayIsAClearError) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved_display = display ? display : "";
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  const std::string saved_wayland = wayland ? wayland : "";
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  OperatorViewOptions o = TestOptions();
  o.sink = ViewSink::kWindow;
  try {
    OperatorView view(o, cv::Size(kWidth, kHeight));
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("DISPLAY"), std::string::npos) << e.what();
  }
  if (display) setenv("DISPLAY", saved_display.c_str(), 1);
  if (wayland) setenv("WAYLAND_DISPLAY", saved_wayland.c_str(), 1);
}

}  // namespace
}  // namespace mimic::tools::teleop
