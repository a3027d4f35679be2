#pragma once
// The robot side of the robot protocol (docs/robot-protocol.md) around a simulated robot
// (robot/robot_model.h), in its own thread.
//
// - One client at a time: the connection that last said a valid hello. A new connection waits
//   as a pending one (it gets answers, but its lines reach neither the robot nor the client)
//   until it says hello, which makes it the client and closes the old one: a client that
//   crashed and restarted is not locked out by its own half-open socket, and a connection that
//   never says hello (a scanner, a garbage flood) cannot take the robot from its client. A
//   pending connection is closed after hello_timeout_s; beyond max_pending_connections the
//   oldest one is.
// - The robot stops (brakes to a standstill, head holds) whenever it loses its client: the
//   connection closes, is replaced, or no valid message has arrived for heartbeat_timeout_s.
// - Every line gets an answer in order: commands and heartbeats an ack, or a nack with a reason
//   (malformed JSON, a missing, mistyped or unknown field, an unknown type, an out-of-range or
//   non-finite value, a command before the hello, a line too long); the connection stays up,
//   except after a hello of an unsupported protocol or version.
// - The simulation advances in fixed steps of step_s on the steady clock; a state message goes
//   to the client, and a row to the state log, every state_period_s.
// - An optional RobotServerObserver sees what the robot was told and did: mimic_ros_bridge
//   (docs/ros.md) is this server with an observer that publishes it to ROS, so both robot ends
//   share one protocol server, one watchdog and one controller.

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robot/clock.h"
#include "robot/line_splitter.h"
#include "robot/link_options.h"
#include "robot/protocol.h"
#include "robot/robot_model.h"
#include "robot/socket.h"
#include "tools/robot_sim/sim_options.h"
#include "tools/robot_sim/state_log.h"

namespace mimic::tools::robot_sim {

struct ServerStats {
  std::int64_t connections = 0;       // accepted
  std::int64_t clients = 0;           // connections that said hello and became the client
  std::int64_t hello_timeouts = 0;    // pending connections closed without a hello in time
  std::int64_t pending_evicted = 0;   // pending ones closed for a newer (too many pending)
  std::int64_t lines = 0;  // lines received
  std::int64_t acks = 0;
  std::int64_t nacks = 0;
  std::string last_nack_reason;
  std::int64_t heartbeat_stops = 0;   // stops because the client fell silent
  std::int64_t disconnect_stops = 0;  // stops because the client went away or was replaced
  std::int64_t states_sent = 0;
  // The most bytes ever queued for the client (answers and states not yet taken by its
  // socket): at most max_send_buffer_bytes plus one message, whatever the client sends.
  std::int64_t max_pending_bytes = 0;
};

// Why the robot stopped (docs/robot-protocol.md, "Stopping").
enum class StopCause {
  kCommand,     // the client sent a stop
  kHeartbeat,   // nothing valid from the client for heartbeat_timeout_s
  kDisconnect,  // the client's connection closed, failed or was replaced
  kShutdown,    // the server is stopping
};
const char* StopCauseName(StopCause cause);  // "command", "heartbeat", "disconnect", "shutdown"

// Called on the server's thread, outside its lock, after the model took the command or the
// stop; must return quickly (the server's loop, and so its watchdog, waits for it).
class RobotServerObserver {
 public:
  virtual ~RobotServerObserver() = default;
  // A valid move or head command, after the model took it (`state`: the model then).
  virtual void OnCommand(const robot::RobotCommand& command,
                         const robot::RobotModelState& state) = 0;
  virtual void OnStop(StopCause cause, const robot::RobotModelState& state) = 0;
  // After the simulation stepped (at most once per loop, every step_s or so).
  virtual void OnStep(const robot::RobotModelState& state, core::Timestamp_ns now_ns) = 0;
};

class RobotServer {
 public:
  // `state_log` may be null (no state log). `clock`: what the simulation steps, the state period
  // and the heartbeat timeout run on (tests pass one they advance); the steady clock by default.
  RobotServer(const RobotSimOptions& options, const robot::RobotAddress& listen,
              std::unique_ptr<StateLog> state_log,
              std::shared_ptr<const robot::Clock> clock = std::make_shared<robot::SteadyClock>());
  ~RobotServer();  // Stop()
  RobotServer(const RobotServer&) = delete;
  RobotServer& operator=(const RobotServer&) = delete;

  // Before Start(); `observer` (may be null) must outlive the server.
  void SetObserver(RobotServerObserver* observer) { observer_ = observer; }

  // Binds, listens and starts the thread. Throws core::Error naming the address on failure.
  void Start();
  int port() const { return port_; }  // the bound port (port 0 asks the system for one)
  // Stops the robot, closes the connections and joins the thread; idempotent.
  void Stop();

  robot::RobotModelState ModelState() const;
  // The robot's measured pose replaces the model's (odometry, any thread); see
  // RobotModel::SetPose.
  void CorrectPose(const Eigen::Vector2d& p_WE_m, double yaw_rad);
  ServerStats Stats() const;

 private:
  struct Connection {
    robot::UniqueFd fd;
    std::string peer;
    robot::LineSplitter lines{robot::kMaxLineBytes};
    robot::SendBuffer out;
    bool hello_done = false;
    bool close_after_flush = false;
    core::Timestamp_ns connected_ns = 0;
    core::Timestamp_ns last_valid_ns = 0;
    bool watchdog_stopped = false;
    bool closed = false;  // dropped in this loop; freed at its end (retired_)
  };

  void Run();
  void Simulate(core::Timestamp_ns now_ns);
  void Accept(core::Timestamp_ns now_ns);
  void Read(Connection& c, core::Timestamp_ns now_ns);
  void HandleLine(Connection& c, const std::string& line, core::Timestamp_ns now_ns);
  void AnswerHello(Connection& c, const robot::ClientMessage& m);
  // A pending connection said hello: it becomes the client, the old client is closed.
  void Promote(Connection& c);
  // Applies a decoded, validated command under the model's mutex.
  void Execute(const robot::RobotCommand& command);
  void Answer(Connection& c, const std::string& line);
  void Nack(Connection& c, std::int64_t seq, const std::string& reason);
  void Flush(Connection& c);
  // After an answer: beyond max_send_buffer_bytes queued, flushes (dropping a connection that
  // does not read). False when the connection is gone.
  bool BoundSendBuffer(Connection& c);
  // Closes `c` (the client or a pending one); the client's loss stops the robot.
  void Drop(Connection& c, const std::string& why);
  void CheckWatchdog(core::Timestamp_ns now_ns);
  void ClosePendingWithoutHello(core::Timestamp_ns now_ns);
  void FreeClosed();
  std::vector<Connection*> PendingConnections() const;
  void PublishState(core::Timestamp_ns now_ns);
  // Stops the model, counts it in `*counter` (may be null) and tells the observer.
  void StopRobot(StopCause cause, std::int64_t* counter = nullptr);

  const std::shared_ptr<const robot::Clock> clock_;
  const RobotSimOptions options_;
  const robot::RobotAddress listen_address_;
  RobotServerObserver* observer_ = nullptr;
  const core::Timestamp_ns step_ns_;
  const core::Timestamp_ns state_period_ns_;
  const core::Timestamp_ns heartbeat_timeout_ns_;

  mutable std::mutex mutex_;  // guards model_ and stats_
  robot::RobotModel model_;
  ServerStats stats_;

  // The server thread's own.
  robot::UniqueFd listen_fd_;
  std::unique_ptr<Connection> client_;                // said hello; may be null
  std::vector<std::unique_ptr<Connection>> pending_;  // no hello yet, oldest first
  // Dropped in this loop: kept alive to its end, so no reference taken in the loop dangles.
  std::vector<std::unique_ptr<Connection>> retired_;
  std::unique_ptr<StateLog> state_log_;
  core::Timestamp_ns next_step_ns_ = 0;
  core::Timestamp_ns next_state_ns_ = 0;
  // The last valid message from the client (or from one that has gone), for the state log.
  std::optional<core::Timestamp_ns> last_valid_ns_;

  int port_ = 0;
  robot::WakeEvent wake_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace mimic::tools::robot_sim
