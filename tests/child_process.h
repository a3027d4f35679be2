#pragma once
// One of mimic's executables run as a child process by a test: its stderr appended to a log
// file, optionally its stdout on a pipe; killed (if still running) when this goes away.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "robot/clock.h"
#include "tests/robot/wait_helpers.h"

extern char** environ;

namespace mimic::test {

// build/bin/mimic_<name>, next to the folder of the running test executable (build/tests).
inline std::string BinaryPath(const std::string& executable) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (self.parent_path().parent_path() / "bin" / executable).string();
}

class ChildProcess {
 public:
  ChildProcess(const std::string& path, const std::vector<std::string>& args,
               const std::string& stderr_log, bool capture_stdout = false) {
    int out[2] = {-1, -1};
    if (capture_stdout && ::pipe(out) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (capture_stdout) {
      posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
      posix_spawn_file_actions_addclose(&actions, out[0]);
    }
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_log.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    std::vector<std::string> argv_text = {path};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    if (capture_stdout) {
      ::close(out[1]);
      out_fd_ = out[0];
    }
  }
  ~ChildProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      Wait(kMaxWait_s);
    }
    if (out_fd_ >= 0) ::close(out_fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void Signal(int signal) { ::kill(pid_, signal); }
  // The exit status, or -1 when it has not exited within `max_s` (or died of a signal).
  int Wait(double max_s) {
    const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
    while (SecondsSince(start_ns) < max_s) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(kPollPeriod_ms));
    }
    return -1;
  }
  bool started() const { return pid_ > 0; }
  int stdout_fd() const { return out_fd_; }  // -1 unless captured

 private:
  static constexpr int kPollPeriod_ms = 5;
  pid_t pid_ = -1;
  int out_fd_ = -1;
};

}  // namespace mimic::test
