#include "robot/tcp_robot_link.h"

#include <glog/logging.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>

#include "core/error.h"
#include "core/number_format.h"

namespace mimic::robot {

namespace {

constexpr char kShutDown[] = "shut_down";
constexpr char kRobotLimitsPrefix[] = "robot limits: ";
constexpr int kReadChunkBytes = 4096;
// The loop wakes at least this often, to notice the estimator going silent.
constexpr int kMaxPollWaitMs = 50;
constexpr core::Timestamp_ns kNanosecondsPerMillisecond = 1000000;
// Answers still awaited beyond this many are forgotten (a robot that never answers is caught by
// response_timeout_s; this only bounds memory).
constexpr std::size_t kMaxUnanswered = 1024;
// Repeats of a failure streak, and of refused commands, are logged only every this many.
constexpr int kLogEveryNth = 10;

core::Timestamp_ns Ns(double s) { return core::SecondsToNanoseconds(s); }
std::string Seconds(core::Timestamp_ns ns) {
  return core::FormatExact(core::NanosecondsToSeconds(ns)) + " s";
}

}  // namespace

// ---- SharedLimits ------------------------------------------------------------------------------

void TcpRobotLink::SharedLimits::Store(const CommandLimits& l) {
  const std::uint32_t v = version_.load(std::memory_order_relaxed);
  version_.store(v + 1, std::memory_order_relaxed);  // odd: a write is in progress
  std::atomic_thread_fence(std::memory_order_release);
  max_target_abs_m_.store(l.max_target_abs_m, std::memory_order_relaxed);
  max_speed_mps_.store(l.max_speed_mps, std::memory_order_relaxed);
  pan_min_rad_.store(l.pan_min_rad, std::memory_order_relaxed);
  pan_max_rad_.store(l.pan_max_rad, std::memory_order_relaxed);
  tilt_min_rad_.store(l.tilt_min_rad, std::memory_order_relaxed);
  tilt_max_rad_.store(l.tilt_max_rad, std::memory_order_relaxed);
  version_.store(v + 2, std::memory_order_release);
}

bool TcpRobotLink::SharedLimits::TryLoad(CommandLimits* l) const {
  const std::uint32_t before = version_.load(std::memory_order_acquire);
  if (before == 0 || (before & 1u) != 0) return false;
  CommandLimits read;
  read.max_target_abs_m = max_target_abs_m_.load(std::memory_order_relaxed);
  read.max_speed_mps = max_speed_mps_.load(std::memory_order_relaxed);
  read.pan_min_rad = pan_min_rad_.load(std::memory_order_relaxed);
  read.pan_max_rad = pan_max_rad_.load(std::memory_order_relaxed);
  read.tilt_min_rad = tilt_min_rad_.load(std::memory_order_relaxed);
  read.tilt_max_rad = tilt_max_rad_.load(std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_acquire);
  if (version_.load(std::memory_order_relaxed) != before) return false;
  *l = read;
  return true;
}

// ---- Construction -----------------------------------------------------------------------------

TcpRobotLink::TcpRobotLink(const LinkOptions& options, const CommandLimits& limits,
                           std::string client_name, std::shared_ptr<const Clock> clock)
    : clock_(std::move(clock)),
      options_(options),
      limits_(limits),
      client_name_(std::move(client_name)),
      connect_timeout_ns_(Ns(options.connect_timeout_s)),
      reconnect_min_ns_(Ns(options.reconnect_min_s)),
      reconnect_max_ns_(Ns(options.reconnect_max_s)),
      heartbeat_period_ns_(Ns(options.heartbeat_period_s)),
      response_timeout_ns_(Ns(options.response_timeout_s)),
      shutdown_timeout_ns_(Ns(options.shutdown_timeout_s)),
      estimator_timeout_ns_(Ns(options.estimator_timeout_s)),
      last_alive_ns_(clock_->Now_ns()),
      lines_(kMaxLineBytes),
      backoff_ns_(reconnect_min_ns_) {
  std::string error;
  if (!ParseRobotAddress(options.address, &address_, &error))
    throw core::Error("robot link: " + error);
  thread_ = std::thread([this] { Run(); });
}

TcpRobotLink::~TcpRobotLink() { Shutdown(); }

// ---- The estimator's side (wait-free) ---------------------------------------------------------

LatestValue<TcpRobotLink::Outgoing>& TcpRobotLink::MailboxFor(CommandKind kind) {
  switch (kind) {
    case CommandKind::kMove: return move_box_;
    case CommandKind::kHead: return head_box_;
    case CommandKind::kStop: break;
  }
  return stop_box_;
}

std::string TcpRobotLink::Validate(const RobotCommand& command) const {
  std::string reason = ValidateCommand(command, limits_);
  CommandLimits robot;
  if (reason.empty() && robot_limits_.TryLoad(&robot)) {
    const std::string robot_reason = ValidateCommand(command, robot);
    if (!robot_reason.empty()) reason = kRobotLimitsPrefix + robot_reason;
  }
  return reason;
}

SendResult TcpRobotLink::Send(const RobotCommand& command, core::Timestamp_ns origin_ns) {
  const core::Timestamp_ns now_ns = clock_->Now_ns();
  last_alive_ns_.store(now_ns);
  SendResult result;
  result.reason = shutdown_called_.load() ? kShutDown : Validate(command);
  if (!result.reason.empty()) {
    rejected_.fetch_add(1);
    // Rare by construction (the policy clamps); logging costs a write, acceptable then.
    LOG_EVERY_N(ERROR, kLogEveryNth) << "robot link: refused a " << CommandKindName(command.kind)
                                     << " command: " << result.reason;
    return result;
  }
  const Outgoing outgoing{command, now_ns, origin_ns, ++next_order_, /*shutdown_stop=*/false};
  if (MailboxFor(command.kind).Write(outgoing)) replaced_.fetch_add(1);
  queued_.fetch_add(1);
  wake_.Notify();
  result.queued = true;
  return result;
}

void TcpRobotLink::KeepAlive() { last_alive_ns_.store(clock_->Now_ns()); }

std::optional<RobotState> TcpRobotLink::LatestState() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return state_;
}

std::optional<RobotHello> TcpRobotLink::robot_hello() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return robot_hello_;
}

LinkStats TcpRobotLink::Stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  LinkStats stats = stats_;
  stats.connected = connected_.load();
  stats.commands_queued = queued_.load();
  stats.commands_rejected = rejected_.load();
  stats.commands_replaced = replaced_.load();
  stats.send_latency = send_latency_.Summary();
  stats.origin_latency = origin_latency_.Summary();
  stats.ack_rtt = ack_rtt_.Summary();
  return stats;
}

bool TcpRobotLink::Shutdown() {
  if (shutdown_called_.exchange(true)) {
    std::lock_guard<std::mutex> lock(shutdown_mutex_);
    return shutdown_stop_acked_;
  }
  // Without a connection there is nothing to send: the robot stops by itself when its client
  // goes away (docs/robot-protocol.md), and waiting would only delay the caller's exit.
  const bool was_connected = connected_.load();
  if (was_connected) {
    const core::Timestamp_ns now_ns = clock_->Now_ns();
    stop_box_.Write(
        Outgoing{RobotCommand::Stop(), now_ns, 0, ++next_order_, /*shutdown_stop=*/true});
    queued_.fetch_add(1);
    wake_.Notify();
    std::unique_lock<std::mutex> lock(shutdown_mutex_);
    shutdown_cv_.wait_for(lock, std::chrono::nanoseconds(shutdown_timeout_ns_),
                          [this] { return shutdown_stop_done_; });
  }
  bool acked = false;
  {
    std::lock_guard<std::mutex> lock(shutdown_mutex_);
    acked = shutdown_stop_acked_;
  }
  thread_stop_.store(true);
  wake_.Notify();
  if (thread_.joinable()) thread_.join();
  if (was_connected) {
    LOG(INFO) << "robot link: shut down, stop " << (acked ? "acknowledged" : "NOT acknowledged");
  } else {
    LOG(INFO) << "robot link: shut down while disconnected (the robot stops on disconnection)";
  }
  return acked;
}

// ---- The I/O thread ---------------------------------------------------------------------------

void TcpRobotLink::Run() {
  while (!thread_stop_.load()) {
    Step(clock_->Now_ns());
    pollfd fds[2] = {{wake_.fd(), POLLIN, 0}, {-1, 0, 0}};
    nfds_t count = 1;
    if (socket_.valid()) {
      fds[1].fd = socket_.get();
      fds[1].events = phase_ == Phase::kConnecting
                          ? POLLOUT
                          : static_cast<short>(POLLIN | (send_.pending() > 0 ? POLLOUT : 0));
      count = 2;
    }
    const int ready = ::poll(fds, count, PollTimeoutMs(clock_->Now_ns()));
    const core::Timestamp_ns now_ns = clock_->Now_ns();
    if (ready < 0) {
      PLOG_IF(ERROR, errno != EINTR) << "robot link: poll";
      continue;
    }
    if (fds[0].revents & POLLIN) wake_.Drain();
    if (count < 2 || fds[1].revents == 0) continue;
    if (phase_ == Phase::kConnecting) {
      const std::string error = ConnectResult(socket_.get());
      if (error.empty()) {
        OnConnected(now_ns);
      } else {
        Fail("connect to " + FormatRobotAddress(address_) + ": " + error, now_ns);
      }
      continue;
    }
    if (fds[1].revents & (POLLIN | POLLHUP | POLLERR)) ReadSocket(now_ns);
    if (socket_.valid() && (fds[1].revents & POLLOUT)) FlushSocket(now_ns);
  }
  // A last attempt at what is pending (the shutdown stop, when its wait timed out).
  if (socket_.valid() && phase_ == Phase::kReady) {
    const core::Timestamp_ns now_ns = clock_->Now_ns();
    TakeMailboxes();
    WritePending(now_ns);
  }
  socket_.Reset();
  connected_.store(false);
}

void TcpRobotLink::Step(core::Timestamp_ns now_ns) {
  TakeMailboxes();
  CheckEstimator(now_ns);
  switch (phase_) {
    case Phase::kIdle:
      if (now_ns >= next_attempt_ns_) StartConnect(now_ns);
      break;
    case Phase::kConnecting:
      if (now_ns - phase_since_ns_ > connect_timeout_ns_) {
        Fail("connect to " + FormatRobotAddress(address_) + " timed out", now_ns);
      }
      break;
    case Phase::kAwaitingHello:
      if (now_ns - phase_since_ns_ > response_timeout_ns_) Fail("no hello from the robot", now_ns);
      break;
    case Phase::kReady:
      if (now_ns - last_received_ns_ > response_timeout_ns_) {
        Fail("nothing from the robot for " + Seconds(now_ns - last_received_ns_), now_ns);
        break;
      }
      WritePending(now_ns);
      if (phase_ != Phase::kReady) break;  // the write failed the connection
      if (now_ns >= next_heartbeat_ns_) {
        WriteHeartbeat();
        next_heartbeat_ns_ = now_ns + heartbeat_period_ns_;
        FlushSocket(now_ns);
      }
      break;
  }
}

void TcpRobotLink::QueueStop(const Outgoing& stop) {
  // A stop cancels everything older than itself that has not left yet, and forgets the targets
  // that would be sent again after a reconnect.
  std::int64_t cancelled = pending_stop_ ? 1 : 0;
  cancelled_through_order_ = std::max(cancelled_through_order_, stop.order);
  for (std::optional<Outgoing>* pending : {&pending_move_, &pending_head_}) {
    if (*pending && (*pending)->order <= cancelled_through_order_) {
      pending->reset();
      ++cancelled;
    }
  }
  for (std::optional<Outgoing>* desired : {&desired_move_, &desired_head_}) {
    if (*desired && (*desired)->order <= cancelled_through_order_) desired->reset();
  }
  if (cancelled > 0) replaced_.fetch_add(cancelled);
  pending_stop_ = stop;
}

void TcpRobotLink::TakeMailboxes() {
  Outgoing o;
  // The stop first: a move or head older than it must not be taken as pending.
  if (stop_box_.Read(&o)) {
    latest_order_ = std::max(latest_order_, o.order);
    QueueStop(o);
  }
  for (CommandKind kind : {CommandKind::kMove, CommandKind::kHead}) {
    if (!MailboxFor(kind).Read(&o)) continue;
    latest_order_ = std::max(latest_order_, o.order);
    if (o.order <= cancelled_through_order_) {
      replaced_.fetch_add(1);  // a stop sent after it has already overtaken it
      continue;
    }
    std::optional<Outgoing>& pending = kind == CommandKind::kMove ? pending_move_ : pending_head_;
    if (pending) replaced_.fetch_add(1);
    pending = o;
    (kind == CommandKind::kMove ? desired_move_ : desired_head_) = o;
  }
}

int TcpRobotLink::PollTimeoutMs(core::Timestamp_ns now_ns) const {
  core::Timestamp_ns deadline_ns = now_ns + kMaxPollWaitMs * kNanosecondsPerMillisecond;
  switch (phase_) {
    case Phase::kIdle: deadline_ns = std::min(deadline_ns, next_attempt_ns_); break;
    case Phase::kConnecting:
      deadline_ns = std::min(deadline_ns, phase_since_ns_ + connect_timeout_ns_);
      break;
    case Phase::kAwaitingHello:
      deadline_ns = std::min(deadline_ns, phase_since_ns_ + response_timeout_ns_);
      break;
    case Phase::kReady: deadline_ns = std::min(deadline_ns, next_heartbeat_ns_); break;
  }
  const core::Timestamp_ns wait_ns = std::max<core::Timestamp_ns>(deadline_ns - now_ns, 0);
  // Round up, so the loop does not spin through the last partial millisecond.
  return static_cast<int>((wait_ns + kNanosecondsPerMillisecond - 1) / kNanosecondsPerMillisecond);
}

void TcpRobotLink::StartConnect(core::Timestamp_ns now_ns) {
  bool in_progress = false;
  std::string error;
  socket_ = ConnectNonBlocking(address_, &in_progress, &error);
  if (!socket_.valid()) {
    Fail(error, now_ns);
    return;
  }
  if (in_progress) {
    phase_ = Phase::kConnecting;
    phase_since_ns_ = now_ns;
    return;
  }
  OnConnected(now_ns);
}

void TcpRobotLink::OnConnected(core::Timestamp_ns now_ns) {
  phase_ = Phase::kAwaitingHello;
  phase_since_ns_ = now_ns;
  last_received_ns_ = now_ns;
  send_.Append(EncodeClientHello(ClientHello{client_name_}));
  FlushSocket(now_ns);
}

void TcpRobotLink::OnRobotHello(const RobotHello& hello, core::Timestamp_ns now_ns) {
  const std::string exceeding = LimitsExceeding(limits_, hello.limits);
  if (!exceeding.empty()) {
    LOG(ERROR) << "robot link: the robot '" << hello.robot << "' accepts less than this client's "
               << "config (" << exceeding
               << "); commands beyond the robot's limits will be refused";
  }
  if (options_.heartbeat_period_s >= hello.heartbeat_timeout_s) {
    LOG(ERROR) << "robot link: heartbeat_period_s " << options_.heartbeat_period_s
               << " is not below the robot's heartbeat timeout " << hello.heartbeat_timeout_s
               << " s; the robot will keep stopping";
  }
  has_robot_limits_ = true;
  robot_limits_io_ = hello.limits;
  robot_limits_.Store(hello.limits);
  phase_ = Phase::kReady;
  backoff_ns_ = reconnect_min_ns_;
  failures_in_a_row_ = 0;
  next_heartbeat_ns_ = now_ns;
  // The robot stopped when the previous connection ended: give it the latest targets again.
  std::int64_t resent = 0;
  for (CommandKind kind : {CommandKind::kMove, CommandKind::kHead}) {
    std::optional<Outgoing>& pending = kind == CommandKind::kMove ? pending_move_ : pending_head_;
    const std::optional<Outgoing>& desired =
        kind == CommandKind::kMove ? desired_move_ : desired_head_;
    if (pending || !desired) continue;
    pending = *desired;
    pending->queued_ns = now_ns;
    pending->origin_ns = 0;  // its origin was before the outage: not a latency sample
    ++resent;
  }
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    robot_hello_ = hello;
    ++stats_.connections;
    stats_.commands_resent += resent;
  }
  connected_.store(true);
  LOG(INFO) << "robot link: connected to '" << hello.robot << "' at "
            << FormatRobotAddress(address_);
}

void TcpRobotLink::WritePending(core::Timestamp_ns now_ns) {
  // The stop first: whatever is still pending beside it is newer than it.
  bool wrote = false;
  for (std::optional<Outgoing>* pending : {&pending_stop_, &pending_move_, &pending_head_}) {
    if (!*pending) continue;
    WriteCommand(**pending);
    pending->reset();
    wrote = true;
  }
  if (wrote) FlushSocket(now_ns);
}

void TcpRobotLink::WriteCommand(const Outgoing& o) {
  // Checked again here: the robot's limits may have arrived after Send() checked.
  if (has_robot_limits_) {
    const std::string reason = ValidateCommand(o.command, robot_limits_io_);
    if (!reason.empty()) {
      rejected_.fetch_add(1);
      LOG_EVERY_N(ERROR, kLogEveryNth)
          << "robot link: not sending a " << CommandKindName(o.command.kind)
          << " beyond the robot's limits: " << reason;
      return;
    }
  }
  InFlight f;
  f.seq = next_seq_++;
  f.is_command = true;
  f.outgoing = o;
  std::string line;
  if (!EncodeCommand(f.seq, o.command, &line)) {
    // Send() validated it; reaching this is a bug, and the command must not leave anyway.
    LOG(DFATAL) << "robot link: a non-finite " << CommandKindName(o.command.kind)
                << " reached the socket";
    return;
  }
  send_.Append(line);
  f.end_byte = send_.appended_total();
  unwritten_.push_back(f);
}

void TcpRobotLink::WriteHeartbeat() {
  InFlight f;
  f.seq = next_seq_++;
  send_.Append(EncodeHeartbeat(f.seq));
  f.end_byte = send_.appended_total();
  unwritten_.push_back(f);
}

void TcpRobotLink::FlushSocket(core::Timestamp_ns now_ns) {
  std::string error;
  if (!send_.Flush(socket_.get(), &error)) {
    Fail(error, now_ns);
    return;
  }
  const core::Timestamp_ns written_ns = clock_->Now_ns();
  while (!unwritten_.empty() && unwritten_.front().end_byte <= send_.written_total()) {
    InFlight f = unwritten_.front();
    unwritten_.pop_front();
    f.written_ns = written_ns;
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      if (f.is_command) {
        ++stats_.commands_written;
        send_latency_.Add(written_ns - f.outgoing.queued_ns);
        if (f.outgoing.origin_ns > 0) origin_latency_.Add(written_ns - f.outgoing.origin_ns);
      } else {
        ++stats_.heartbeats_written;
      }
    }
    unanswered_.push_back(f);
    if (unanswered_.size() > kMaxUnanswered) unanswered_.pop_front();
  }
  if (send_.pending() > static_cast<std::size_t>(options_.max_write_buffer_bytes)) {
    Fail("the robot is not reading (" + std::to_string(send_.pending()) + " bytes queued)", now_ns);
  }
}

void TcpRobotLink::ReadSocket(core::Timestamp_ns now_ns) {
  char buffer[kReadChunkBytes];
  while (socket_.valid()) {
    const ssize_t n = ::recv(socket_.get(), buffer, sizeof(buffer), MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) Fail("recv: " + ErrnoText(errno), now_ns);
      return;
    }
    if (n == 0) {
      Fail("the robot closed the connection", now_ns);
      return;
    }
    lines_.Append(std::string_view(buffer, static_cast<std::size_t>(n)));
    std::string line;
    while (socket_.valid()) {
      const LineSplitter::Result result = lines_.Next(&line);
      if (result == LineSplitter::Result::kNone) break;
      if (result == LineSplitter::Result::kTooLong) {
        Fail("the robot sent a line longer than " + std::to_string(kMaxLineBytes) + " bytes",
             now_ns);
        return;
      }
      HandleLine(line, now_ns);
    }
  }
}

void TcpRobotLink::HandleLine(const std::string& line, core::Timestamp_ns now_ns) {
  RobotMessage m;
  std::string error;
  if (!DecodeRobotMessage(line, &m, &error)) {
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.malformed;
    }
    LOG_EVERY_N(WARNING, kLogEveryNth)
        << "robot link: cannot read a message from the robot (" << error << "): " << line;
    return;
  }
  last_received_ns_ = now_ns;
  if (phase_ == Phase::kAwaitingHello) {
    if (m.type == MessageType::kHello) {
      OnRobotHello(m.hello, now_ns);
    } else if (m.type == MessageType::kNack) {
      Fail("the robot refused the hello: " + m.reason, now_ns);
    } else {
      Fail("expected the robot's hello, got '" + MessageTypeName(m.type) + "'", now_ns);
    }
    return;
  }
  switch (m.type) {
    case MessageType::kAck: OnAnswer(m.seq, /*ack=*/true, "", now_ns); break;
    case MessageType::kNack: OnAnswer(m.seq, /*ack=*/false, m.reason, now_ns); break;
    case MessageType::kState: {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      state_ = RobotState{m.state, now_ns};
      ++stats_.states;
      break;
    }
    default: {
      LOG_EVERY_N(WARNING, kLogEveryNth)
          << "robot link: unexpected '" << MessageTypeName(m.type) << "' from the robot";
    }
  }
}

void TcpRobotLink::OnAnswer(std::int64_t seq, bool ack, const std::string& reason,
                            core::Timestamp_ns now_ns) {
  // Answers come in order (TCP, one robot thread); anything before `seq` went unanswered.
  while (!unanswered_.empty() && unanswered_.front().seq < seq) unanswered_.pop_front();
  std::optional<InFlight> answered;
  if (!unanswered_.empty() && unanswered_.front().seq == seq) {
    answered = unanswered_.front();
    unanswered_.pop_front();
  }
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    if (answered) ack_rtt_.Add(now_ns - answered->written_ns);
    if (ack) {
      ++stats_.acks;
    } else {
      ++stats_.nacks;
      stats_.last_nack_reason = reason;
    }
  }
  if (answered && answered->outgoing.shutdown_stop) FinishShutdownStop(ack);
  if (!ack) {
    const std::string what = !answered ? "a message"
                             : answered->is_command
                                 ? CommandKindName(answered->outgoing.command.kind)
                                 : "heartbeat";
    LOG_EVERY_N(WARNING, kLogEveryNth)
        << "robot link: the robot refused " << what << " seq " << seq << ": " << reason;
  }
}

void TcpRobotLink::FinishShutdownStop(bool acked) {
  std::lock_guard<std::mutex> lock(shutdown_mutex_);
  if (shutdown_stop_done_) return;  // the first outcome is the one that counts
  shutdown_stop_done_ = true;
  shutdown_stop_acked_ = acked;
  shutdown_cv_.notify_all();
}

void TcpRobotLink::CheckEstimator(core::Timestamp_ns now_ns) {
  const core::Timestamp_ns silent_ns = now_ns - last_alive_ns_.load();
  if (silent_ns <= estimator_timeout_ns_) {
    estimator_stop_sent_ = false;
    return;
  }
  if (estimator_stop_sent_) return;
  estimator_stop_sent_ = true;
  // Only when the robot may be moving on our behalf; a robot never told to move needs no stop.
  const bool motion = desired_move_ || desired_head_ || pending_move_ || pending_head_;
  if (shutdown_called_.load() || !motion) return;
  QueueStop(Outgoing{RobotCommand::Stop(), now_ns, 0, latest_order_, /*shutdown_stop=*/false});
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.estimator_stops;
  }
  LOG(WARNING) << "robot link: the estimator has been silent for " << Seconds(silent_ns)
               << "; stopping the robot";
}

void TcpRobotLink::Fail(const std::string& why, core::Timestamp_ns now_ns) {
  const bool was_ready = phase_ == Phase::kReady;
  ++failures_in_a_row_;
  if (was_ready || failures_in_a_row_ % kLogEveryNth == 1) {
    LOG(WARNING) << "robot link: " << why << "; retrying in " << Seconds(backoff_ns_)
                 << (failures_in_a_row_ > 1
                         ? " (failure " + std::to_string(failures_in_a_row_) + " in a row)"
                         : "");
  }
  // Commands written but not yet out are lost with the connection; the robot stops when its
  // client goes away, and the latest targets are sent again after the next hello.
  socket_.Reset();
  send_.Clear();
  lines_.Clear();
  unwritten_.clear();
  unanswered_.clear();
  phase_ = Phase::kIdle;
  next_attempt_ns_ = now_ns + backoff_ns_;
  backoff_ns_ = std::min(2 * backoff_ns_, reconnect_max_ns_);
  connected_.store(false);
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.connect_failures;
  }
  // A shutdown waiting for its stop's answer will not get one on this connection.
  if (shutdown_called_.load()) FinishShutdownStop(/*acked=*/false);
}

}  // namespace mimic::robot
