// mimic_teleop: the teleoperation pipeline (docs/teleop.md). Replays a dataset through the
// estimator, as fast as possible or in real time (--realtime), or runs it on live sources (a
// camera and an inertial line stream, docs/live-sources.md); hands each frame's pose to the
// robot command policy and, with --robot, to a robot over the robot protocol; shows the
// operator's view (--view, or --headless --view_out DIR); writes the run folder (commands.csv
// included).
//   mimic_teleop --config configs/paper.yaml --out RUN
//                (--dataset DIR [--realtime] | --camera SRC [--imu SRC] [--camera_yaml FILE]
//                 [--live_timestamps arrival|sender] [--camera_latency_s S] [--imu_latency_s S])
//                [--robot tcp://HOST:PORT] [--view | --headless --view_out DIR]
//                [--no-inertial] [--no-vision] [--progress_every N]
// Exit status 0 on success, 1 when some frame's filter state failed its health check, 2 on bad
// input (naming the flag or file), 128 + the signal's number after SIGINT (130) or SIGTERM
// (143): the robot is stopped and the run folder of what was processed is written first.

#include <glog/logging.h>
#include <signal.h>

#include <atomic>
#include <cstring>
#include <exception>
#include <iostream>

#include "core/error.h"
#include "tools/common/exit_codes.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"

namespace {

// Set by the signal handler, read by the loop (lock-free atomics are async-signal-safe).
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

// The shell's convention for "ended by signal N".
constexpr int kExitSignalBase = 128;

void OnSignal(int signal) {
  g_signal.store(signal);
  g_stop.store(true);
}

void InstallSignalHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A robot that goes away must not kill the client with SIGPIPE (the link reconnects).
  signal(SIGPIPE, SIG_IGN);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mimic::tools;
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  const teleop::CommandLine cl = teleop::ParseCommandLine(argc, argv);
  if (cl.help) {
    std::cout << teleop::Usage() << "\n";
    return kExitOk;
  }
  if (!cl.error.empty()) {
    std::cerr << cl.error << "\nusage: " << teleop::Usage() << "\n";
    return kExitBadInput;
  }
  try {
    teleop::CheckOutputFolder(cl.options.out_dir);
  } catch (const std::exception& e) {
    std::cerr << "--out: " << e.what() << "\n";
    return kExitBadInput;
  }
  InstallSignalHandlers();
  teleop::TeleopOutcome outcome;
  mimic::tools::RunFolder run;
  try {
    run = teleop::RunTeleop(cl.options, &g_stop, /*observer=*/{}, &outcome);
  } catch (const mimic::core::Error& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    teleop::WriteRunFolderAtomically(cl.options.out_dir, run);
  } catch (const std::exception& e) {
    std::cerr << "--out " << cl.options.out_dir << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  LOG(INFO) << teleop::OutcomeLine(outcome, run) << " -> " << cl.options.out_dir;
  if (outcome.ended == teleop::LoopEnd::kStopRequested) {
    LOG(INFO) << "stopped by signal " << g_signal.load() << " (" << strsignal(g_signal.load())
              << "): robot stopped, run folder written";
    return kExitSignalBase + g_signal.load();
  }
  return outcome.unhealthy_frames > 0 ? kExitFailure : kExitOk;
}
