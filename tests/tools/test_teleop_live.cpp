// mimic_teleop's live mode and operator view (issue 6, item 4 and the acceptance "a simulated
// dataset fed as live streams gives the same accuracy as replay, within 1 cm"): a short
// simulated paper_robot is replayed, then fed as live streams — its frames as a lossless video
// through --camera, its inertial samples over UDP on 127.0.0.1 (mimic_imu_send's library, in
// real time), sender timestamps — and both estimates are scored against the ground truth. The
// replay also drives the headless operator view; bad flag combinations and bad paths are
// refused naming the flag, with nothing written. Waits are bounded (a watchdog stops a live run
// whose sender never comes); nothing asserts on timing.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "core/dataset.h"
#include "core/error.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/imu_send/imu_send.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"

namespace mimic::tools::teleop {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr char kConfig[] = "configs/paper.yaml";
// paper_robot's first seconds: the user stands, then starts walking backward.
constexpr double kDuration_s = 6.0;
// The acceptance: live and replay agree on the accuracy within 1 cm.
constexpr double kMaxAteDifference_m = 0.01;
// The replay itself is accurate (docs/teleop.md: ATE rmse 0.036 m on the whole paper_robot),
// so that the comparison means something.
constexpr double kMaxReplayAte_m = 0.1;
// A live run whose sender never comes is stopped after this long [s] (bounded wait only).
constexpr double kWatchdog_s = 120.0;

// RMS over the estimate's poses of the distance to the ground truth at the same instant (the
// nearest sample of the 200 Hz truth; frames are on its grid), no alignment: the filter's W is
// the truth's (the start pose comes from the config).
double AteRmse_m(const core::Trajectory& estimate, const core::Dataset& dataset) {
  const auto& gt = dataset.ground_truth;
  double sum_m2 = 0.0;
  for (const core::StampedPose& pose : estimate) {
    auto it = std::lower_bound(gt.begin(), gt.end(), pose.t_ns,
                               [](const core::EurocGroundTruthSample& s, core::Timestamp_ns t) {
                                 return s.pose.t_ns < t;
                               });
    if (it == gt.end()) --it;
    sum_m2 += (pose.p_RB - it->pose.p_RB).squaredNorm();
  }
  return estimate.empty() ? 0.0 : std::sqrt(sum_m2 / estimate.size());
}

using test::SummaryNumber;

TeleopOptions BaseOptions(const std::string& out) {
  TeleopOptions o;
  o.config_file = kConfig;
  o.out_dir = out;
  o.loop.progress_every_frames = 0;
  return o;
}

// Sets `*stop` after kWatchdog_s unless cancelled first.
class Watchdog {
 public:
  explicit Watchdog(std::atomic<bool>* stop)
      : thread_([this, stop] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (!wake_.wait_for(lock, std::chrono::duration<double>(kWatchdog_s), [this] { return done_; })) {
            stop->store(true);
          }
        }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

// One short simulated dataset for the whole suite (simulating takes seconds).
class TeleopLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScopedTempDir("teleop_live");
    dataset_dir_ = test::SimulateInto(test::ShortPaperRobot(kDuration_s), dir_->Join("data"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static test::ScopedTempDir* dir_;
  static std::string dataset_dir_;
};
test::ScopedTempDir* TeleopLive::dir_ = nullptr;
std::string TeleopLive::dataset_dir_;

TEST_F(TeleopLive, LiveStreamsGiveTheReplaysAccuracyWithinACentimetre) {
  const core::Dataset dataset = core::LoadDataset(dataset_dir_);
  ASSERT_FALSE(dataset.ground_truth.empty());

  // Replay, with the headless operator view.
  TeleopOptions replay = BaseOptions(dir_->Join("replay"));
  replay.dataset_dir = dataset_dir_;
  replay.headless = true;
  replay.view_out = dir_->Join("replay_view");
  TeleopOutcome replay_outcome;
  const RunFolder replay_run = RunTeleop(replay, nullptr, {}, &replay_outcome);
  ASSERT_EQ(replay_outcome.frames, static_cast<int>(dataset.frames.size()));

  // Live: the frames as a lossless video, the inertial samples over UDP in real time.
  const std::string video = dir_->Join("frames.avi");
  ASSERT_EQ(imu_send::WriteDatasetVideo(dataset, video), static_cast<int>(dataset.frames.size()));
  TeleopOptions live = BaseOptions(dir_->Join("live"));
  live.camera = video;
  live.camera_yaml = dataset_dir_ + "/mav0/cam0/sensor.yaml";  // paper.yaml has no camera:
  live.imu = "udp://127.0.0.1:0";  // a free port, handed to on_live_ready
  live.live_timestamps = LiveTimestamps::kSender;
  std::thread sender;
  imu_send::SendOutcome sent;
  const std::vector<imu_send::TimedLine> lines = imu_send::DatasetLines(dataset);
  live.on_live_ready = [&](int port) {
    ASSERT_GT(port, 0);
    imu_send::SendOptions send;
    send.udp_url = "udp://127.0.0.1:" + std::to_string(port);
    send.realtime = true;
    sender = std::thread([&sent, &lines, send] { sent = imu_send::SendLines(lines, send); });
  };
  std::atomic<bool> stop{false};
  TeleopOutcome live_outcome;
  RunFolder live_run;
  {
    Watchdog watchdog(&stop);
    live_run = RunTeleop(live, &stop, {}, &live_outcome);
  }
  ASSERT_TRUE(sender.joinable());
  sender.join();
  EXPECT_EQ(sent.send_errors, 0);
  EXPECT_EQ(live_outcome.ended, LoopEnd::kEndOfData);
  EXPECT_EQ(live_outcome.frames, replay_outcome.frames);
  // Every line arrived and was used (UDP could lose some: then the figures would say why).
  EXPECT_EQ(SummaryNumber(live_run, "live_imu_received") + 1, static_cast<double>(sent.lines_sent))
      << "all lines but 'end'";
  EXPECT_EQ(SummaryNumber(live_run, "live_imu_dropped_full"), 0.0);
  EXPECT_EQ(SummaryNumber(live_run, "live_imu_late"), 0.0);
  EXPECT_EQ(SummaryNumber(live_run, "live_camera_late"), 0.0);

  const double replay_ate_m = AteRmse_m(replay_run.trajectory, dataset);
  const double live_ate_m = AteRmse_m(live_run.trajectory, dataset);
  RecordProperty("replay_ate_m", std::to_string(replay_ate_m));
  RecordProperty("live_ate_m", std::to_string(live_ate_m));
  std::cout << "ATE rmse against ground truth: replay " << replay_ate_m << " m, live " << live_ate_m
            << " m (" << replay_run.trajectory.size() << " frames)\n";
  EXPECT_LT(replay_ate_m, kMaxReplayAte_m);
  EXPECT_NEAR(live_ate_m, replay_ate_m, kMaxAteDifference_m);
  ASSERT_EQ(live_run.trajectory.size(), replay_run.trajectory.size());

  // The replay's view: a video with every frame and PNG snapshots of the Fig. 5 canvas.
  const fs::path view_dir = replay.view_out;
  ASSERT_TRUE(fs::exists(view_dir / "operator.avi"));
  EXPECT_FALSE(fs::exists(view_dir / "operator.partial.avi"));
  cv::VideoCapture capture((view_dir / "operator.avi").string());
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(static_cast<double>(SummaryNumber(replay_run, "view_frames") + SummaryNumber(replay_run, "view_dropped")),
            static_cast<double>(replay_outcome.frames));
  const cv::Mat first = cv::imread((view_dir / "frame_000000.png").string());
  ASSERT_FALSE(first.empty());
  const cv::Size image = dataset.image_size();
  EXPECT_GT(first.cols, 2 * image.width) << "the camera panel (2x) and the map panel beside it";
  EXPECT_EQ(first.rows, 2 * image.height);
}

TEST(TeleopLiveOptions, RefusesBadCombinationsOfTheLiveAndViewFlagsNamingTheFlag) {
  auto check = [](const std::function<void(TeleopOptions*)>& set, LiveFlagsGiven given = {}) {
    TeleopOptions o;
    o.config_file = "c";
    o.out_dir = "o";
    set(&o);
    return CheckTeleopOptions(o, given);
  };
  EXPECT_EQ(check([](TeleopOptions* o) {
              o->camera = "frames.avi";
              o->imu = "udp://127.0.0.1:7430";
              o->live_timestamps = LiveTimestamps::kSender;
              o->camera_yaml = "cam0.yaml";
              o->headless = true;
              o->view_out = "v";
              o->camera_latency_s = 0.02;
            },
            {/*timestamps=*/true, /*latency=*/true}),
            "");
  EXPECT_EQ(check([](TeleopOptions* o) {
              o->dataset_dir = "d";
              o->view = true;
            }),
            "");

  EXPECT_THAT(check([](TeleopOptions* o) {
                o->dataset_dir = "d";
                o->camera = "0";
                o->imu = "udp://127.0.0.1:1";
              }),
              HasSubstr("--camera"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->imu = "udp://127.0.0.1:1"; }),
              HasSubstr("--imu: needs --camera"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->camera = "0";
                o->realtime = true;
              }),
              HasSubstr("--realtime"));
  // Given with --dataset, the live-only flags are refused even when they restate the default.
  EXPECT_THAT(check([](TeleopOptions* o) { o->dataset_dir = "d"; }, {/*timestamps=*/true, false}),
              HasSubstr("--live_timestamps"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->dataset_dir = "d"; }, {false, /*latency=*/true}),
              HasSubstr("--camera_latency_s / --imu_latency_s"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->dataset_dir = "d";
                o->camera_yaml = "f";
              }),
              HasSubstr("--camera_yaml"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->camera = "0";
                o->imu_latency_s = -1.0;
              }),
              HasSubstr("--imu_latency_s: '-1' is not a latency"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->dataset_dir = "d";
                o->headless = true;
              }),
              HasSubstr("--headless: needs --view_out"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->dataset_dir = "d";
                o->view_out = "v";
              }),
              HasSubstr("--view_out"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->dataset_dir = "d";
                o->view = true;
                o->headless = true;
                o->view_out = "v";
              }),
              HasSubstr("--view and --headless"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->dataset_dir = "d";
                o->headless = true;
                o->view_out = kConfig;  // a file
              }),
              HasSubstr("--view_out"));
}

TEST(TeleopLiveRun, BadLiveInputIsAnErrorNamingTheFlagAndWritesNothing) {
  test::ScopedTempDir dir("teleop_live_bad");
  const std::string view_out = dir.Join("view");
  auto live = [&] {
    TeleopOptions o = BaseOptions(dir.Join("run"));
    o.camera = dir.Join("no_such.avi");
    o.imu = "udp://127.0.0.1:0";
    o.camera_yaml = "tests/data/no_such_sensor.yaml";
    o.headless = true;
    o.view_out = view_out;
    return o;
  };
  auto error_of = [](const TeleopOptions& o) -> std::string {
    try {
      RunTeleop(o, nullptr, {}, nullptr);
    } catch (const core::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(error_of(live()), HasSubstr("--camera_yaml tests/data/no_such_sensor.yaml"));
  TeleopOptions no_calibration = live();
  no_calibration.camera_yaml.clear();
  EXPECT_THAT(error_of(no_calibration), HasSubstr("--camera_yaml FILE"));

  // A real calibration (a simulated cam0/sensor.yaml), then the camera that does not open.
  simulate::Scenario tiny = test::ShortPaperRobot(0.2);
  const std::string data = test::SimulateInto(tiny, dir.Join("data"));
  TeleopOptions no_camera = live();
  no_camera.camera_yaml = data + "/mav0/cam0/sensor.yaml";
  EXPECT_THAT(error_of(no_camera), HasSubstr("--camera: camera " + no_camera.camera));
  TeleopOptions bad_imu = no_camera;
  bad_imu.camera = dir.Join("frames.avi");
  ASSERT_GT(imu_send::WriteDatasetVideo(core::LoadDataset(data), bad_imu.camera), 0);
  bad_imu.imu = "/dev/null";  // not a terminal
  EXPECT_THAT(error_of(bad_imu), HasSubstr("--imu"));
  TeleopOptions no_imu = bad_imu;
  no_imu.imu.clear();
  EXPECT_THAT(error_of(no_imu), HasSubstr("--imu"));
  EXPECT_FALSE(fs::exists(view_out));
  EXPECT_FALSE(fs::exists(dir.Join("run")));
}

}  // namespace
}  // namespace mimic::tools::teleop
