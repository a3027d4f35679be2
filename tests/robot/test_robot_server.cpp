// mimic_robot_sim's server, in-process on loopback, driven by a raw socket: every bad line gets
// a nack and the server keeps answering; the robot stops when its client falls silent or goes.

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "core/text_table.h"
#include "robot/clock.h"
#include "robot/protocol.h"
#include "tests/test_data.h"
#include "tools/robot_sim/robot_server.h"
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
        options_, listen, state_csv_.empty() ? nullptr : std::make_unique<StateLog>(state_csv_));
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
  // Drives the robot at full speed (0.3 m/s) toward a far target, heartbeating.
  void DriveAtFullSpeed(RawClient* client) {
    client->Send(R"({"type":"move_to","seq":1,"x":5,"y":0,"max_speed":0.3})");
    ASSERT_EQ(client->NextAnswer(), R"({"type":"ack","seq":1})");
    int seq = 2;
    const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
    while (server_->ModelState().v_mps < 0.3 && SecondsSince(start_ns) < 3.0) {
      client->Send(R"({"type":"heartbeat","seq":)" + std::to_string(seq) + "}");
      last_sent_ns_ = robot::SteadyNow_ns();
      ASSERT_EQ(client->NextAnswer(), R"({"type":"ack","seq":)" + std::to_string(seq) + "}");
      ++seq;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_EQ(server_->ModelState().v_mps, 0.3);
  }
  // Seconds until the robot stands still, polled every millisecond (up to `max_s`).
  double SecondsUntilStandstill(double max_s) {
    const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
    while (server_->ModelState().moving() && SecondsSince(start_ns) < max_s) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return SecondsSince(start_ns);
  }

  RobotSimOptions options_;
  std::string state_csv_;
  core::Timestamp_ns last_sent_ns_ = 0;  // of DriveAtFullSpeed's last message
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

TEST_F(RobotServerTest, StateArrivesAtTenHertzOrMore) {
  auto client = Hello();
  int states = 0;
  core::Timestamp_ns last_t_ns = 0;
  const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
  while (SecondsSince(start_ns) < 1.0) {
    const std::string line = client->NextLine(0.2);
    if (line.find("\"type\":\"state\"") == std::string::npos) continue;
    robot::RobotMessage m;
    std::string error;
    ASSERT_TRUE(robot::DecodeRobotMessage(line, &m, &error)) << error;
    EXPECT_GT(m.state.t_ns, last_t_ns);
    last_t_ns = m.state.t_ns;
    EXPECT_FALSE(m.state.moving);
    EXPECT_EQ(m.state.mode, "idle");
    ++states;
    // Heartbeats keep the connection valid for the watchdog (not needed for state, though).
    client->Send(R"({"type":"heartbeat","seq":)" + std::to_string(states) + "}");
  }
  std::cout << "[ measured ] state messages in 1 s: " << states << "\n";
  RecordProperty("state_messages_per_s", states);
  EXPECT_GE(states, 10);
}

TEST_F(RobotServerTest, HeartbeatSilenceStopsTheRobotAfterHalfASecond) {
  auto client = Hello();
  DriveAtFullSpeed(client.get());
  // The client falls silent (no heartbeat, no command) but keeps the connection open.
  const core::Timestamp_ns silent_ns = last_sent_ns_;
  while (server_->ModelState().has_target && SecondsSince(silent_ns) < 2.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const double stop_after_s = SecondsSince(silent_ns);
  const double standstill_after_s = stop_after_s + SecondsUntilStandstill(2.0);
  std::cout << "[ measured ] heartbeat silence: stop after " << stop_after_s
            << " s, standstill after " << standstill_after_s << " s\n";
  RecordProperty("heartbeat_stop_s", std::to_string(stop_after_s));
  RecordProperty("heartbeat_standstill_s", std::to_string(standstill_after_s));
  // Not before the timeout; after it within a step plus scheduling slack on a busy machine.
  constexpr double kSlack_s = 0.1;
  EXPECT_GE(stop_after_s, options_.heartbeat_timeout_s);
  EXPECT_LE(stop_after_s, options_.heartbeat_timeout_s + kSlack_s);
  // Braking from 0.3 m/s at 1.0 m/s^2 takes 0.3 s more.
  EXPECT_LE(standstill_after_s, options_.heartbeat_timeout_s + 0.3 + kSlack_s);
  EXPECT_EQ(server_->Stats().heartbeat_stops, 1);
  // The client talks again: accepted, but the robot stays stopped until a new target comes.
  client->Send(R"({"type":"heartbeat","seq":100})");
  EXPECT_EQ(client->NextAnswer(), R"({"type":"ack","seq":100})");
  EXPECT_FALSE(server_->ModelState().has_target);
}

TEST_F(RobotServerTest, AClientThatGoesAwayStopsTheRobotAtOnce) {
  auto client = Hello();
  DriveAtFullSpeed(client.get());
  client->Close();
  const double standstill_s = SecondsUntilStandstill(2.0);
  std::cout << "[ measured ] client gone: standstill after " << standstill_s << " s\n";
  EXPECT_LE(standstill_s, 0.5);
  EXPECT_EQ(server_->Stats().disconnect_stops, 1);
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
}

class RobotServerStateLogTest : public RobotServerTest {
 protected:
  void SetUp() override {
    state_csv_ = dir_.Join("state.csv");
    RobotServerTest::SetUp();
  }
  test::ScopedTempDir dir_{"robot_server_state"};
};

TEST_F(RobotServerStateLogTest, StateLogHasARowPerStatePeriod) {
  auto client = Hello();
  client->Send(R"({"type":"move_to","seq":1,"x":0.5,"y":0,"max_speed":0.3})");
  ASSERT_EQ(client->NextAnswer(), R"({"type":"ack","seq":1})");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  server_->Stop();
  core::TableReader reader(state_csv_, ',');
  int rows = 0;
  bool moved = false;
  while (reader.Next()) {
    reader.RequireFields(13);
    EXPECT_EQ(reader.size(), 13);
    moved = moved || reader.Double(4) > 0.0;  // v_mps
    ++rows;
  }
  EXPECT_GE(rows, 8);  // 0.5 s at 20 Hz, and the rows from before the hello
  EXPECT_TRUE(moved);
}

}  // namespace
}  // namespace mimic::tools::robot_sim
