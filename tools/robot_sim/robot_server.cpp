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

const char* StopCauseName(StopCause cause) {
  switch (cause) {
    case StopCause::kCommand: return "command";
    case StopCause::kHeartbeat: return "heartbeat";
    case StopCause::kDisconnect: return "disconnect";
    case StopCause::kShutdown: return "shutdown";
  }
  return "unknown";
}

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

void RobotServer::CorrectPose(const Eigen::Vector2d& p_WE_m, double yaw_rad) {
  std::lock_guard<std::mutex> lock(mutex_);
  model_.SetPose(p_WE_m, yaw_rad);
}

ServerStats RobotServer::Stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void RobotServer::Run() {
  LOG(INFO) << "mimic_robot_sim: listening on " << listen_address_.host << ":" << port_;
  std::vector<pollfd> fds;
  std::vector<Connection*> polled;  // polled[i] owns fds[i + 2]
  while (!stop_.load()) {
    const Timestamp_ns now_ns = clock_->Now_ns();
    Simulate(now_ns);
    CheckWatchdog(now_ns);
    ClosePendingWithoutHello(now_ns);
    if (now_ns >= next_state_ns_) {
      PublishState(now_ns);
      next_state_ns_ += state_period_ns_;
      if (next_state_ns_ <= now_ns) next_state_ns_ = now_ns + state_period_ns_;
    }
    if (client_) Flush(*client_);
    // Flush may close a pending connection (and erase it): iterate over a copy.
    for (Connection* p : PendingConnections()) Flush(*p);
    FreeClosed();

    fds.assign({{wake_.fd(), POLLIN, 0}, {listen_fd_.get(), POLLIN, 0}});
    polled.clear();
    const auto watch = [&](Connection& c) {
      fds.push_back({c.fd.get(),
                     static_cast<short>(POLLIN | (c.out.pending() > 0 ? POLLOUT : 0)), 0});
      polled.push_back(&c);
    };
    if (client_) watch(*client_);
    for (Connection* p : PendingConnections()) watch(*p);
    const Timestamp_ns deadline_ns = std::min(next_step_ns_, next_state_ns_);
    const Timestamp_ns wait_ns = std::max<Timestamp_ns>(deadline_ns - clock_->Now_ns(), 0);
    const int timeout_ms =
        static_cast<int>((wait_ns + kNanosecondsPerMillisecond - 1) / kNanosecondsPerMillisecond);
    const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
    if (ready < 0) {
      PLOG_IF(ERROR, errno != EINTR) << "mimic_robot_sim: poll";
      continue;
    }
    const Timestamp_ns woke_ns = clock_->Now_ns();
    if (fds[0].revents & POLLIN) wake_.Drain();
    if (fds[1].revents & POLLIN) Accept(woke_ns);
    // A connection closed while serving an earlier one (replaced, evicted) stays allocated
    // until FreeClosed, so `polled` holds no dangling pointer; it is skipped.
    for (std::size_t i = 0; i < polled.size(); ++i) {
      Connection& c = *polled[i];
      const short revents = fds[i + 2].revents;
      if (!c.closed && (revents & (POLLIN | POLLHUP | POLLERR))) Read(c, woke_ns);
      if (!c.closed && (revents & POLLOUT)) Flush(c);
    }
    FreeClosed();
  }
  StopRobot(StopCause::kShutdown);
  if (client_) {
    Flush(*client_);
    client_.reset();
  }
  pending_.clear();
  retired_.clear();
  listen_fd_.Reset();
  LOG(INFO) << "mimic_robot_sim: stopped";
}

void RobotServer::Simulate(Timestamp_ns now_ns) {
  int steps = 0;
  robot::RobotModelState stepped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    while (next_step_ns_ <= now_ns && steps < kMaxCatchUpSteps) {
      model_.Step(options_.step_s);
      next_step_ns_ += step_ns_;
      ++steps;
    }
    stepped = model_.state();
  }
  if (steps > 0 && observer_) observer_->OnStep(stepped, now_ns);
  if (next_step_ns_ <= now_ns) {
    LOG(WARNING) << "mimic_robot_sim: the simulation fell behind by "
                 << core::FormatExact(core::NanosecondsToSeconds(now_ns - next_step_ns_))
                 << " s; skipping ahead";
    next_step_ns_ = now_ns + step_ns_;
  }
}

void RobotServer::StopRobot(StopCause cause, std::int64_t* counter) {
  robot::RobotModelState stopped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    model_.Stop();
    if (counter) ++*counter;
    stopped = model_.state();
  }
  if (observer_) observer_->OnStop(cause, stopped);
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
    if (static_cast<int>(pending_.size()) >= options_.max_pending_connections) {
      Drop(*pending_.front(), "closed: too many connections without a hello, " + peer + " is newer");
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.pending_evicted;
    }
    auto c = std::make_unique<Connection>();
    c->fd = std::move(fd);
    c->peer = peer;
    c->connected_ns = now_ns;
    c->last_valid_ns = now_ns;
    pending_.push_back(std::move(c));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.connections;
    }
    LOG(INFO) << "mimic_robot_sim: connection from " << peer << " (the client once it says hello)";
  }
}

void RobotServer::Drop(Connection& c, const std::string& why) {
  if (c.closed) return;
  c.closed = true;
  const bool is_client = client_.get() == &c;
  LOG(INFO) << "mimic_robot_sim: " << (is_client ? "client " : "connection ") << c.peer << " "
            << why << (is_client ? "; stopping the robot" : "");
  if (is_client) {
    retired_.push_back(std::move(client_));
    StopRobot(StopCause::kDisconnect, &stats_.disconnect_stops);
    return;
  }
  for (auto& p : pending_) {
    if (p.get() == &c) retired_.push_back(std::move(p));
  }
  pending_.erase(std::remove(pending_.begin(), pending_.end(), nullptr), pending_.end());
}

void RobotServer::Promote(Connection& c) {
  if (client_) Drop(*client_, "replaced by a new client from " + c.peer);
  for (auto& p : pending_) {
    if (p.get() == &c) client_ = std::move(p);
  }
  pending_.erase(std::remove(pending_.begin(), pending_.end(), nullptr), pending_.end());
  CHECK(client_.get() == &c) << "Promote: not a pending connection";
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.clients;
}

void RobotServer::FreeClosed() { retired_.clear(); }

std::vector<RobotServer::Connection*> RobotServer::PendingConnections() const {
  std::vector<Connection*> out;
  out.reserve(pending_.size());
  for (const auto& p : pending_) out.push_back(p.get());
  return out;
}

void RobotServer::ClosePendingWithoutHello(Timestamp_ns now_ns) {
  const Timestamp_ns timeout_ns = core::SecondsToNanoseconds(options_.hello_timeout_s);
  while (!pending_.empty() && now_ns - pending_.front()->connected_ns > timeout_ns) {
    Drop(*pending_.front(), "closed: no hello within " +
                                core::FormatExact(options_.hello_timeout_s) + " s");
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.hello_timeouts;
  }
}

// At most max_read_bytes_per_tick per connection per loop: a connection that sends faster than
// the server parses must not keep it here, away from its simulation steps, state messages and
// watchdog (a garbage flood used to hold it 6.4 s, issue 23). What is left stays in the socket
// for the next loop.
void RobotServer::Read(Connection& c, Timestamp_ns now_ns) {
  char buffer[kReadChunkBytes];
  std::size_t budget = static_cast<std::size_t>(options_.max_read_bytes_per_tick);
  while (!c.closed && budget > 0) {
    const ssize_t n = ::recv(c.fd.get(), buffer, std::min(sizeof(buffer), budget), MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) Drop(c, "failed: " + robot::ErrnoText(errno));
      return;
    }
    if (n == 0) {
      Drop(c, "closed the connection");
      return;
    }
    budget -= static_cast<std::size_t>(n);
    c.lines.Append(std::string_view(buffer, static_cast<std::size_t>(n)));
    std::string line;
    while (!c.closed) {
      const robot::LineSplitter::Result result = c.lines.Next(&line);
      if (result == robot::LineSplitter::Result::kNone) break;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.lines;
      }
      if (result == robot::LineSplitter::Result::kTooLong) {
        Nack(c, robot::kUnknownSeq, std::string(robot::kReasonLineTooLong) + ": more than " +
                                        std::to_string(robot::kMaxLineBytes) + " bytes");
      } else {
        HandleLine(c, line, now_ns);
      }
      if (!c.closed && !BoundSendBuffer(c)) return;
    }
  }
}

void RobotServer::HandleLine(Connection& c, const std::string& line, Timestamp_ns now_ns) {
  robot::ClientMessage m;
  std::string reason;
  if (!robot::DecodeClientMessage(line, &m, &reason)) {
    Nack(c, m.seq, reason);
    // A client of another protocol or version understands nothing that follows.
    if (reason.rfind(robot::kReasonUnsupportedProtocol, 0) == 0) c.close_after_flush = true;
    return;
  }
  if (m.type == robot::MessageType::kHello) {
    AnswerHello(c, m);
  } else {
    if (!c.hello_done) {
      Nack(c, m.seq, std::string(robot::kReasonHelloRequired) + ": send a hello first");
      return;
    }
    if (m.type != robot::MessageType::kHeartbeat) {
      const std::string invalid = robot::ValidateCommand(m.command, model_.limits());
      if (!invalid.empty()) {
        Nack(c, m.seq, invalid);
        return;
      }
      Execute(m.command);
    }
    Answer(c, robot::EncodeAck(m.seq));
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.acks;
  }
  c.last_valid_ns = now_ns;
  if (client_.get() == &c) last_valid_ns_ = now_ns;
  if (c.watchdog_stopped) {
    LOG(INFO) << "mimic_robot_sim: client " << c.peer << " is talking again";
    c.watchdog_stopped = false;
  }
}

void RobotServer::AnswerHello(Connection& c, const robot::ClientMessage& m) {
  robot::RobotHello hello;
  hello.robot = options_.robot_name;
  hello.limits = model_.limits();  // fixed at construction: no lock needed
  hello.heartbeat_timeout_s = options_.heartbeat_timeout_s;
  hello.state_period_s = options_.state_period_s;
  std::string answer;
  CHECK(robot::EncodeRobotHello(hello, &answer)) << "the configured limits are finite";
  Answer(c, answer);
  if (c.hello_done) return;
  LOG(INFO) << "mimic_robot_sim: hello from '" << m.hello.client << "' at " << c.peer;
  c.hello_done = true;
  Promote(c);
}

void RobotServer::Execute(const robot::RobotCommand& c) {
  if (c.kind == robot::CommandKind::kStop) {
    StopRobot(StopCause::kCommand);
    return;
  }
  robot::RobotModelState taken;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (c.kind == robot::CommandKind::kMove) {
      model_.MoveTo(Eigen::Vector2d(c.x_m, c.y_m), c.max_speed_mps);
    } else {
      model_.SetHead(c.pan_rad, c.tilt_rad);
    }
    taken = model_.state();
  }
  if (observer_) observer_->OnCommand(c, taken);
}

void RobotServer::Answer(Connection& c, const std::string& line) {
  c.out.Append(line);
  const auto pending = static_cast<std::int64_t>(c.out.pending());
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.max_pending_bytes = std::max(stats_.max_pending_bytes, pending);
}

void RobotServer::Nack(Connection& c, std::int64_t seq, const std::string& reason) {
  Answer(c, robot::EncodeNack(seq, reason));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.nacks;
    stats_.last_nack_reason = reason;
  }
  LOG_EVERY_N(WARNING, kLogEveryNthNack) << "mimic_robot_sim: nack seq " << seq << ": " << reason;
}

void RobotServer::Flush(Connection& c) {
  std::string error;
  if (!c.out.Flush(c.fd.get(), &error)) {
    Drop(c, "failed: " + error);
    return;
  }
  if (c.out.pending() > static_cast<std::size_t>(options_.max_send_buffer_bytes)) {
    Drop(c, "is not reading");
    return;
  }
  if (c.close_after_flush && c.out.pending() == 0) Drop(c, "spoke an unsupported protocol");
}

bool RobotServer::BoundSendBuffer(Connection& c) {
  if (c.out.pending() > static_cast<std::size_t>(options_.max_send_buffer_bytes)) Flush(c);
  return !c.closed;
}

void RobotServer::CheckWatchdog(Timestamp_ns now_ns) {
  if (!client_ || client_->watchdog_stopped) return;
  const Timestamp_ns silent_ns = now_ns - client_->last_valid_ns;
  if (silent_ns <= heartbeat_timeout_ns_) return;
  client_->watchdog_stopped = true;
  StopRobot(StopCause::kHeartbeat, &stats_.heartbeat_stops);
  LOG(WARNING) << "mimic_robot_sim: nothing valid from " << client_->peer << " for "
               << core::FormatExact(core::NanosecondsToSeconds(silent_ns))
               << " s; stopping the robot";
}

void RobotServer::PublishState(Timestamp_ns now_ns) {
  const robot::RobotModelState s = ModelState();
  const bool client = client_ != nullptr;
  std::optional<double> since_valid_s;
  if (last_valid_ns_) since_valid_s = core::NanosecondsToSeconds(now_ns - *last_valid_ns_);
  if (state_log_) state_log_->Append(now_ns, s, client, since_valid_s);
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
  Answer(*client_, line);
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.states_sent;
}

}  // namespace mimic::tools::robot_sim
