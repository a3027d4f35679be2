#include "tools/robot_sim/robot_server.h"

#include <glog/logging.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>

#include "core/error.h"
#include "core/number_format.h"
#include "robot/protocol.h"

namespace mimic::tools::robot_sim {

namespace {

using core::Timestamp_ns;

constexpr int kReadChunkBytes = 4096;
// After a stall (a stopped process, a loaded machine) the simulation catches up at most this
// many steps at once, then skips ahead: the robot must not teleport through a long backlog.
constexpr int kMaxCatchUpSteps = 100;
constexpr Timestamp_ns kNanosecondsPerMillisecond = 1000000;
// Repeated nacks are logged only every this many (a broken client can send thousands).
constexpr int kLogEveryNthNack = 50;

}  // namespace

RobotServer::RobotServer(const RobotSimOptions& options, const robot::RobotAddress& listen,
                         std::unique_ptr<StateLog> state_log,
                         std::shared_ptr<const robot::Clock> clock)
    : clock_(std::move(clock)),
      options_(options),
      listen_address_(listen),
      step_ns_(core::SecondsToNanoseconds(options.step_s)),
      state_period_ns_(core::SecondsToNanoseconds(options.state_period_s)),
      heartbeat_timeout_ns_(core::SecondsToNanoseconds(options.heartbeat_timeout_s)),
      model_(options.model),
      state_log_(std::move(state_log)) {}

RobotServer::~RobotServer() { Stop(); }

void RobotServer::Start() {
  CHECK(!thread_.joinable()) << "RobotServer::Start called twice";
  std::string error;
  listen_fd_ = robot::ListenTcp(listen_address_, &error);
  if (!listen_fd_.valid()) throw core::Error("mimic_robot_sim: cannot listen: " + error);
  port_ = robot::LocalPort(listen_fd_.get());
  const Timestamp_ns now_ns = clock_->Now_ns();
  next_step_ns_ = now_ns + step_ns_;
  next_state_ns_ = now_ns;
  thread_ = std::thread([this] { Run(); });
}

void RobotServer::Stop() {
  if (!thread_.joinable()) return;
  stop_.store(true);
  wake_.Notify();
  thread_.join();
}

robot::RobotModelState RobotServer::ModelState() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return model_.state();
}

ServerStats RobotServer::Stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void RobotServer::Run() {
  LOG(INFO) << "mimic_robot_sim: listening on " << listen_address_.host << ":" << port_;
  while (!stop_.load()) {
    const Timestamp_ns now_ns = clock_->Now_ns();
    Simulate(now_ns);
    CheckWatchdog(now_ns);
    if (now_ns >= next_state_ns_) {
      PublishState(now_ns);
      next_state_ns_ += state_period_ns_;
      if (next_state_ns_ <= now_ns) next_state_ns_ = now_ns + state_period_ns_;
    }
    if (client_) Flush();

    pollfd fds[3] = {{wake_.fd(), POLLIN, 0}, {listen_fd_.get(), POLLIN, 0}, {-1, 0, 0}};
    nfds_t count = 2;
    if (client_) {
      fds[2].fd = client_->fd.get();
      fds[2].events = static_cast<short>(POLLIN | (client_->out.pending() > 0 ? POLLOUT : 0));
      count = 3;
    }
    const Timestamp_ns deadline_ns = std::min(next_step_ns_, next_state_ns_);
    const Timestamp_ns wait_ns = std::max<Timestamp_ns>(deadline_ns - clock_->Now_ns(), 0);
    const int timeout_ms =
        static_cast<int>((wait_ns + kNanosecondsPerMillisecond - 1) / kNanosecondsPerMillisecond);
    const int ready = ::poll(fds, count, timeout_ms);
    if (ready < 0) {
      PLOG_IF(ERROR, errno != EINTR) << "mimic_robot_sim: poll";
      continue;
    }
    const Timestamp_ns woke_ns = clock_->Now_ns();
    if (fds[0].revents & POLLIN) wake_.Drain();
    if (fds[1].revents & POLLIN) Accept(woke_ns);
    // The client may have been replaced by Accept: only read the one polled.
    if (count == 3 && client_ && client_->fd.get() == fds[2].fd) {
      if (fds[2].revents & (POLLIN | POLLHUP | POLLERR)) Read(woke_ns);
      if (client_ && (fds[2].revents & POLLOUT)) Flush();
    }
  }
  StopRobot();
  if (client_) {
    Flush();
    client_.reset();
  }
  listen_fd_.Reset();
  LOG(INFO) << "mimic_robot_sim: stopped";
}

void RobotServer::Simulate(Timestamp_ns now_ns) {
  int steps = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    while (next_step_ns_ <= now_ns && steps < kMaxCatchUpSteps) {
      model_.Step(options_.step_s);
      next_step_ns_ += step_ns_;
      ++steps;
    }
  }
  if (next_step_ns_ <= now_ns) {
    LOG(WARNING) << "mimic_robot_sim: the simulation fell behind by "
                 << core::FormatExact(core::NanosecondsToSeconds(now_ns - next_step_ns_))
                 << " s; skipping ahead";
    next_step_ns_ = now_ns + step_ns_;
  }
}

void RobotServer::StopRobot() {
  std::lock_guard<std::mutex> lock(mutex_);
  model_.Stop();
}

void RobotServer::Accept(Timestamp_ns now_ns) {
  while (true) {
    std::string peer;
    std::string error;
    robot::UniqueFd fd = robot::AcceptStream(listen_fd_.get(), &peer, &error);
    if (!fd.valid()) {
      if (!error.empty()) LOG(WARNING) << "mimic_robot_sim: " << error;
      return;
    }
    if (client_) DropClient("replaced by a new connection from " + peer, /*stop_robot=*/true);
    client_.emplace();
    client_->fd = std::move(fd);
    client_->peer = peer;
    client_->last_valid_ns = now_ns;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.connections;
    }
    LOG(INFO) << "mimic_robot_sim: client connected from " << peer;
  }
}

void RobotServer::DropClient(const std::string& why, bool stop_robot) {
  LOG(INFO) << "mimic_robot_sim: client " << client_->peer << " " << why
            << (stop_robot ? "; stopping the robot" : "");
  client_.reset();
  if (!stop_robot) return;
  std::lock_guard<std::mutex> lock(mutex_);
  model_.Stop();
  ++stats_.disconnect_stops;
}

// At most max_read_bytes_per_tick per loop: a client that sends faster than the server parses
// must not keep it here, away from its simulation steps, state messages and watchdog (a garbage
// flood used to hold it 6.4 s, issue 23). What is left stays in the socket for the next loop.
void RobotServer::Read(Timestamp_ns now_ns) {
  char buffer[kReadChunkBytes];
  std::size_t budget = static_cast<std::size_t>(options_.max_read_bytes_per_tick);
  while (client_ && budget > 0) {
    const ssize_t n =
        ::recv(client_->fd.get(), buffer, std::min(sizeof(buffer), budget), MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        DropClient("failed: " + robot::ErrnoText(errno), /*stop_robot=*/true);
      }
      return;
    }
    if (n == 0) {
      DropClient("closed the connection", /*stop_robot=*/true);
      return;
    }
    budget -= static_cast<std::size_t>(n);
    client_->lines.Append(std::string_view(buffer, static_cast<std::size_t>(n)));
    std::string line;
    while (client_) {
      const robot::LineSplitter::Result result = client_->lines.Next(&line);
      if (result == robot::LineSplitter::Result::kNone) break;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.lines;
      }
      if (result == robot::LineSplitter::Result::kTooLong) {
        Nack(robot::kUnknownSeq, std::string(robot::kReasonLineTooLong) + ": more than " +
                                     std::to_string(robot::kMaxLineBytes) + " bytes");
      } else {
        HandleLine(line, now_ns);
      }
      if (client_ && !BoundSendBuffer()) return;
    }
  }
}

void RobotServer::HandleLine(const std::string& line, Timestamp_ns now_ns) {
  robot::ClientMessage m;
  std::string reason;
  if (!robot::DecodeClientMessage(line, &m, &reason)) {
    Nack(m.seq, reason);
    // A client of another protocol or version understands nothing that follows.
    if (reason.rfind(robot::kReasonUnsupportedProtocol, 0) == 0) client_->close_after_flush = true;
    return;
  }
  if (m.type == robot::MessageType::kHello) {
    robot::RobotHello hello;
    hello.robot = options_.robot_name;
    hello.limits = model_.limits();  // fixed at construction: no lock needed
    hello.heartbeat_timeout_s = options_.heartbeat_timeout_s;
    hello.state_period_s = options_.state_period_s;
    std::string answer;
    CHECK(robot::EncodeRobotHello(hello, &answer)) << "the configured limits are finite";
    Answer(answer);
    if (!client_->hello_done) LOG(INFO) << "mimic_robot_sim: hello from '" << m.hello.client << "'";
    client_->hello_done = true;
  } else {
    if (!client_->hello_done) {
      Nack(m.seq, std::string(robot::kReasonHelloRequired) + ": send a hello first");
      return;
    }
    if (m.type != robot::MessageType::kHeartbeat) {
      const std::string invalid = robot::ValidateCommand(m.command, model_.limits());
      if (!invalid.empty()) {
        Nack(m.seq, invalid);
        return;
      }
      Execute(m.command);
    }
    Answer(robot::EncodeAck(m.seq));
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.acks;
  }
  client_->last_valid_ns = now_ns;
  if (client_->watchdog_stopped) {
    LOG(INFO) << "mimic_robot_sim: client " << client_->peer << " is talking again";
    client_->watchdog_stopped = false;
  }
}

void RobotServer::Execute(const robot::RobotCommand& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  switch (c.kind) {
    case robot::CommandKind::kMove:
      model_.MoveTo(Eigen::Vector2d(c.x_m, c.y_m), c.max_speed_mps);
      break;
    case robot::CommandKind::kHead: model_.SetHead(c.pan_rad, c.tilt_rad); break;
    case robot::CommandKind::kStop: model_.Stop(); break;
  }
}

void RobotServer::Answer(const std::string& line) {
  client_->out.Append(line);
  const auto pending = static_cast<std::int64_t>(client_->out.pending());
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.max_pending_bytes = std::max(stats_.max_pending_bytes, pending);
}

void RobotServer::Nack(std::int64_t seq, const std::string& reason) {
  Answer(robot::EncodeNack(seq, reason));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.nacks;
    stats_.last_nack_reason = reason;
  }
  LOG_EVERY_N(WARNING, kLogEveryNthNack) << "mimic_robot_sim: nack seq " << seq << ": " << reason;
}

void RobotServer::Flush() {
  std::string error;
  if (!client_->out.Flush(client_->fd.get(), &error)) {
    DropClient("failed: " + error, /*stop_robot=*/true);
    return;
  }
  if (client_->out.pending() > static_cast<std::size_t>(options_.max_send_buffer_bytes)) {
    DropClient("is not reading", /*stop_robot=*/true);
    return;
  }
  if (client_->close_after_flush && client_->out.pending() == 0) {
    DropClient("spoke an unsupported protocol", /*stop_robot=*/true);
  }
}

bool RobotServer::BoundSendBuffer() {
  if (client_->out.pending() > static_cast<std::size_t>(options_.max_send_buffer_bytes)) Flush();
  return client_.has_value();
}

void RobotServer::CheckWatchdog(Timestamp_ns now_ns) {
  if (!client_ || !client_->hello_done || client_->watchdog_stopped) return;
  const Timestamp_ns silent_ns = now_ns - client_->last_valid_ns;
  if (silent_ns <= heartbeat_timeout_ns_) return;
  client_->watchdog_stopped = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    model_.Stop();
    ++stats_.heartbeat_stops;
  }
  LOG(WARNING) << "mimic_robot_sim: nothing valid from " << client_->peer << " for "
               << core::FormatExact(core::NanosecondsToSeconds(silent_ns))
               << " s; stopping the robot";
}

void RobotServer::PublishState(Timestamp_ns now_ns) {
  const robot::RobotModelState s = ModelState();
  const bool client = client_ && client_->hello_done;
  if (state_log_) state_log_->Append(now_ns, s, client);
  if (!client) return;
  robot::RobotStateMessage m;
  m.t_ns = now_ns;
  m.x_m = s.p_WE_m.x();
  m.y_m = s.p_WE_m.y();
  m.yaw_rad = s.yaw_rad;
  m.v_mps = s.v_mps;
  m.omega_radps = s.omega_radps;
  m.pan_rad = s.pan_rad;
  m.tilt_rad = s.tilt_rad;
  m.moving = s.moving();
  m.mode = robot::BaseModeName(s.mode);
  std::string line;
  if (!robot::EncodeState(m, &line)) {
    LOG_FIRST_N(ERROR, 1) << "mimic_robot_sim: the simulated state is not finite";
    return;
  }
  Answer(line);
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.states_sent;
}

}  // namespace mimic::tools::robot_sim
