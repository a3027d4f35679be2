#pragma once
// The robot link over TCP (docs/robot-protocol.md). One I/O thread owns the socket: it
// connects, says hello, writes commands and heartbeats, reads acks, nacks and state, and on any
// failure reconnects with exponential backoff.
//
// Send() and KeepAlive() are wait-free: commands go through one latest-value mailbox per kind
// (robot/latest_value.h), so the estimator never waits on a lock the I/O thread holds, nor on
// the network. The queue is bounded by construction (one move, one head, one stop at most):
// a newer command replaces an unsent one of its kind, and a stop cancels every unsent command
// older than itself. They must be called from one thread (the estimator's), as must Shutdown().
// Stats(), LatestState() and robot_hello() take a short lock: keep them off the real-time path.
//
// Safety (docs/robot.md):
// - every command is validated (finite, inside this client's limits and, once known, the
//   robot's) before it is queued, and again before it is written; an invalid one never leaves;
// - Shutdown() sends a stop and waits a bounded time for its ack;
// - when the estimator stops calling (estimator_timeout_s), the link sends a stop itself;
// - after a reconnect the latest move and head are sent again (the robot stops when its client
//   goes away), unless a stop came after them.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "robot/clock.h"
#include "robot/latest_value.h"
#include "robot/line_splitter.h"
#include "robot/link_options.h"
#include "robot/robot_link.h"
#include "robot/socket.h"

namespace mimic::robot {

class TcpRobotLink final : public RobotLink {
 public:
  // Starts the I/O thread, which connects on its own. `limits`: what this client may send
  // (PolicyCommandLimits). `client_name` goes into the hello. Throws core::Error when
  // options.address does not parse. `clock`: what every timeout, period and latency is measured
  // on (tests pass one they advance); the steady clock by default.
  TcpRobotLink(const LinkOptions& options, const CommandLimits& limits, std::string client_name,
               std::shared_ptr<const Clock> clock = std::make_shared<SteadyClock>());
  ~TcpRobotLink() override;  // Shutdown(), if not called yet
  TcpRobotLink(const TcpRobotLink&) = delete;
  TcpRobotLink& operator=(const TcpRobotLink&) = delete;

  SendResult Send(const RobotCommand& command, core::Timestamp_ns origin_ns) override;
  void KeepAlive() override;
  std::optional<RobotState> LatestState() const override;
  bool connected() const override { return connected_.load(); }
  LinkStats Stats() const override;
  bool Shutdown() override;

  // The robot's hello on the current (or last) connection.
  std::optional<RobotHello> robot_hello() const;

 private:
  struct Outgoing {
    RobotCommand command;
    core::Timestamp_ns queued_ns = 0;
    core::Timestamp_ns origin_ns = 0;  // 0: unknown (no latency sample)
    std::uint64_t order = 0;           // position among the estimator's Sends
    bool shutdown_stop = false;
  };
  // A message in the socket's send buffer (until its last byte is written), then awaiting its
  // answer.
  struct InFlight {
    std::int64_t seq = 0;
    std::uint64_t end_byte = 0;  // SendBuffer::appended_total() right after it
    bool is_command = false;     // false: a heartbeat
    Outgoing outgoing;
    core::Timestamp_ns written_ns = 0;
  };
  // The robot's announced limits, for Send() to check without a lock: a sequence lock whose
  // reader gives up (rather than waits) while the I/O thread is writing; the I/O thread checks
  // every command again before writing it, so giving up loses nothing.
  class SharedLimits {
   public:
    void Store(const CommandLimits& limits);
    bool TryLoad(CommandLimits* limits) const;  // false: none yet, or being written

   private:
    std::atomic<std::uint32_t> version_{0};  // odd while writing; 0 until the first Store
    std::atomic<double> max_target_abs_m_{0.0};
    std::atomic<double> max_speed_mps_{0.0};
    std::atomic<double> pan_min_rad_{0.0};
    std::atomic<double> pan_max_rad_{0.0};
    std::atomic<double> tilt_min_rad_{0.0};
    std::atomic<double> tilt_max_rad_{0.0};
  };
  enum class Phase { kIdle, kConnecting, kAwaitingHello, kReady };

  LatestValue<Outgoing>& MailboxFor(CommandKind kind);
  std::string Validate(const RobotCommand& command) const;

  // The I/O thread.
  void Run();
  void Step(core::Timestamp_ns now_ns);
  void TakeMailboxes();
  void QueueStop(const Outgoing& stop);
  void StartConnect(core::Timestamp_ns now_ns);
  void OnConnected(core::Timestamp_ns now_ns);
  void OnRobotHello(const RobotHello& hello, core::Timestamp_ns now_ns);
  void OnAnswer(std::int64_t seq, bool ack, const std::string& reason, core::Timestamp_ns now_ns);
  void HandleLine(const std::string& line, core::Timestamp_ns now_ns);
  void ReadSocket(core::Timestamp_ns now_ns);
  void WritePending(core::Timestamp_ns now_ns);
  void WriteCommand(const Outgoing& outgoing);
  void WriteHeartbeat();
  void FlushSocket(core::Timestamp_ns now_ns);
  void CheckEstimator(core::Timestamp_ns now_ns);
  void Fail(const std::string& why, core::Timestamp_ns now_ns);
  void FinishShutdownStop(bool acked);
  int PollTimeoutMs(core::Timestamp_ns now_ns) const;

  const std::shared_ptr<const Clock> clock_;
  const LinkOptions options_;
  const CommandLimits limits_;
  const std::string client_name_;
  RobotAddress address_;
  const core::Timestamp_ns connect_timeout_ns_;
  const core::Timestamp_ns reconnect_min_ns_;
  const core::Timestamp_ns reconnect_max_ns_;
  const core::Timestamp_ns heartbeat_period_ns_;
  const core::Timestamp_ns response_timeout_ns_;
  const core::Timestamp_ns shutdown_timeout_ns_;
  const core::Timestamp_ns estimator_timeout_ns_;

  // Written by the estimator's thread, read by the I/O thread; no locks.
  LatestValue<Outgoing> move_box_;
  LatestValue<Outgoing> head_box_;
  LatestValue<Outgoing> stop_box_;
  std::uint64_t next_order_ = 0;  // the estimator's thread only
  std::atomic<core::Timestamp_ns> last_alive_ns_;
  std::atomic<bool> shutdown_called_{false};
  std::atomic<std::int64_t> queued_{0};
  std::atomic<std::int64_t> rejected_{0};
  std::atomic<std::int64_t> replaced_{0};
  SharedLimits robot_limits_;
  std::atomic<bool> connected_{false};
  std::atomic<bool> thread_stop_{false};
  WakeEvent wake_;

  // Shutdown's wait for the answer to its stop.
  std::mutex shutdown_mutex_;
  std::condition_variable shutdown_cv_;
  bool shutdown_stop_done_ = false;  // answered, or cannot be any more
  bool shutdown_stop_acked_ = false;

  // Written by the I/O thread, read by Stats() and LatestState().
  mutable std::mutex stats_mutex_;
  LinkStats stats_;
  LatencyRecorder send_latency_;
  LatencyRecorder origin_latency_;
  LatencyRecorder ack_rtt_;
  std::optional<RobotState> state_;
  std::optional<RobotHello> robot_hello_;

  // The I/O thread's own.
  Phase phase_ = Phase::kIdle;
  UniqueFd socket_;
  LineSplitter lines_;
  SendBuffer send_;
  std::deque<InFlight> unwritten_;
  std::deque<InFlight> unanswered_;
  std::optional<Outgoing> pending_stop_;  // taken from the mailboxes, not yet written
  std::optional<Outgoing> pending_move_;
  std::optional<Outgoing> pending_head_;
  std::optional<Outgoing> desired_move_;  // the latest move and head, unless a stop followed
  std::optional<Outgoing> desired_head_;
  std::uint64_t cancelled_through_order_ = 0;  // Sends up to this order were cancelled by a stop
  std::uint64_t latest_order_ = 0;             // the newest Send taken from the mailboxes
  bool has_robot_limits_ = false;
  CommandLimits robot_limits_io_;
  std::int64_t next_seq_ = 1;
  core::Timestamp_ns phase_since_ns_ = 0;
  core::Timestamp_ns last_received_ns_ = 0;
  core::Timestamp_ns next_heartbeat_ns_ = 0;
  core::Timestamp_ns next_attempt_ns_ = 0;
  core::Timestamp_ns backoff_ns_;
  int failures_in_a_row_ = 0;
  bool estimator_stop_sent_ = false;

  std::thread thread_;  // last: starts once everything above is constructed
};

}  // namespace mimic::robot
