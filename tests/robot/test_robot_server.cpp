// mimic_robot_sim's server, in-process on loopback, driven by a raw socket: every bad line gets
// a nack and the server keeps answering; the robot stops when its client falls silent or goes.
// The server runs on a clock the test advances (tests/robot/manual_clock.h): its simulation,
// state period and heartbeat watchdog are checked at chosen instants of the robot's time, not
// against wall-clock windows. Waits for answers are bounded (wait_helpers.h) but never asserted.

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <thread>
#include <vector>

#include "core/text_table.h"
#include "robot/clock.h"
#include "robot/protocol.h"
#include "tests/test_data.h"
#include "tools/robot_sim/robot_server.h"
#include "tests/robot/manual_clock.h"
#include "tests/robot/wait_helpers.h"

namespace mimic::tools::robot_sim {
namespace {

using test::SecondsSince;

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr char kHello[] =
    R"({"type":"hello","protocol":"mimic-robot","version":1,"client":"test"})";

// A protocol client with nothing between the test and the socket.
class RawClient {
 public:
  explicit RawClient(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~RawClient() { Close(); }
  bool connected() const { return connected_; }

  void Send(const std::string& line) {
    const std::string bytes = line + "\n";
    ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(bytes.size()));
  }
  // The next line, "" on timeout or end of stream (then eof() is true).
  std::string NextLine(double timeout_s = 1.0) {
    const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
    while (true) {
      const auto newline = buffer_.find('\n');
      if (newline != std::string::npos) {
        std::string line = buffer_.substr(0, newline);
        buffer_.erase(0, newline + 1);
        return line;
      }
      const double left_s = timeout_s - SecondsSince(start_ns);
      if (left_s <= 0.0 || eof_) return "";
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left_s * 1000) + 1) <= 0) continue;
      char chunk[4096];
      const ssize_t n = ::recv(fd_, chunk, sizeof(chunk), 0);
      if (n <= 0) {
        eof_ = true;
        continue;
      }
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  // Reads up to the state message stamped `t_ns` (states before it are skipped); false when
  // none comes within the bounded wait, or a later one comes first.
  bool NextStateAt(core::Timestamp_ns t_ns) {
    while (true) {
      const std::string line = NextLine(test::kMaxWait_s);
      if (line.empty()) return false;
      robot::RobotMessage m;
      std::string error;
      if (!robot::DecodeRobotMessage(line, &m, &error) || m.type != robot::MessageType::kState) {
        ADD_FAILURE() << "expected a state message, got " << line;
        return false;
      }
      if (m.state.t_ns == t_ns) return true;
      if (m.state.t_ns > t_ns) {
        ADD_FAILURE() << "state at " << m.state.t_ns << " before the one at " << t_ns;
        return false;
      }
    }
  }
  // The next line that is not a state message.
  std::string NextAnswer(double timeout_s = 1.0) {
    const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
    while (SecondsSince(start_ns) < timeout_s) {
      std::string line = NextLine(timeout_s - SecondsSince(start_ns));
      if (line.find("\"type\":\"state\"") == std::string::npos) return line;
    }
    return "";
  }
  bool eof() const { return eof_; }
  int fd() const { return fd_; }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
  bool connected_ = false;
  bool eof_ = false;
  std::string buffer_;
};

class RobotServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    robot::RobotAddress listen{"127.0.0.1", 0};
    server_ = std::make_unique<RobotServer>(
        options_, listen, state_csv_.empty() ? nullptr : std::make_unique<StateLog>(state_csv_),
        clock_);
    server_->Start();
    ASSERT_GT(server_->port(), 0);
  }
  // A client that has said hello.
  std::unique_ptr<RawClient> Hello() {
    auto client = std::make_unique<RawClient>(server_->port());
    EXPECT_TRUE(client->connected());
    client->Send(kHello);
    EXPECT_THAT(client->NextAnswer(),
                StartsWith(R"({"type":"hello","protocol":"mimic-robot","version":1)"));
    return client;
  }
  // Advances the robot's clock by `periods` state periods, one at a time, each time reading
  // the state message stamped with the new time: the server has then run a whole loop at that
  // time (simulation steps, watchdog, state message, in this order). The clock starts on a
  // state instant and moves only by whole periods, so there is a state at every new time.
  void AdvanceStatePeriods(RawClient* client, int periods) {
    for (int i = 0; i < periods; ++i) {
      clock_->Advance(options_.state_period_s);
      ASSERT_TRUE(client->NextStateAt(clock_->Now_ns())) << "no state at the advanced time";
    }
  }
  // Drives the robot at full speed (0.3 m/s) toward a far target, heartbeating every state
  // period of the robot's clock; last_heartbeat_ns_ is when its last heartbeat arrived.
  void DriveAtFullSpeed(RawClient* client) {
    client->Send(R"({"type":"move_to","seq":1,"x":5,"y":0,"max_speed":0.3})");
    ASSERT_EQ(client->NextAnswer(), R"({"type":"ack","seq":1})");
    // 0.3 m/s at 0.5 m/s² is 0.6 s of speeding up; a few periods more at most.
    constexpr int kMaxPeriods = 40;
    for (int seq = 2; server_->ModelState().v_mps < 0.3 && seq < kMaxPeriods; ++seq) {
      AdvanceStatePeriods(client, 1);
      client->Send(R"({"type":"heartbeat","seq":)" + std::to_string(seq) + "}");
      ASSERT_EQ(client->NextAnswer(), R"({"type":"ack","seq":)" + std::to_string(seq) + "}");
    }
    last_heartbeat_ns_ = clock_->Now_ns();
    ASSERT_EQ(server_->ModelState().v_mps, 0.3);
  }
  int PeriodsIn(double t_s) const {
    return static_cast<int>(std::lround(t_s / options_.state_period_s));
  }

  RobotSimOptions options_;
  std::string state_csv_;
  std::shared_ptr<test::ManualClock> clock_ = std::make_shared<test::ManualClock>();
  core::Timestamp_ns last_heartbeat_ns_ = 0;
  std::unique_ptr<RobotServer> server_;
};

TEST_F(RobotServerTest, MalformedAndOutOfRangeCommandsGetNacksAndItStaysUp) {
  auto client = Hello();
  struct Case {
    std::string line;
    std::string answer_prefix;
  };
  const Case cases[] = {
      {"garbage", R"({"type":"nack","seq":-1,"reason":"malformed: column 1)"},
      {R"({"type":"move_to","seq":2,"x":1,)", R"({"type":"nack","seq":-1,"reason":"malformed)"},
      {R"({"type":"move_to","seq":3,"x":1e999,"y":0,"max_speed":0.3})",
       R"({"type":"nack","seq":-1,"reason":"malformed)"},
      {R"({"type":"move_to","seq":4,"x":"1","y":0,"max_speed":0.3})",
       R"({"type":"nack","seq":4,"reason":"wrong_type: x)"},
      {R"({"type":"move_to","seq":5,"y":0,"max_speed":0.3})",
       R"({"type":"nack","seq":5,"reason":"missing_field: x)"},
      {R"({"type":"move_to","seq":6,"x":11,"y":0,"max_speed":0.3})",
       R"({"type":"nack","seq":6,"reason":"out_of_range: x 11)"},
      {R"({"type":"move_to","seq":7,"x":1,"y":0,"max_speed":0.31})",
       R"({"type":"nack","seq":7,"reason":"out_of_range: max_speed)"},
      {R"({"type":"move_to","seq":8,"x":1,"y":0,"max_speed":0})",
       R"({"type":"nack","seq":8,"reason":"out_of_range: max_speed)"},
      {R"({"type":"head","seq":9,"pan":1.6,"tilt":0})",
       R"({"type":"nack","seq":9,"reason":"out_of_range: pan)"},
      {R"({"type":"head","seq":10,"pan":0,"tilt":-0.6})",
       R"({"type":"nack","seq":10,"reason":"out_of_range: tilt)"},
      {R"({"type":"head","seq":11,"pan":0,"tilt":0,"roll":0})",
       R"({"type":"nack","seq":11,"reason":"unknown_field: roll)"},
      {R"({"type":"dance","seq":12})",
       R"({"type":"nack","seq":12,"reason":"unknown_type: 'dance')"},
      {R"({"type":"stop","seq":-3})", R"({"type":"nack","seq":-1,"reason":"out_of_range: seq)"},
      {R"({"type":"heartbeat","seq":null})",
       R"({"type":"nack","seq":-1,"reason":"malformed: key 'seq': null is not allowed)"},
      {"", R"({"type":"nack","seq":-1,"reason":"malformed: column 1: syntax error)"},
      {"\xff\xfe", R"({"type":"nack","seq":-1,"reason":"malformed)"},
      {std::string(2000, 'x'), R"({"type":"nack","seq":-1,"reason":"line_too_long)"},
  };
  for (const Case& c : cases) {
    client->Send(c.line);
    EXPECT_THAT(client->NextAnswer(), StartsWith(c.answer_prefix)) << c.line;
  }
  // Nothing refused reached the robot ...
  EXPECT_FALSE(server_->ModelState().has_target);
  EXPECT_EQ(server_->ModelState().pan_target_rad, 0.0);
  // ... and the server still answers, on the same connection.
  client->Send(R"({"type":"move_to","seq":20,"x":1.5,"y":-0.5,"max_speed":0.2})");
  EXPECT_EQ(client->NextAnswer(), R"({"type":"ack","seq":20})");
  client->Send(R"({"type":"head","seq":21,"pan":-0.5,"tilt":0.25})");
  EXPECT_EQ(client->NextAnswer(), R"({"type":"ack","seq":21})");
  const robot::RobotModelState s = server_->ModelState();
  EXPECT_TRUE(s.has_target);
  EXPECT_EQ(s.target_WE_m, Eigen::Vector2d(1.5, -0.5));
  EXPECT_EQ(s.pan_target_rad, -0.5);
  EXPECT_EQ(server_->Stats().nacks, static_cast<std::int64_t>(std::size(cases)));
  EXPECT_FALSE(client->eof());
}

TEST_F(RobotServerTest, CommandsBeforeTheHelloAreRefused) {
  RawClient client(server_->port());
  client.Send(R"({"type":"move_to","seq":1,"x":1,"y":0,"max_speed":0.3})");
  EXPECT_EQ(client.NextAnswer(),
            R"({"type":"nack","seq":1,"reason":"hello_required: send a hello first"})");
  EXPECT_FALSE(server_->ModelState().has_target);
}

TEST_F(RobotServerTest, AnotherProtocolVersionIsRefusedAndDisconnected) {
  RawClient client(server_->port());
  client.Send(R"({"type":"hello","protocol":"mimic-robot","version":2,"client":"future"})");
  EXPECT_THAT(client.NextAnswer(), HasSubstr("unsupported_protocol: version 2, expected 1"));
  client.NextLine(1.0);
  EXPECT_TRUE(client.eof());
  // The server itself is still up for the next client.
  Hello();
}

// The paper's robot reports at 10 Hz or more; the simulator sends one state every
// state_period_s (20 Hz) of its clock: 20 in a second, each stamped with its instant.
TEST_F(RobotServerTest, AStateEveryStatePeriodOfTheRobotsClock) {
  auto client = Hello();
  const core::Timestamp_ns start_ns = clock_->Now_ns();
  const std::int64_t sent_before = server_->Stats().states_sent;
  const int periods = PeriodsIn(1.0);
  AdvanceStatePeriods(client.get(), periods);  // reads exactly one state per period
  EXPECT_EQ(periods, 20);
  EXPECT_EQ(server_->Stats().states_sent - sent_before, periods);
  EXPECT_EQ(clock_->Now_ns() - start_ns, core::SecondsToNanoseconds(1.0));
  EXPECT_GE(periods, 10) << "the paper's robot reports at 10 Hz or more";
}

// Silent for exactly heartbeat_timeout_s the robot still drives; one state period later it has
// been told to stop, and braking (0.3 m/s at 1 m/s²) brings it to a standstill 0.3 s after.
TEST_F(RobotServerTest, HeartbeatSilenceStopsTheRobotJustAfterTheTimeout) {
  auto client = Hello();
  DriveAtFullSpeed(client.get());
  // The client falls silent (no heartbeat, no command) but keeps the connection open.
  const int timeout_periods = PeriodsIn(options_.heartbeat_timeout_s);
  AdvanceStatePeriods(client.get(), timeout_periods);
  EXPECT_EQ(clock_->Now_ns() - last_heartbeat_ns_,
            core::SecondsToNanoseconds(options_.heartbeat_timeout_s));
  EXPECT_TRUE(server_->ModelState().has_target) << "stopped before the timeout";
  EXPECT_EQ(server_->ModelState().v_mps, 0.3);
  EXPECT_EQ(server_->Stats().heartbeat_stops, 0);
  AdvanceStatePeriods(client.get(), 1);
  EXPECT_FALSE(server_->ModelState().has_target) << "not stopped one period after the timeout";
  EXPECT_EQ(server_->Stats().heartbeat_stops, 1);
  // Braking began in that period's loop, after its simulation steps.
  const double braking_s = 0.3 / options_.model.max_decel_mps2;
  AdvanceStatePeriods(client.get(), PeriodsIn(braking_s) - 1);
  EXPECT_TRUE(server_->ModelState().moving()) << "at a standstill faster than it brakes";
  AdvanceStatePeriods(client.get(), 1);
  EXPECT_FALSE(server_->ModelState().moving()) << "still moving after braking from 0.3 m/s";
  // The client talks again: accepted, but the robot stays stopped until a new target comes.
  client->Send(R"({"type":"heartbeat","seq":100})");
  EXPECT_EQ(client->NextAnswer(), R"({"type":"ack","seq":100})");
  EXPECT_FALSE(server_->ModelState().has_target);
}

// Going away stops the robot at once: without any time passing on the robot's clock (so not
// by the heartbeat watchdog), its target is gone and it brakes.
TEST_F(RobotServerTest, AClientThatGoesAwayStopsTheRobotAtOnce) {
  auto client = Hello();
  DriveAtFullSpeed(client.get());
  const core::Timestamp_ns closed_ns = clock_->Now_ns();
  client->Close();
  ASSERT_TRUE(test::WaitFor([&] { return server_->Stats().disconnect_stops == 1; }));
  EXPECT_EQ(clock_->Now_ns(), closed_ns);
  EXPECT_FALSE(server_->ModelState().has_target);
  EXPECT_EQ(server_->Stats().heartbeat_stops, 0);
  // No client to read states now: braking is seen in the model, polled (bounded).
  clock_->Advance(0.3 / options_.model.max_decel_mps2 + options_.step_s);
  EXPECT_TRUE(test::WaitFor([&] { return !server_->ModelState().moving(); }));
}

TEST_F(RobotServerTest, ASecondConnectionReplacesTheFirst) {
  auto first = Hello();
  auto second = Hello();
  first->NextLine(0.5);
  while (!first->eof() && !first->NextLine(0.5).empty()) {
  }
  EXPECT_TRUE(first->eof());
  second->Send(R"({"type":"stop","seq":1})");
  EXPECT_EQ(second->NextAnswer(), R"({"type":"ack","seq":1})");
  EXPECT_EQ(server_->Stats().connections, 2);
  EXPECT_EQ(server_->Stats().clients, 2);
}

// Sends garbage lines on `fd` from its own thread, as fast as the socket takes them, until
// stopped, the connection fails, or kMaxFloodBytes are sent (so it ends by itself).
class Flooder {
 public:
  explicit Flooder(int fd) : thread_([this, fd] { Run(fd); }) {}
  ~Flooder() {
    stop_.store(true);
    thread_.join();
  }
  std::int64_t sent_bytes() const { return sent_.load(); }

 private:
  static constexpr std::int64_t kMaxFloodBytes = std::int64_t{1} << 30;
  void Run(int fd) {
    std::string chunk;
    while (chunk.size() < 65536) chunk += "garbage that is not json\n";
    while (!stop_.load() && sent_.load() < kMaxFloodBytes) {
      const ssize_t n = ::send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        sent_.fetch_add(n);
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return;
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 10);
    }
  }
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> sent_{0};
  std::thread thread_;
};

// Issue 23: a client flooding garbage kept the server in its read loop (6.4 s without a state
// message or the watchdog). Now each loop reads a bounded amount: while the flood goes on,
// there is a state at every state period of the robot's clock, and the watchdog stops the
// robot one period after heartbeat_timeout_s without a valid message.
TEST_F(RobotServerTest, AFloodingClientGetsItsStatesAndTheWatchdogStillStopsTheRobot) {
  auto client = Hello();
  DriveAtFullSpeed(client.get());
  const std::int64_t nacks_before = server_->Stats().nacks;
  Flooder flood(client->fd());
  // The server has seen the flood (it answers garbage with nacks) before the clock moves.
  ASSERT_TRUE(test::WaitFor([&] { return server_->Stats().nacks > nacks_before + 1000; }));
  // Reads up to the state at `t_ns`, skipping the nacks.
  const auto state_at = [&](core::Timestamp_ns t_ns) {
    while (true) {
      const std::string line = client->NextLine(test::kMaxWait_s);
      if (line.empty()) return false;
      // Cheap first: this reader must keep up with the server's nacks.
      if (line.find("\"type\":\"state\"") == std::string::npos) continue;
      robot::RobotMessage m;
      std::string error;
      if (!robot::DecodeRobotMessage(line, &m, &error)) continue;
      if (m.state.t_ns >= t_ns) return m.state.t_ns == t_ns;
    }
  };
  const int timeout_periods = PeriodsIn(options_.heartbeat_timeout_s);
  for (int i = 0; i < timeout_periods; ++i) {
    clock_->Advance(options_.state_period_s);
    ASSERT_TRUE(state_at(clock_->Now_ns())) << "no state at period " << i + 1 << " of the flood";
  }
  EXPECT_TRUE(server_->ModelState().has_target) << "stopped before the timeout";
  clock_->Advance(options_.state_period_s);
  ASSERT_TRUE(state_at(clock_->Now_ns()));
  EXPECT_FALSE(server_->ModelState().has_target) << "garbage kept the watchdog from stopping it";
  EXPECT_EQ(server_->Stats().heartbeat_stops, 1);
  EXPECT_GT(flood.sent_bytes(), 0);
}

// A flooding client that never reads: the answers queued for it stay within
// max_send_buffer_bytes (plus the one answer that crossed it), then it is dropped and the robot
// stopped (memory grew to 0.5-1.1 GB before).
TEST_F(RobotServerTest, AFloodingClientThatNeverReadsIsDroppedWithBoundedMemory) {
  auto client = Hello();
  DriveAtFullSpeed(client.get());
  Flooder flood(client->fd());
  ASSERT_TRUE(test::WaitFor([&] { return server_->Stats().disconnect_stops == 1; }));
  EXPECT_FALSE(server_->ModelState().has_target);
  EXPECT_LE(server_->Stats().max_pending_bytes,
            options_.max_send_buffer_bytes + static_cast<std::int64_t>(robot::kMaxLineBytes));
  EXPECT_GT(server_->Stats().nacks, 0);
}

// A connection becomes the client by its hello, not by connecting: one that sends anything else
// (here a stop, then a garbage flood) gets its nacks but reaches neither the robot nor the
// client, which drives on with a state every period.
TEST_F(RobotServerTest, AConnectionWithoutAHelloCannotTakeTheRobotFromItsClient) {
  auto client = Hello();
  DriveAtFullSpeed(client.get());
  RawClient intruder(server_->port());
  ASSERT_TRUE(intruder.connected());
  intruder.Send(R"({"type":"stop","seq":1})");
  EXPECT_EQ(intruder.NextAnswer(),
            R"({"type":"nack","seq":1,"reason":"hello_required: send a hello first"})");
  const std::int64_t nacks_before = server_->Stats().nacks;
  Flooder flood(intruder.fd());
  ASSERT_TRUE(test::WaitFor([&] { return server_->Stats().nacks > nacks_before + 1000; }));
  for (int seq = 100; seq < 100 + PeriodsIn(1.0); ++seq) {
    AdvanceStatePeriods(client.get(), 1);
    client->Send(R"({"type":"heartbeat","seq":)" + std::to_string(seq) + "}");
    ASSERT_EQ(client->NextAnswer(), R"({"type":"ack","seq":)" + std::to_string(seq) + "}");
  }
  EXPECT_TRUE(server_->ModelState().has_target);
  EXPECT_EQ(server_->ModelState().v_mps, 0.3);
  const ServerStats stats = server_->Stats();
  EXPECT_EQ(stats.disconnect_stops, 0);
  EXPECT_EQ(stats.heartbeat_stops, 0);
  EXPECT_EQ(stats.clients, 1);
  EXPECT_EQ(stats.connections, 2);
  EXPECT_FALSE(client->eof());
}

// A connection silent for exactly hello_timeout_s is still open; one state period later it is
// closed. The client is untouched.
TEST_F(RobotServerTest, AConnectionWithoutAHelloIsClosedAfterTheHelloTimeout) {
  auto client = Hello();
  RawClient quiet(server_->port());
  ASSERT_TRUE(quiet.connected());
  ASSERT_TRUE(test::WaitFor([&] { return server_->Stats().connections == 2; }));
  AdvanceStatePeriods(client.get(), PeriodsIn(options_.hello_timeout_s));
  EXPECT_EQ(server_->Stats().hello_timeouts, 0);
  AdvanceStatePeriods(client.get(), 1);
  EXPECT_EQ(server_->Stats().hello_timeouts, 1);
  EXPECT_EQ(quiet.NextLine(1.0), "");
  EXPECT_TRUE(quiet.eof());
  EXPECT_FALSE(client->eof());
  EXPECT_EQ(server_->Stats().clients, 1);
}

// At most max_pending_connections wait for their hello: one more closes the oldest, and any of
// the rest can still become the client.
TEST_F(RobotServerTest, TooManyConnectionsWithoutAHelloCloseTheOldest) {
  std::vector<std::unique_ptr<RawClient>> waiting;
  for (int i = 0; i <= options_.max_pending_connections; ++i) {
    waiting.push_back(std::make_unique<RawClient>(server_->port()));
    ASSERT_TRUE(waiting.back()->connected());
  }
  ASSERT_TRUE(test::WaitFor([&] { return server_->Stats().pending_evicted == 1; }));
  EXPECT_EQ(waiting.front()->NextLine(1.0), "");
  EXPECT_TRUE(waiting.front()->eof());
  RawClient& last = *waiting.back();
  last.Send(kHello);
  EXPECT_THAT(last.NextAnswer(), StartsWith(R"({"type":"hello")"));
  last.Send(R"({"type":"move_to","seq":1,"x":1,"y":0,"max_speed":0.3})");
  EXPECT_EQ(last.NextAnswer(), R"({"type":"ack","seq":1})");
  EXPECT_TRUE(server_->ModelState().has_target);
  EXPECT_EQ(server_->Stats().clients, 1);
}

class RobotServerStateLogTest : public RobotServerTest {
 protected:
  void SetUp() override {
    state_csv_ = dir_.Join("state.csv");
    RobotServerTest::SetUp();
  }
  test::ScopedTempDir dir_{"robot_server_state"};
};

// A row per state period of the robot's clock: the one at the start (before any client) and
// one for each of the 10 periods advanced; the robot drove toward its target meanwhile, and
// since_valid_s counts the time since the client's move_to (sent at the start: no time passed).
TEST_F(RobotServerStateLogTest, StateLogHasARowPerStatePeriod) {
  const core::Timestamp_ns start_ns = clock_->Now_ns();
  auto client = Hello();
  client->Send(R"({"type":"move_to","seq":1,"x":0.5,"y":0,"max_speed":0.3})");
  ASSERT_EQ(client->NextAnswer(), R"({"type":"ack","seq":1})");
  const int periods = PeriodsIn(0.5);
  AdvanceStatePeriods(client.get(), periods);
  server_->Stop();
  const std::vector<StateLogRow> rows = ReadStateLog(state_csv_);
  ASSERT_EQ(static_cast<int>(rows.size()), 1 + periods);
  EXPECT_FALSE(rows[0].client);
  EXPECT_FALSE(rows[0].since_valid_s.has_value()) << "no client had spoken yet";
  bool moved = false;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    moved = moved || rows[i].v_mps > 0.0;
    EXPECT_TRUE(rows[i].client);
    ASSERT_TRUE(rows[i].since_valid_s.has_value());
    EXPECT_NEAR(*rows[i].since_valid_s, core::NanosecondsToSeconds(rows[i].t_ns - start_ns), 1e-12);
    EXPECT_NEAR(*rows[i].since_valid_s, static_cast<double>(i) * options_.state_period_s, 1e-9);
  }
  EXPECT_TRUE(moved);
}

}  // namespace
}  // namespace mimic::tools::robot_sim
