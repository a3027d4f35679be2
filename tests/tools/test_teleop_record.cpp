// Recording a session and replaying it exactly (issue 19, items 1 and 2; docs/teleop.md
// "Recording a session", "Exact replay"). A live run — a short simulated paper_robot as a
// lossless video through --camera and its inertial lines over UDP on 127.0.0.1 in real time,
// stamped at arrival with a camera latency, so that the command prediction uses the inertial
// samples received since each frame — is recorded with --record; the recording replayed with
// --replay_timing recorded writes the same trajectory.tum, map.csv and commands.csv, byte for
// byte. A recording of a replay holds the dataset's frames unchanged (lossless) and replays to
// the same files; bad input and a run that fails leave no recording; the writer's queue, when
// full, leaves samples out and counts them instead of waiting.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "core/dataset.h"
#include "core/error.h"
#include "robot/clock.h"
#include "tests/test_calibrations.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/imu_send/imu_send.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/recording_files.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/session_recorder.h"

namespace mimic::tools::teleop {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::SummaryNumber;

constexpr char kConfig[] = "configs/paper.yaml";
// paper_robot's first seconds: the start is verified (1 s), the user begins to walk backward.
constexpr double kDuration_s = 5.0;
// Arrival stamps: a frame is stamped this long before it arrives, so the inertial samples of
// the last 50 ms wait in the merge when it is estimated (what the prediction uses).
constexpr double kCameraLatency_s = 0.05;
// The files the acceptance compares.
const char* const kComparedFiles[] = {"trajectory.tum", "map.csv", "commands.csv"};

std::string FileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void ExpectSameFiles(const std::string& a, const std::string& b) {
  for (const char* name : kComparedFiles) {
    const std::string bytes_a = FileBytes(fs::path(a) / name);
    EXPECT_FALSE(bytes_a.empty()) << name;
    EXPECT_TRUE(bytes_a == FileBytes(fs::path(b) / name)) << name << " differs between " << a << " and " << b;
  }
}

TeleopOptions BaseOptions(const std::string& out) {
  TeleopOptions o;
  o.config_file = kConfig;
  o.out_dir = out;
  o.loop.progress_every_frames = 0;
  return o;
}

// The recording replayed with its own config, in its recorded order; the run folder written.
RunFolder ReplayRecording(const std::string& recording, const std::string& out) {
  TeleopOptions o = BaseOptions(out);
  o.dataset_dir = recording;
  o.config_file = (fs::path(recording) / kRecordedConfig).string();
  o.replay_timing = ReplayTiming::kRecorded;
  TeleopOutcome outcome;
  RunFolder run = RunTeleop(o, nullptr, {}, &outcome);
  WriteRunFolderAtomically(out, run);
  return run;
}

class TeleopRecord : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScopedTempDir("teleop_record");
    tools::simulate::Scenario scenario = test::ShortPaperRobot(kDuration_s);
    scenario.render.samples_per_pixel = 1;
    dataset_dir_ = test::SimulateInto(scenario, dir_->Join("data"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static test::ScopedTempDir* dir_;
  static std::string dataset_dir_;
};
test::ScopedTempDir* TeleopRecord::dir_ = nullptr;
std::string TeleopRecord::dataset_dir_;

TEST_F(TeleopRecord, ALiveRunRecordedAndReplayedWritesTheSameFilesByteForByte) {
  const core::Dataset dataset = core::LoadDataset(dataset_dir_);
  const std::string video = dir_->Join("frames.avi");
  ASSERT_EQ(imu_send::WriteDatasetVideo(dataset, video), static_cast<int>(dataset.frames.size()));
  TeleopOptions live = BaseOptions(dir_->Join("live"));
  live.camera = video;
  live.camera_yaml = dataset_dir_ + "/mav0/cam0/sensor.yaml";
  live.imu = "udp://127.0.0.1:0";
  live.camera_latency_s = kCameraLatency_s;
  live.record_dir = dir_->Join("recording");
  std::thread sender;
  const std::vector<imu_send::TimedLine> lines = imu_send::DatasetLines(dataset);
  live.on_live_ready = [&](int port) {
    imu_send::SendOptions send;
    send.udp_url = "udp://127.0.0.1:" + std::to_string(port);
    send.realtime = true;
    sender = std::thread([&lines, send] { imu_send::SendLines(lines, send); });
  };
  TeleopOutcome outcome;
  const RunFolder live_run = RunTeleop(live, nullptr, {}, &outcome);
  ASSERT_TRUE(sender.joinable());
  sender.join();
  WriteRunFolderAtomically(live.out_dir, live_run);
  ASSERT_GT(outcome.frames, 0);
  EXPECT_EQ(SummaryNumber(live_run, "record_frames"), outcome.frames);
  EXPECT_EQ(SummaryNumber(live_run, "record_dropped_full"), 0.0);
  // The commands were made with the pose at the send moment, over the samples received since.
  EXPECT_GT(outcome.predicted_frames, outcome.frames / 2);
  EXPECT_GT(SummaryNumber(live_run, "prediction_ahead_samples_mean"), 1.0);
  EXPECT_GE(SummaryNumber(live_run, "prediction_horizon_mean_ms"), 1e3 * kCameraLatency_s);

  // The recording is a dataset: the frames the pipeline got, with their arrival.
  const core::Dataset recorded = core::LoadDataset(live.record_dir);
  EXPECT_EQ(static_cast<int>(recorded.frames.size()), outcome.frames);
  const std::vector<RecordedArrival> arrivals = ReadArrivalCsv(live.record_dir + "/mav0/cam0/arrival.csv");
  ASSERT_EQ(arrivals.size(), recorded.frames.size());
  for (const RecordedArrival& a : arrivals) {
    // Arrival stamps: the stamp is the arrival less the camera's latency.
    EXPECT_NEAR(core::NanosecondsToSeconds(a.arrival_ns - a.t_ns), kCameraLatency_s, 0.05);
  }

  const RunFolder replay_run = ReplayRecording(live.record_dir, dir_->Join("replay"));
  EXPECT_EQ(SummaryNumber(replay_run, "recorded_sequence_gaps"), 0.0);
  EXPECT_EQ(SummaryNumber(replay_run, "predicted_frames"), outcome.predicted_frames);
  ExpectSameFiles(live.out_dir, dir_->Join("replay"));
}

TEST_F(TeleopRecord, ARecordingOfAReplayHoldsTheFramesLosslesslyAndReplaysToTheSameFiles) {
  TeleopOptions replay = BaseOptions(dir_->Join("replay_run"));
  replay.dataset_dir = dataset_dir_;
  replay.record_dir = dir_->Join("replay_recording");
  TeleopOutcome outcome;
  const RunFolder run = RunTeleop(replay, nullptr, {}, &outcome);
  WriteRunFolderAtomically(replay.out_dir, run);
  const core::Dataset source = core::LoadDataset(dataset_dir_);
  const core::Dataset recorded = core::LoadDataset(replay.record_dir);
  ASSERT_EQ(recorded.frames.size(), source.frames.size());
  ASSERT_EQ(recorded.inertial.size(), source.inertial.size());
  ASSERT_EQ(recorded.orientation.size(), source.orientation.size());
  for (std::size_t i = 0; i < source.frames.size(); i += 25) {
    const cv::Mat a = cv::imread(source.frames[i].path, cv::IMREAD_GRAYSCALE);
    const cv::Mat b = cv::imread(recorded.frames[i].path, cv::IMREAD_GRAYSCALE);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::countNonZero(a != b), 0) << "frame " << i;
  }
  for (std::size_t i = 0; i < source.inertial.size(); ++i) {
    EXPECT_EQ(recorded.inertial[i].f_S_mps2, source.inertial[i].f_S_mps2);
    EXPECT_EQ(recorded.inertial[i].w_S_radps, source.inertial[i].w_S_radps);
  }
  EXPECT_TRUE(fs::exists(fs::path(replay.record_dir) / kRecordedConfig));
  EXPECT_TRUE(FileBytes(fs::path(replay.record_dir) / kRecordedConfig) == FileBytes(kConfig));
  ReplayRecording(replay.record_dir, dir_->Join("replay_of_recording"));
  ExpectSameFiles(replay.out_dir, dir_->Join("replay_of_recording"));
}

TEST_F(TeleopRecord, BadInputAndAFailingRunLeaveNoRecording) {
  // A folder that is neither empty nor a recording is not replaced.
  const std::string occupied = dir_->Join("occupied");
  fs::create_directories(occupied);
  std::ofstream(occupied + "/notes.txt") << "mine";
  TeleopOptions o = BaseOptions(dir_->Join("bad_run"));
  o.dataset_dir = dataset_dir_;
  o.record_dir = occupied;
  try {
    RunTeleop(o, nullptr, {}, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("--record " + occupied));
  }
  EXPECT_TRUE(fs::exists(occupied + "/notes.txt"));

  // A dataset that is not a recording has no recorded order.
  TeleopOptions not_recording = BaseOptions(dir_->Join("bad_run2"));
  not_recording.dataset_dir = dataset_dir_;
  not_recording.replay_timing = ReplayTiming::kRecorded;
  try {
    RunTeleop(not_recording, nullptr, {}, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("--replay_timing recorded"));
    EXPECT_THAT(e.what(), HasSubstr("arrival.csv"));
  }

  // A run that fails midway (a frame that does not decode) leaves no recording behind.
  const std::string broken = dir_->Join("broken");
  fs::copy(dataset_dir_, broken, fs::copy_options::recursive);
  const core::Dataset dataset = core::LoadDataset(broken);
  std::ofstream(dataset.frames[dataset.frames.size() / 2].path, std::ios::trunc) << "not a png";
  TeleopOptions failing = BaseOptions(dir_->Join("broken_run"));
  failing.dataset_dir = broken;
  failing.record_dir = dir_->Join("broken_recording");
  EXPECT_THROW(RunTeleop(failing, nullptr, {}, nullptr), core::Error);
  EXPECT_FALSE(fs::exists(failing.record_dir));
  for (const auto& entry : fs::directory_iterator(dir_->path())) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("broken_recording.partial")));
  }
}

// The loop never waits for the writer: a queue of one sample, fed frames far faster than PNG
// encoding goes, leaves most of them out and counts every one.
TEST(SessionRecorder, AFullQueueLeavesSamplesOutAndCountsThemWithoutWaiting) {
  test::ScopedTempDir dir("session_recorder_full");
  std::ofstream(dir.Join("config.yaml")) << "%YAML:1.0\n";
  RecordingSetup setup;
  setup.camera = test::DavisonCalibration();  // 320x240
  setup.config_file = dir.Join("config.yaml");
  RecorderOptions options;
  options.queue_capacity = 1;
  constexpr int kFrames = 200;
  RecorderStats stats;
  {
    SessionRecorder recorder(dir.Join("rec"), "--record rec", setup, options);
    cv::Mat image(240, 320, CV_8UC1);
    cv::randu(image, 0, 255);  // noise: slow to encode
    for (int i = 0; i < kFrames; ++i) {
      core::CameraFrame frame;
      frame.t_ns = (i + 1) * 33333333LL;
      frame.image = image;
      recorder.OnSample(frame, robot::SteadyNow_ns());
    }
    stats = recorder.Finish();
  }
  EXPECT_GT(stats.dropped_full, 0);
  EXPECT_EQ(stats.frames + stats.dropped_full, kFrames);
  EXPECT_EQ(stats.max_queued, 1);
  // Only frames were recorded: the dataset is one for a run without the inertial sensors.
  core::DatasetReadOptions read;
  read.inertial_may_be_empty = true;
  const core::Dataset recorded = core::LoadDataset(dir.Join("rec"), read);
  EXPECT_EQ(static_cast<std::int64_t>(recorded.frames.size()), stats.frames);
}

TEST(TeleopRecordOptions, RefusesTheReplayAndRecordFlagsWhereTheyMeanNothingNamingTheFlag) {
  auto check = [](const std::function<void(TeleopOptions*, LiveFlagsGiven*)>& set) {
    TeleopOptions o;
    o.dataset_dir = "d";
    o.config_file = "c";
    o.out_dir = "o";
    LiveFlagsGiven given;
    set(&o, &given);
    return CheckTeleopOptions(o, given);
  };
  EXPECT_EQ(check([](TeleopOptions* o, LiveFlagsGiven*) {
              o->record_dir = "rec";
              o->replay_timing = ReplayTiming::kRecorded;
            }),
            "");
  EXPECT_THAT(check([](TeleopOptions* o, LiveFlagsGiven*) {
                o->replay_timing = ReplayTiming::kRecorded;
                o->realtime = true;
              }),
              HasSubstr("--replay_timing recorded: not with --realtime"));
  EXPECT_THAT(check([](TeleopOptions* o, LiveFlagsGiven* given) {
                o->dataset_dir.clear();
                o->camera = "v.avi";
                o->imu = "udp://127.0.0.1:0";
                given->replay_timing = true;
              }),
              HasSubstr("--replay_timing: only with --dataset"));
  EXPECT_THAT(check([](TeleopOptions* o, LiveFlagsGiven* given) {
                o->replay_camera_delay_s = 0.1;
                given->camera_delay = true;
              }),
              HasSubstr("--replay_camera_delay_s: only with --realtime"));
  EXPECT_THAT(check([](TeleopOptions* o, LiveFlagsGiven* given) {
                o->realtime = true;
                o->replay_camera_delay_s = -0.1;
                given->camera_delay = true;
              }),
              HasSubstr("--replay_camera_delay_s"));
  EXPECT_THAT(check([](TeleopOptions* o, LiveFlagsGiven*) { o->record_dir = "o"; }),
              HasSubstr("--record o: the same folder as --out"));
  EXPECT_THROW(ParseReplayTiming("arrival", "--replay_timing"), core::Error);
}

}  // namespace
}  // namespace mimic::tools::teleop
