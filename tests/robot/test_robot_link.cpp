// TcpRobotLink against mimic_robot_sim's server, in-process on loopback: commands reach the
// robot and are acknowledged, state flows at 10 Hz or more, nothing invalid leaves, Send never
// blocks, the link reconnects when the robot returns, and every way of ending stops the robot.
// Periods and timeouts (state rate, estimator silence, braking after a stop) are checked with
// link and robot on one clock the test advances (RobotLinkClockTest, tests/robot/manual_clock.h);
// the tests on the steady clock only wait, bounded, for what must happen.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "robot/clock.h"
#include "robot/policy_options.h"
#include "robot/socket.h"
#include "robot/tcp_robot_link.h"
#include "tools/robot_sim/robot_server.h"
#include "tests/robot/manual_clock.h"
#include "tests/robot/wait_helpers.h"

namespace mimic::robot {
namespace {

using test::SecondsSince;
using test::VoluntaryContextSwitches;
using test::WaitFor;

using ::testing::StartsWith;
using tools::robot_sim::RobotServer;
using tools::robot_sim::RobotSimOptions;


// A loopback port that nothing listens on (bound once, then released).
int FreePort() {
  std::string error;
  UniqueFd fd = ListenTcp(RobotAddress{"127.0.0.1", 0}, &error);
  return LocalPort(fd.get());
}

class RobotLinkTest : public ::testing::Test {
 protected:
  void SetUp() override { StartServer(0); }

  void StartServer(int port) {
    server_ = std::make_unique<RobotServer>(sim_options_, RobotAddress{"127.0.0.1", port}, nullptr);
    server_->Start();
    port_ = server_->port();
  }

  std::unique_ptr<TcpRobotLink> Connect() {
    LinkOptions o = link_options_;
    o.address = "tcp://127.0.0.1:" + std::to_string(port_);
    auto link = std::make_unique<TcpRobotLink>(o, PolicyCommandLimits(policy_), "test");
    EXPECT_TRUE(WaitFor([&] { return link->connected(); }));
    return link;
  }

  PolicyOptions policy_;
  LinkOptions link_options_ = [] {
    LinkOptions o;
    o.reconnect_min_s = 0.05;  // quick reconnects keep the test short
    o.reconnect_max_s = 0.2;
    // The tests play the estimator only where they say so (ASilentEstimator...).
    o.estimator_timeout_s = 10.0;
    return o;
  }();
  RobotSimOptions sim_options_;
  std::unique_ptr<RobotServer> server_;
  int port_ = 0;
};

TEST_F(RobotLinkTest, CommandsReachTheRobotAndAreAcknowledged) {
  auto link = Connect();
  ASSERT_TRUE(link->robot_hello());
  EXPECT_EQ(link->robot_hello()->robot, "mimic_robot_sim");
  EXPECT_EQ(link->robot_hello()->limits.max_speed_mps, 0.3);
  ASSERT_TRUE(link->Send(RobotCommand::MoveTo(1.0, 0.5, 0.3), 0).queued);
  ASSERT_TRUE(link->Send(RobotCommand::Head(0.5, -0.1), 0).queued);
  ASSERT_TRUE(WaitFor([&] {
    const RobotModelState s = server_->ModelState();
    return s.has_target && s.pan_target_rad == 0.5;
  }));
  EXPECT_EQ(server_->ModelState().target_WE_m, Eigen::Vector2d(1.0, 0.5));
  EXPECT_EQ(server_->ModelState().tilt_target_rad, -0.1);
  ASSERT_TRUE(WaitFor([&] { return link->Stats().acks >= 2; }));
  EXPECT_EQ(link->Stats().nacks, 0);
  // The robot's state comes back: it is turning toward (1, 0.5) or already driving.
  ASSERT_TRUE(WaitFor([&] {
    const auto state = link->LatestState();
    return state && state->reported.moving;
  }));
}

// The link times every command it writes. How long that takes is a speed figure, measured by
// robot_bench_command_path (BM_TcpLinkLatencyToRobot) against the 5 ms budget, not here.
TEST_F(RobotLinkTest, SendLatencyIsRecordedForEveryCommand) {
  auto link = Connect();
  // A camera-rate stream of commands: each "frame" arrived 0.1 ms before its command is sent.
  constexpr int kCommands = 150;
  for (int i = 0; i < kCommands; ++i) {
    const core::Timestamp_ns frame_arrival_ns = SteadyNow_ns() - 100000;
    const RobotCommand c =
        i % 2 == 0 ? RobotCommand::Head(0.001 * i, 0.0) : RobotCommand::MoveTo(0.01 * i, 0.0, 0.3);
    ASSERT_TRUE(link->Send(c, frame_arrival_ns).queued);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(WaitFor([&] { return link->Stats().commands_written >= kCommands; }));
  const LinkStats stats = link->Stats();
  EXPECT_EQ(stats.send_latency.count, kCommands);
  EXPECT_EQ(stats.origin_latency.count, kCommands);
  // Each command's origin (its frame's arrival) precedes its Send, so that latency is the
  // longer one, and both are real durations.
  EXPECT_GT(stats.send_latency.p50_ms, 0.0);
  EXPECT_GE(stats.origin_latency.p50_ms, stats.send_latency.p50_ms);
  EXPECT_GE(stats.send_latency.max_ms, stats.send_latency.p99_ms);
  EXPECT_EQ(stats.nacks, 0);
}

TEST_F(RobotLinkTest, NothingNonFiniteOrOutOfRangeEverLeaves) {
  auto link = Connect();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const RobotCommand bad[] = {
      RobotCommand::MoveTo(nan, 0.0, 0.3), RobotCommand::MoveTo(0.0, inf, 0.3),
      RobotCommand::MoveTo(0.0, 0.0, nan), RobotCommand::MoveTo(0.0, 0.0, 0.5),
      RobotCommand::MoveTo(0.0, 0.0, 0.0), RobotCommand::MoveTo(11.0, 0.0, 0.3),
      RobotCommand::Head(nan, 0.0),        RobotCommand::Head(0.0, -inf),
      RobotCommand::Head(1.6, 0.0),        RobotCommand::Head(0.0, 0.53),
  };
  for (const RobotCommand& c : bad) {
    const SendResult r = link->Send(c, 0);
    EXPECT_FALSE(r.queued);
    EXPECT_FALSE(r.reason.empty());
  }
  WaitFor([] { return false; }, 0.2);
  EXPECT_EQ(link->Stats().commands_rejected, static_cast<std::int64_t>(std::size(bad)));
  EXPECT_EQ(link->Stats().commands_written, 0);
  EXPECT_EQ(server_->Stats().nacks, 0);
  EXPECT_FALSE(server_->ModelState().has_target);
}

TEST_F(RobotLinkTest, CommandsBeyondTheRobotsAnnouncedLimitsAreRefusedLocally) {
  sim_options_.model.pan_max_rad = 0.5;  // a robot with a narrower head than the config says
  server_.reset();
  StartServer(0);
  auto link = Connect();
  const SendResult r = link->Send(RobotCommand::Head(1.0, 0.0), 0);
  EXPECT_FALSE(r.queued);
  EXPECT_THAT(r.reason, StartsWith("robot limits: out_of_range: pan 1"));
  EXPECT_TRUE(link->Send(RobotCommand::Head(0.4, 0.0), 0).queued);
}

TEST_F(RobotLinkTest, ReconnectsWhenTheRobotReturnsAndResendsTheLatestTargets) {
  auto link = Connect();
  ASSERT_TRUE(link->Send(RobotCommand::MoveTo(1.0, 0.0, 0.3), 0).queued);
  ASSERT_TRUE(WaitFor([&] { return server_->ModelState().has_target; }));
  // The robot goes away mid-run.
  server_.reset();
  ASSERT_TRUE(WaitFor([&] { return !link->connected(); }));
  // The estimator carries on: every Send returns at once, however long the robot is gone.
  double max_send_ms = 0.0;
  long blocked = 0;
  for (int i = 0; i < 200; ++i) {
    const core::Timestamp_ns t0 = SteadyNow_ns();
    const long switches_before = VoluntaryContextSwitches();
    ASSERT_TRUE(link->Send(RobotCommand::MoveTo(1.0 + 0.005 * i, 0.2, 0.3), t0).queued);
    ASSERT_TRUE(link->Send(RobotCommand::Head(0.3, 0.1), t0).queued);
    blocked += VoluntaryContextSwitches() - switches_before;
    max_send_ms = std::max(max_send_ms, 1e3 * SecondsSince(t0));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::cout << "[ measured ] slowest Send (two commands) while the robot was away: " << max_send_ms
            << " ms wall time (preemption included), blocked " << blocked << " times\n";
  EXPECT_EQ(blocked, 0);
  // It comes back on the same port; the link finds it and sends the latest targets again.
  StartServer(port_);
  const core::Timestamp_ns back_ns = SteadyNow_ns();
  ASSERT_TRUE(WaitFor([&] { return link->connected(); }));
  const double reconnect_s = SecondsSince(back_ns);
  // A speed figure, not asserted (timing belongs to benchmarks); the bounded wait above is the
  // check that it reconnects at all.
  std::cout << "[ measured ] reconnected " << reconnect_s << " s after the robot returned\n";
  ASSERT_TRUE(WaitFor([&] {
    const RobotModelState s = server_->ModelState();
    return s.has_target && s.pan_target_rad == 0.3;
  }));
  EXPECT_EQ(server_->ModelState().target_WE_m, Eigen::Vector2d(1.0 + 0.005 * 199, 0.2));
  const LinkStats stats = link->Stats();
  EXPECT_EQ(stats.connections, 2);
  EXPECT_EQ(stats.commands_resent, 0);  // both were still queued: sent, not resent
  EXPECT_GT(stats.commands_replaced, 300);
}

TEST_F(RobotLinkTest, AfterAReconnectTheLatestTargetIsResent) {
  auto link = Connect();
  ASSERT_TRUE(link->Send(RobotCommand::MoveTo(2.0, -1.0, 0.3), 0).queued);
  ASSERT_TRUE(WaitFor([&] { return link->Stats().commands_written == 1; }));
  server_.reset();  // the robot stops when its client goes; here the robot itself goes
  ASSERT_TRUE(WaitFor([&] { return !link->connected(); }));
  StartServer(port_);
  ASSERT_TRUE(WaitFor([&] { return server_->ModelState().has_target; }));
  EXPECT_EQ(server_->ModelState().target_WE_m, Eigen::Vector2d(2.0, -1.0));
  EXPECT_EQ(link->Stats().commands_resent, 1);
}

TEST_F(RobotLinkTest, AStopCancelsTheResend) {
  auto link = Connect();
  ASSERT_TRUE(link->Send(RobotCommand::MoveTo(2.0, -1.0, 0.3), 0).queued);
  ASSERT_TRUE(link->Send(RobotCommand::Stop(), 0).queued);  // e.g. tracking lost
  ASSERT_TRUE(
      WaitFor([&] { return link->Stats().acks >= 1 && !server_->ModelState().has_target; }));
  server_.reset();
  ASSERT_TRUE(WaitFor([&] { return !link->connected(); }));
  StartServer(port_);
  ASSERT_TRUE(WaitFor([&] { return link->connected(); }));
  WaitFor([] { return false; }, 0.2);
  EXPECT_FALSE(server_->ModelState().has_target);
  EXPECT_EQ(link->Stats().commands_resent, 0);
}

// Link and robot on one clock the test advances by whole state periods. The link heartbeats
// once per period, so each advance makes the link write exactly one heartbeat in the loop that
// first sees the new time: once it is written, that loop's estimator check has run too.
class RobotLinkClockTest : public RobotLinkTest {
 protected:
  void SetUp() override {
    link_options_.heartbeat_period_s = sim_options_.state_period_s;
    server_ = std::make_unique<RobotServer>(sim_options_, RobotAddress{"127.0.0.1", 0}, nullptr,
                                            clock_);
    server_->Start();
    port_ = server_->port();
  }
  std::unique_ptr<TcpRobotLink> ConnectOnTheClock() {
    LinkOptions o = link_options_;
    o.address = "tcp://127.0.0.1:" + std::to_string(port_);
    auto link = std::make_unique<TcpRobotLink>(o, PolicyCommandLimits(policy_), "test", clock_);
    EXPECT_TRUE(WaitFor([&] { return link->connected() && link->Stats().heartbeats_written > 0; }));
    return link;
  }
  // One state period later on both sides: the robot's state for the new instant has reached
  // the link, and the link has written its heartbeat for it.
  void AdvancePeriod(TcpRobotLink* link) {
    const std::int64_t heartbeats = link->Stats().heartbeats_written;
    clock_->Advance(sim_options_.state_period_s);
    const core::Timestamp_ns now_ns = clock_->Now_ns();
    ASSERT_TRUE(WaitFor([&] {
      const auto state = link->LatestState();
      return link->Stats().heartbeats_written > heartbeats && state && state->reported.t_ns == now_ns;
    })) << "the link or the robot did not see the advanced time";
  }
  int PeriodsIn(double t_s) const {
    return static_cast<int>(std::lround(t_s / sim_options_.state_period_s));
  }
  void DriveAtFullSpeedOnTheClock(TcpRobotLink* link) {
    ASSERT_TRUE(link->Send(RobotCommand::MoveTo(5.0, 0.0, 0.3), 0).queued);
    // 0.3 m/s at 0.5 m/s² is 0.6 s; a few periods more at most.
    for (int i = 0; i < PeriodsIn(1.0) && server_->ModelState().v_mps < 0.3; ++i) {
      link->KeepAlive();
      AdvancePeriod(link);
    }
    ASSERT_EQ(server_->ModelState().v_mps, 0.3);
  }
  // Advances the robot's clock by its braking time from 0.3 m/s (and a step), then waits
  // (bounded) for its model to show it standing.
  bool BrakesToAStandstillInItsBrakingTime() {
    clock_->Advance(0.3 / sim_options_.model.max_decel_mps2 + sim_options_.step_s);
    return WaitFor([&] { return !server_->ModelState().moving(); });
  }

  std::shared_ptr<test::ManualClock> clock_ = std::make_shared<test::ManualClock>();
};

// The paper's robot reports at 10 Hz or more; the simulator's 20 Hz reach the link, one state
// per period of the robot's clock, each stamped with its instant.
TEST_F(RobotLinkClockTest, AStateReachesTheLinkEveryStatePeriod) {
  auto link = ConnectOnTheClock();
  const std::int64_t before = link->Stats().states;
  const int periods = PeriodsIn(1.0);
  for (int i = 0; i < periods; ++i) AdvancePeriod(link.get());
  EXPECT_EQ(link->Stats().states - before, periods);
  EXPECT_GE(periods, 10);
  EXPECT_EQ(link->LatestState()->received_ns, clock_->Now_ns());  // on the link's clock
}

// Silent for exactly estimator_timeout_s: no stop; one period later the link has sent one.
TEST_F(RobotLinkClockTest, ASilentEstimatorMakesTheLinkStopTheRobotJustAfterTheTimeout) {
  link_options_.estimator_timeout_s = 4 * sim_options_.state_period_s;  // 0.2 s
  auto link = ConnectOnTheClock();
  ASSERT_TRUE(link->Send(RobotCommand::MoveTo(3.0, 0.0, 0.3), 0).queued);
  // Alive: a KeepAlive every period for half a second, no stop.
  for (int i = 0; i < PeriodsIn(0.5); ++i) {
    link->KeepAlive();
    AdvancePeriod(link.get());
  }
  EXPECT_EQ(link->Stats().estimator_stops, 0);
  EXPECT_TRUE(server_->ModelState().has_target);
  // Then the estimator hangs, right after its last KeepAlive.
  link->KeepAlive();
  for (int i = 0; i < PeriodsIn(link_options_.estimator_timeout_s); ++i) AdvancePeriod(link.get());
  EXPECT_EQ(link->Stats().estimator_stops, 0) << "stopped before the estimator timeout";
  EXPECT_TRUE(server_->ModelState().has_target);
  AdvancePeriod(link.get());
  EXPECT_EQ(link->Stats().estimator_stops, 1) << "no stop one period after the timeout";
  EXPECT_TRUE(WaitFor([&] { return !server_->ModelState().has_target; }));
}

// Shutdown sends a stop and returns once the robot acknowledged it: the robot has no target
// then, and brakes to a standstill in its braking time (0.3 s from 0.3 m/s).
TEST_F(RobotLinkClockTest, ShutdownStopsTheRobot) {
  auto link = ConnectOnTheClock();
  DriveAtFullSpeedOnTheClock(link.get());
  EXPECT_TRUE(link->Shutdown());  // the stop was acknowledged, so the robot executed it
  EXPECT_FALSE(server_->ModelState().has_target);
  EXPECT_TRUE(BrakesToAStandstillInItsBrakingTime());
  // Afterwards nothing more is accepted.
  EXPECT_FALSE(link->Send(RobotCommand::MoveTo(1.0, 0.0, 0.3), 0).queued);
}

TEST_F(RobotLinkClockTest, DestroyingTheLinkStopsTheRobotToo) {
  auto link = ConnectOnTheClock();
  DriveAtFullSpeedOnTheClock(link.get());
  const core::Timestamp_ns destroyed_ns = clock_->Now_ns();
  link.reset();
  // Without time passing on the robot's clock: not its heartbeat watchdog.
  ASSERT_TRUE(WaitFor([&] { return !server_->ModelState().has_target; }));
  EXPECT_EQ(clock_->Now_ns(), destroyed_ns);
  EXPECT_EQ(server_->Stats().heartbeat_stops, 0);
  EXPECT_TRUE(BrakesToAStandstillInItsBrakingTime());
}

TEST(RobotLinkWithoutRobot, SendNeverBlocksAndShutdownReturnsPromptly) {
  LinkOptions o;
  o.address = "tcp://127.0.0.1:" + std::to_string(FreePort());
  o.reconnect_min_s = 0.01;
  o.reconnect_max_s = 0.05;  // hammer the missing robot to make Send contend with the I/O thread
  // Far longer than anything else here: Shutdown must not wait for it without a connection,
  // which a bound of half of it tells apart without measuring a tight window.
  o.shutdown_timeout_s = 10.0;
  TcpRobotLink link(o, PolicyCommandLimits(PolicyOptions()), "test");
  double max_ms = 0.0;
  constexpr int kSends = 20000;
  const long switches_before = VoluntaryContextSwitches();
  for (int i = 0; i < kSends; ++i) {
    const core::Timestamp_ns t0 = SteadyNow_ns();
    const RobotCommand c =
        i % 3 == 0 ? RobotCommand::Head(0.0, 0.0) : RobotCommand::MoveTo(0.0001 * i, 0.0, 0.3);
    ASSERT_TRUE(link.Send(c, t0).queued);
    max_ms = std::max(max_ms, 1e3 * SecondsSince(t0));
  }
  const long blocked = VoluntaryContextSwitches() - switches_before;
  std::cout << "[ measured ] " << kSends << " Sends without a robot: slowest " << max_ms
            << " ms wall time (preemption included), blocked " << blocked << " times\n";
  // Wait-free: not once did a Send give up the CPU (no lock, no blocking call).
  EXPECT_EQ(blocked, 0);
  const LinkStats stats = link.Stats();
  EXPECT_FALSE(stats.connected);
  EXPECT_GT(stats.connect_failures, 0);
  // All but the latest move and head were replaced; those two may sit in the mailboxes or in
  // the I/O thread's pending slots (then the ones those replaced are still uncounted too).
  EXPECT_GE(stats.commands_replaced, kSends - 4);
  EXPECT_LE(stats.commands_replaced, kSends - 2);
  const core::Timestamp_ns start_ns = SteadyNow_ns();
  EXPECT_FALSE(link.Shutdown());  // nobody to acknowledge
  EXPECT_LT(SecondsSince(start_ns), 0.5 * o.shutdown_timeout_s) << "Shutdown waited for an ack";
}

}  // namespace
}  // namespace mimic::robot
