// The robot's path against the user's in time (tools/robot_path/timed_comparison.h): a robot
// that drives the user's path exactly 1.5 s late has that lag found and is 0 m off at it, while
// at the same moment it is as far off as the user moved in those 1.5 s.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "tools/robot_path/timed_comparison.h"

namespace mimic::tools::robot_path {
namespace {

constexpr core::Timestamp_ns kSecond = 1000000000;

// The user walks 0.2 m/s along x^WE for 10 s after standing 2 s, sampled at 200 Hz.
TimedPath2 UserWalk() {
  TimedPath2 path;
  for (int k = 0; k <= 2400; ++k) {
    const core::Timestamp_ns t_ns = k * kSecond / 200;
    const double t_s = core::NanosecondsToSeconds(t_ns);
    path.push_back({t_ns, Eigen::Vector2d(0.2 * std::clamp(t_s - 2.0, 0.0, 10.0), 0.0)});
  }
  return path;
}

TEST(RobotPathTimed, PositionAtInterpolatesAndHoldsTheEnds) {
  const TimedPath2 user = UserWalk();
  EXPECT_NEAR(PositionAt(user, 5 * kSecond + kSecond / 400).x(), 0.2 * 3.0025, 1e-12);
  EXPECT_EQ(PositionAt(user, -kSecond), user.front().p_WE_m);
  EXPECT_EQ(PositionAt(user, 100 * kSecond), user.back().p_WE_m);
}

TEST(RobotPathTimed, ARobotDrivingTheUsersPathLateHasItsLagFound) {
  const TimedPath2 user = UserWalk();
  constexpr double kLag_s = 1.5;
  TimedPath2 robot;  // logged at 20 Hz
  for (int k = 0; k <= 240; ++k) {
    const core::Timestamp_ns t_ns = k * kSecond / 20;
    robot.push_back({t_ns, PositionAt(user, t_ns - core::SecondsToNanoseconds(kLag_s))});
  }
  const TimedComparison c = CompareInTime(robot, user);
  EXPECT_EQ(c.samples, 241);
  EXPECT_NEAR(c.lag_s, kLag_s, 1e-9);
  EXPECT_NEAR(c.mean_at_lag_m, 0.0, 1e-9);
  // While both move the robot is 0.2 m/s x 1.5 s = 0.3 m behind.
  EXPECT_NEAR(c.max_m, 0.3, 1e-9);
  EXPECT_GT(c.mean_m, 0.2);
}

TEST(RobotPathTimed, RefusesPathsThatDoNotOverlapInTime) {
  const TimedPath2 user = UserWalk();
  const TimedPath2 robot = {{100 * kSecond, Eigen::Vector2d::Zero()}};
  EXPECT_THROW(CompareInTime(robot, user), core::Error);
  EXPECT_THROW(CompareInTime({}, user), core::Error);
  EXPECT_THROW(CompareInTime(user, user, LagSearchOptions{1.0, 0.0}), core::Error);
}

}  // namespace
}  // namespace mimic::tools::robot_path
