// The robot layer's share of the frame-to-command budget (5 ms, issue 6): the policy's decision,
// recording it, encoding a command, the link's Send, the robot side's decoding, and the
// latency from Send (and from the frame's arrival) to the command's last byte on the socket.
//
//   build/bench/robot_bench_command_path

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "robot/command_log.h"
#include "robot/command_policy.h"
#include "robot/protocol.h"
#include "robot/recording_robot_link.h"
#include "robot/robot_commander.h"
#include "robot/tcp_robot_link.h"
#include "tests/robot/wait_helpers.h"
#include "tools/robot_sim/robot_server.h"

namespace mimic::robot {
namespace {

constexpr double kFrameRate_hz = 30.0;

// The pose of frame `i` of a user walking forward and looking around.
PoseInput WalkingPose(std::int64_t i) {
  const double t_s = static_cast<double>(i) / kFrameRate_hz;
  PoseInput pose;
  pose.t_ns = core::SecondsToNanoseconds(t_s);
  pose.p_WI_m = Eigen::Vector3d(0.1 * std::sin(t_s), 0.0, 0.3 * t_s);
  pose.q_WI = Eigen::Quaterniond(Eigen::AngleAxisd(std::sin(t_s), Eigen::Vector3d::UnitY()));
  return pose;
}

void BM_PolicyDecide(benchmark::State& state) {
  CommandPolicy policy{PolicyOptions()};
  std::vector<CommandDecision> decisions;
  std::int64_t i = 0;
  for (auto _ : state) {
    decisions.clear();
    policy.Decide(WalkingPose(i++), &decisions);
    benchmark::DoNotOptimize(decisions.data());
  }
}
BENCHMARK(BM_PolicyDecide);

void BM_CommanderOnPose(benchmark::State& state) {
  const PolicyOptions options;
  RecordingRobotLink link(PolicyCommandLimits(options));
  const std::string path = "/tmp/mimic_bench_commands.csv";
  {
    CommandLogWriter log(path);
    RobotCommander commander(options, &link, &log);
    std::int64_t i = 0;
    for (auto _ : state) commander.OnPose(WalkingPose(i++), 0);
  }
  std::remove((path + ".part").c_str());
}
BENCHMARK(BM_CommanderOnPose);

void BM_EncodeMoveTo(benchmark::State& state) {
  std::string line;
  std::int64_t seq = 0;
  for (auto _ : state) {
    EncodeCommand(++seq, RobotCommand::MoveTo(1.2345678901, -0.987654321, 0.3), &line);
    benchmark::DoNotOptimize(line.data());
  }
}
BENCHMARK(BM_EncodeMoveTo);

void BM_DecodeMoveTo(benchmark::State& state) {
  std::string line;
  EncodeCommand(12345, RobotCommand::MoveTo(1.2345678901, -0.987654321, 0.3), &line);
  ClientMessage m;
  std::string reason;
  for (auto _ : state) {
    benchmark::DoNotOptimize(DecodeClientMessage(line, &m, &reason));
  }
}
BENCHMARK(BM_DecodeMoveTo);

// Send() of the TCP link (no robot listening: the I/O thread keeps retrying meanwhile).
void BM_TcpLinkSend(benchmark::State& state) {
  LinkOptions o;
  o.address = "tcp://127.0.0.1:9";  // discard port: nothing listens on loopback
  TcpRobotLink link(o, PolicyCommandLimits(PolicyOptions()), "bench");
  std::int64_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        link.Send(RobotCommand::MoveTo(0.001 * static_cast<double>(i++ % 1000), 0.0, 0.3), 0));
  }
  link.Shutdown();
}
BENCHMARK(BM_TcpLinkSend);

// Send → last byte written (LinkStats::send_latency) and frame arrival → written
// (origin_latency), against mimic_robot_sim's server in-process on loopback, at a camera-like
// pace: each "frame" arrived kFrameToSend before its command is sent, a head target and a move
// alternate, kCommandPeriod apart. The counters are the link's own percentiles [ms], to hold
// against the 5 ms budget; the iteration time includes the pacing sleep only when timing is
// not paused (it is, around the sleep).
constexpr int kPacedCommands = 150;
constexpr std::chrono::milliseconds kCommandPeriod{5};
constexpr core::Timestamp_ns kFrameToSend_ns = 100'000;  // 0.1 ms
void BM_TcpLinkLatencyToRobot(benchmark::State& state) {
  tools::robot_sim::RobotServer server(tools::robot_sim::RobotSimOptions(),
                                       RobotAddress{"127.0.0.1", 0}, nullptr);
  server.Start();
  LinkOptions o;
  o.address = "tcp://127.0.0.1:" + std::to_string(server.port());
  TcpRobotLink link(o, PolicyCommandLimits(PolicyOptions()), "bench");
  if (!test::WaitFor([&] { return link.connected(); })) {
    state.SkipWithError("the link did not connect to the in-process robot");
    return;
  }
  std::int64_t i = 0;
  for (auto _ : state) {
    const core::Timestamp_ns arrival_ns = SteadyNow_ns() - kFrameToSend_ns;
    const RobotCommand c = i % 2 == 0 ? RobotCommand::Head(0.001 * static_cast<double>(i), 0.0)
                                      : RobotCommand::MoveTo(0.01 * static_cast<double>(i), 0.0, 0.3);
    benchmark::DoNotOptimize(link.Send(c, arrival_ns));
    ++i;
    state.PauseTiming();
    std::this_thread::sleep_for(kCommandPeriod);
    state.ResumeTiming();
  }
  if (!test::WaitFor([&] { return link.Stats().commands_written >= i; })) {
    state.SkipWithError("not every command was written");
    return;
  }
  const LinkStats stats = link.Stats();
  state.counters["send_p50_ms"] = stats.send_latency.p50_ms;
  state.counters["send_p99_ms"] = stats.send_latency.p99_ms;
  state.counters["send_max_ms"] = stats.send_latency.max_ms;
  state.counters["frame_p50_ms"] = stats.origin_latency.p50_ms;
  state.counters["frame_p99_ms"] = stats.origin_latency.p99_ms;
  state.counters["nacks"] = static_cast<double>(stats.nacks);
  link.Shutdown();
}
BENCHMARK(BM_TcpLinkLatencyToRobot)->Iterations(kPacedCommands)->UseRealTime();

}  // namespace
}  // namespace mimic::robot
