// mimic_teleop --web end to end: the pipeline runs the first 7 s of paper_robot in real time
// with the operator page on loopback; a client reads the live view and the status, presses
// stop at frame 100 and resume at frame 150. The run's own record (commands.csv) then shows
// the operator's stop, nothing sent while it held, and the resume; it obeys the policy's check.

#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "robot/command_check.h"
#include "tests/robot/wait_helpers.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/teleop/pipeline.h"
#include <httplib.h>  // last: its <resolv.h> macro _res breaks Eigen's headers read after it

namespace mimic::tools::teleop {
namespace {

using robot::CommandKind;
using robot::DecisionReason;

constexpr double kDuration_s = 7.0;  // the user walks backward over 0-9 s: moves throughout
constexpr int kStopFrame = 100;
constexpr int kResumeFrame = 150;
constexpr double kMaxWait_s = 60.0;

// The frame the page's status shows (-1 before the first).
int StatusFrame(httplib::Client* client) {
  const httplib::Result r = client->Get("/status.json");
  if (!r || r->status != 200) return -1;
  const nlohmann::json s = nlohmann::json::parse(r->body);
  return s.contains("frame") ? s["frame"].get<int>() : -1;
}

TEST(TeleopWeb, TheOperatorsStopHoldsTheRobotInTheRunsRecordUntilResume) {
  test::ScopedTempDir dir("teleop_web");
  tools::simulate::Scenario scenario = test::ShortPaperRobot(kDuration_s);
  scenario.render.samples_per_pixel = 1;
  const std::string data = test::SimulateInto(scenario, dir.Join("data"));

  TeleopOptions options;
  options.dataset_dir = data;
  options.config_file = "configs/paper.yaml";
  options.out_dir = dir.Join("run");
  options.realtime = true;
  options.loop.progress_every_frames = 0;
  options.web_address = "127.0.0.1:0";
  std::atomic<int> port{0};
  options.on_web_ready = [&](int p, const std::string& url) {
    EXPECT_EQ(url, "http://127.0.0.1:" + std::to_string(p) + "/") << "loopback: no token";
    port.store(p);
  };

  std::atomic<bool> stopped{false};
  std::atomic<bool> resumed{false};
  std::atomic<bool> jpeg_seen{false};
  std::thread operator_thread([&] {
    if (!test::WaitFor([&] { return port.load() > 0; }, kMaxWait_s)) return;
    httplib::Client client("127.0.0.1", port.load());
    client.set_read_timeout(5, 0);
    // The live view of the real run: one part of the stream.
    client.Get("/stream.mjpg", [&](const char* data, std::size_t size) {
      jpeg_seen.store(std::string(data, size).find("Content-Type: image/jpeg") != std::string::npos);
      return !jpeg_seen.load();
    });
    if (!test::WaitFor([&] { return StatusFrame(&client) >= kStopFrame; }, kMaxWait_s)) return;
    const httplib::Result stop = client.Post("/stop");
    stopped.store(stop && stop->status == 200);
    if (!test::WaitFor([&] { return StatusFrame(&client) >= kResumeFrame; }, kMaxWait_s)) return;
    const httplib::Result resume = client.Post("/resume");
    resumed.store(resume && resume->status == 200);
  });
  TeleopOutcome outcome;
  const RunFolder run = RunTeleop(options, nullptr, {}, &outcome);
  operator_thread.join();
  ASSERT_TRUE(stopped.load());
  ASSERT_TRUE(resumed.load());
  EXPECT_TRUE(jpeg_seen.load());

  const std::vector<robot::CommandDecision>& record = run.commands;
  std::size_t stop_row = record.size();
  for (std::size_t i = 0; i < record.size(); ++i) {
    if (record[i].reason == DecisionReason::kOperatorStop) {
      stop_row = i;
      break;
    }
  }
  ASSERT_LT(stop_row, record.size()) << "no operator_stop in the record";
  EXPECT_EQ(record[stop_row].command.kind, CommandKind::kStop);
  EXPECT_TRUE(record[stop_row].sent);
  int moves_before = 0;
  for (std::size_t i = 0; i < stop_row; ++i) {
    moves_before += record[i].sent && record[i].command.kind == CommandKind::kMove ? 1 : 0;
  }
  EXPECT_GT(moves_before, 0) << "the robot was moving before the stop";
  std::size_t i = stop_row + 1;
  for (; i < record.size() && record[i].reason == DecisionReason::kOperatorStop; ++i) {
    EXPECT_FALSE(record[i].sent) << "row " << i;
  }
  // About 50 frames held (stop at >= 100, resume at >= 150), two decisions each.
  EXPECT_GT(i - stop_row, 60u);
  std::size_t resume_row = i;
  while (resume_row < record.size() && !record[resume_row].sent) ++resume_row;
  ASSERT_LT(resume_row, record.size()) << "nothing sent after the resume";
  EXPECT_EQ(record[resume_row].command.kind, CommandKind::kMove);
  EXPECT_EQ(record[resume_row].reason, DecisionReason::kResumeAfterStop);
  EXPECT_TRUE(robot::CheckCommands(record, robot::PolicyOptions()).empty());
}

}  // namespace
}  // namespace mimic::tools::teleop
