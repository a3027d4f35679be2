// The simulated robot against kinematic truth: a differential base that cannot move sideways,
// with speed and acceleration limits, and a rate-limited pan/tilt head.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "robot/robot_model.h"

namespace mimic::robot {
namespace {

constexpr double kDt_s = 0.01;  // mimic_robot_sim's step
constexpr double kPi = 3.14159265358979323846;
// Floating-point slack on "never exceeds" checks.
constexpr double kEps = 1e-9;

// Steps `model` until `done` or `max_s`, checking the kinematic limits at every step. Returns
// the simulated time taken.
template <typename Done>
double RunChecked(RobotModel* model, double max_s, Done done) {
  const RobotModelOptions& o = model->options();
  double t_s = 0.0;
  while (t_s < max_s && !done(model->state())) {
    const RobotModelState before = model->state();
    model->Step(kDt_s);
    t_s += kDt_s;
    const RobotModelState& after = model->state();
    // Never sideways: the step's displacement lies along the heading it began with.
    const Eigen::Vector2d step_m = after.p_WE_m - before.p_WE_m;
    const Eigen::Vector2d left(-std::sin(before.yaw_rad), std::cos(before.yaw_rad));
    const Eigen::Vector2d forward(std::cos(before.yaw_rad), std::sin(before.yaw_rad));
    EXPECT_NEAR(step_m.dot(left), 0.0, kEps) << "t " << t_s;
    EXPECT_GE(step_m.dot(forward), -kEps) << "never backwards, t " << t_s;
    // Speed, acceleration, turn rate and angular acceleration limits.
    EXPECT_LE(after.v_mps, o.max_speed_mps + kEps) << "t " << t_s;
    EXPECT_GE(after.v_mps, 0.0);
    const double accel_mps2 = (after.v_mps - before.v_mps) / kDt_s;
    EXPECT_LE(accel_mps2, o.max_accel_mps2 + kEps) << "t " << t_s;
    EXPECT_GE(accel_mps2, -o.max_decel_mps2 - kEps) << "t " << t_s;
    EXPECT_LE(std::abs(after.omega_radps), o.max_turn_rate_radps + kEps) << "t " << t_s;
    EXPECT_LE(std::abs(after.omega_radps - before.omega_radps) / kDt_s,
              o.max_turn_accel_radps2 + kEps);
    // Head: within its range and its rate.
    EXPECT_LE(std::abs(after.pan_rad - before.pan_rad), o.head_max_rate_radps * kDt_s + kEps);
    EXPECT_LE(std::abs(after.tilt_rad - before.tilt_rad), o.head_max_rate_radps * kDt_s + kEps);
    EXPECT_GE(after.pan_rad, o.pan_min_rad - kEps);
    EXPECT_LE(after.pan_rad, o.pan_max_rad + kEps);
    EXPECT_GE(after.tilt_rad, o.tilt_min_rad - kEps);
    EXPECT_LE(after.tilt_rad, o.tilt_max_rad + kEps);
  }
  return t_s;
}

bool AtRest(const RobotModelState& s) { return !s.has_target && !s.moving(); }

TEST(RobotModel, ReachesATargetAheadAndComesToRest) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(2.0, 0.0), 0.3);
  double max_v = 0.0;
  const double t_s = RunChecked(&model, 20.0, [&](const RobotModelState& s) {
    max_v = std::max(max_v, s.v_mps);
    return AtRest(s);
  });
  EXPECT_LT(t_s, 20.0);
  EXPECT_NEAR(max_v, 0.3, 1e-9);  // it does drive at the limit
  // 2 m at 0.3 m/s plus ramps: about 7.3 s, and not much more.
  EXPECT_GT(t_s, 2.0 / 0.3);
  EXPECT_LT(t_s, 2.0 / 0.3 + 2.0);
  EXPECT_LE((model.state().p_WE_m - Eigen::Vector2d(2.0, 0.0)).norm(),
            model.options().arrival_tolerance_m);
  EXPECT_EQ(model.state().mode, BaseMode::kIdle);
}

// A measured pose (mimic_ros_bridge's odometry) replaces the model's; the model then drives
// from there. A base that slipped back 0.5 m along its way still reaches the target.
TEST(RobotModel, AMeasuredPoseReplacesTheDeadReckonedOneAndTheTargetIsStillReached) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(2.0, 0.0), 0.3);
  RunChecked(&model, 20.0, [](const RobotModelState& s) { return s.p_WE_m.x() > 1.0; });
  const RobotModelState before = model.state();
  model.SetPose(Eigen::Vector2d(before.p_WE_m.x() - 0.5, 0.0), 2.0 * kPi);  // yaw wraps to 0
  EXPECT_EQ(model.state().p_WE_m.x(), before.p_WE_m.x() - 0.5);
  EXPECT_NEAR(model.state().yaw_rad, 0.0, kEps);
  EXPECT_EQ(model.state().v_mps, before.v_mps);  // the velocities and the target stay
  EXPECT_TRUE(model.state().has_target);
  model.SetPose(Eigen::Vector2d(std::nan(""), 0.0), 0.0);  // not finite: ignored
  EXPECT_EQ(model.state().p_WE_m.x(), before.p_WE_m.x() - 0.5);
  RunChecked(&model, 20.0, AtRest);
  EXPECT_LE((model.state().p_WE_m - Eigen::Vector2d(2.0, 0.0)).norm(),
            model.options().arrival_tolerance_m);
}

TEST(RobotModel, ALateralTargetMakesItTurnOnTheSpotFirst) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(0.0, 1.0), 0.3);  // straight to the left: cannot slide there
  // While it turns it does not leave its spot.
  double moved_while_turning_m = 0.0;
  RunChecked(&model, 5.0, [&](const RobotModelState& s) {
    if (s.mode == BaseMode::kTurning)
      moved_while_turning_m = std::max(moved_while_turning_m, s.p_WE_m.norm());
    return s.mode == BaseMode::kDriving;
  });
  EXPECT_EQ(model.state().mode, BaseMode::kDriving);
  EXPECT_EQ(moved_while_turning_m, 0.0);
  EXPECT_NEAR(model.state().yaw_rad, kPi / 2.0, model.options().heading_tolerance_rad);
  RunChecked(&model, 20.0, AtRest);
  EXPECT_LE((model.state().p_WE_m - Eigen::Vector2d(0.0, 1.0)).norm(),
            model.options().arrival_tolerance_m);
}

TEST(RobotModel, ATargetBehindIsReachedByTurningAround) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(-1.0, 0.0), 0.3);
  RunChecked(&model, 20.0, AtRest);
  EXPECT_LE((model.state().p_WE_m - Eigen::Vector2d(-1.0, 0.0)).norm(),
            model.options().arrival_tolerance_m);
  EXPECT_NEAR(std::abs(model.state().yaw_rad), kPi, 0.1);
}

TEST(RobotModel, ASlowerMoveIsDrivenAtItsOwnSpeed) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(1.0, 0.0), 0.15);
  double max_v = 0.0;
  RunChecked(&model, 20.0, [&](const RobotModelState& s) {
    max_v = std::max(max_v, s.v_mps);
    return AtRest(s);
  });
  EXPECT_NEAR(max_v, 0.15, 1e-9);
}

TEST(RobotModel, SpeedAboveTheLimitIsClampedByTheModelItself) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(3.0, 0.0), 5.0);  // the server refuses this; the model clamps too
  double max_v = 0.0;
  RunChecked(&model, 20.0, [&](const RobotModelState& s) {
    max_v = std::max(max_v, s.v_mps);
    return AtRest(s);
  });
  EXPECT_LE(max_v, 0.3 + kEps);
}

TEST(RobotModel, StopBrakesWithinTheDecelerationLimit) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(5.0, 0.0), 0.3);
  RunChecked(&model, 5.0, [](const RobotModelState& s) { return s.v_mps >= 0.3; });
  ASSERT_NEAR(model.state().v_mps, 0.3, 1e-9);
  const Eigen::Vector2d at_stop_m = model.state().p_WE_m;
  model.Stop();
  const double t_s = RunChecked(&model, 2.0, [](const RobotModelState& s) { return !s.moving(); });
  // v / a_max = 0.3 s to standstill, covering v^2 / (2 a) = 4.5 cm.
  EXPECT_NEAR(t_s, 0.3 / model.options().max_decel_mps2, kDt_s + kEps);
  EXPECT_NEAR((model.state().p_WE_m - at_stop_m).norm(),
              0.3 * 0.3 / (2.0 * model.options().max_decel_mps2), 0.005);
  EXPECT_EQ(model.state().mode, BaseMode::kIdle);
  EXPECT_FALSE(model.state().has_target);
}

TEST(RobotModel, ANewTargetFarOffTheHeadingMeansBrakeThenTurn) {
  RobotModel model{RobotModelOptions()};
  model.MoveTo(Eigen::Vector2d(5.0, 0.0), 0.3);
  RunChecked(&model, 5.0, [](const RobotModelState& s) { return s.v_mps >= 0.3; });
  const Eigen::Vector2d p_m = model.state().p_WE_m;
  model.MoveTo(p_m + Eigen::Vector2d(0.0, -1.0), 0.3);  // now to its right
  // It must not turn while still rolling: the speed reaches zero first.
  const double yaw_before_rad = model.state().yaw_rad;
  bool turned_while_rolling = false;
  bool braked_to_zero = false;
  RunChecked(&model, 3.0, [&](const RobotModelState& s) {
    if (s.mode == BaseMode::kTurning && s.v_mps > 0.0 && s.yaw_rad != yaw_before_rad)
      turned_while_rolling = true;
    if (s.mode == BaseMode::kTurning && s.v_mps == 0.0) braked_to_zero = true;
    return s.mode == BaseMode::kDriving && std::abs(s.yaw_rad) > 1.0;
  });
  EXPECT_TRUE(braked_to_zero);
  EXPECT_FALSE(turned_while_rolling);
  RunChecked(&model, 20.0, AtRest);
  EXPECT_LE((model.state().p_WE_m - (p_m + Eigen::Vector2d(0.0, -1.0))).norm(), 0.1);
}

TEST(RobotModel, HeadMovesAtItsRateLimitAndHoldsOnStop) {
  RobotModel model{RobotModelOptions()};
  model.SetHead(1.0, -0.4);
  double t_s = RunChecked(&model, 5.0, [](const RobotModelState& s) { return s.pan_rad == 1.0; });
  EXPECT_NEAR(t_s, 1.0 / model.options().head_max_rate_radps, kDt_s + kEps);
  EXPECT_EQ(model.state().tilt_rad, -0.4);
  model.SetHead(-1.0, 0.4);
  RunChecked(&model, 0.5, [](const RobotModelState&) { return false; });
  const double held_pan_rad = model.state().pan_rad;
  model.Stop();
  RunChecked(&model, 0.5, [](const RobotModelState&) { return false; });
  EXPECT_EQ(model.state().pan_rad, held_pan_rad);
  // Out-of-range targets (refused by the server) are clamped by the model itself.
  model.SetHead(3.0, -3.0);
  RunChecked(&model, 5.0, [](const RobotModelState&) { return false; });
  EXPECT_EQ(model.state().pan_rad, model.options().pan_max_rad);
  EXPECT_EQ(model.state().tilt_rad, model.options().tilt_min_rad);
}

TEST(RobotModel, LimitsAreWhatItAnnounces) {
  const RobotModelOptions o;
  const CommandLimits l = RobotModel(o).limits();
  EXPECT_EQ(l.max_speed_mps, 0.3);
  EXPECT_EQ(l.pan_min_rad, o.pan_min_rad);
  EXPECT_EQ(l.tilt_max_rad, o.tilt_max_rad);
  EXPECT_EQ(l.max_target_abs_m, o.max_target_abs_m);
}

TEST(RobotModel, WrapAngle) {
  EXPECT_NEAR(WrapAngle_rad(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(WrapAngle_rad(-3.0 * kPi / 2.0), kPi / 2.0, 1e-12);
  EXPECT_NEAR(WrapAngle_rad(-kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle_rad(0.25), 0.25, 1e-15);
}

}  // namespace
}  // namespace mimic::robot
