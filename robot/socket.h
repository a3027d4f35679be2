#pragma once
// The few POSIX socket pieces the robot link and mimic_robot_sim share: an owning file
// descriptor, a wake-up event for poll loops, non-blocking TCP connect / listen / accept, and a
// send buffer for non-blocking writes. Errors come back as text (the callers log them and carry
// on: a network error is an event to recover from, not a bug).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "robot/link_options.h"

namespace mimic::robot {

std::string ErrnoText(int error_number);

// Closes its descriptor when destroyed or reset.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { Reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.Release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int Release();
  void Reset(int fd = -1);

 private:
  int fd_ = -1;
};

// An eventfd that wakes a poll() loop; Notify() is async-signal-safe and never blocks.
class WakeEvent {
 public:
  WakeEvent();  // CHECK-fails when the kernel has no descriptors left
  void Notify();
  void Drain();
  int fd() const { return fd_.get(); }

 private:
  UniqueFd fd_;
};

// Starts a non-blocking connection to `address` (resolving its host). Returns an invalid fd and
// sets *error on failure; *in_progress is true when the connection completes later (poll for
// POLLOUT, then ConnectResult).
UniqueFd ConnectNonBlocking(const RobotAddress& address, bool* in_progress, std::string* error);
// "" when the non-blocking connect on `fd` succeeded, otherwise why not.
std::string ConnectResult(int fd);

// A non-blocking listening socket on `address` (port 0 = any free port), with SO_REUSEADDR so a
// restarted server can take its port back at once.
UniqueFd ListenTcp(const RobotAddress& address, std::string* error);
int LocalPort(int fd);  // the port a socket is bound to, -1 on error
// Accepts one connection as a non-blocking stream; invalid when none is pending (or on error,
// with *error set). *peer is "HOST:PORT".
UniqueFd AcceptStream(int listen_fd, std::string* peer, std::string* error);

// Bytes waiting to be written to a non-blocking socket, in order.
class SendBuffer {
 public:
  void Append(std::string_view bytes);
  // Writes as much as the socket takes now. False with *error set when the connection failed.
  bool Flush(int fd, std::string* error);
  std::size_t pending() const { return data_.size() - offset_; }
  void Clear();
  // Byte counts since construction, so a caller can tell when a given message has left:
  // it has once written_total() reaches the appended_total() right after its Append.
  std::uint64_t appended_total() const { return appended_total_; }
  std::uint64_t written_total() const { return written_total_; }

 private:
  std::string data_;
  std::size_t offset_ = 0;  // data_[0, offset_) is already written
  std::uint64_t appended_total_ = 0;
  std::uint64_t written_total_ = 0;
};

}  // namespace mimic::robot
