// The motion model's analytic derivatives agree with numerical ones, the path is C2, and the
// sensors' frames are what docs/design.md says.

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/smooth_path.h"

namespace mimic::tools::simulate {
namespace {

constexpr double kDeg = M_PI / 180.0;

MotionOptions WalkingMotion() {
  MotionOptions m;
  auto w = [](double t, double x, double z, double yaw_deg, double pitch_deg, bool stop = true) {
    WaypointOptions p;
    p.t_s = t;
    p.x_m = x;
    p.z_m = z;
    p.yaw_rad = yaw_deg * kDeg;
    p.pitch_rad = pitch_deg * kDeg;
    p.stop = stop;
    return p;
  };
  m.waypoints = {w(0, 0.2, 0, 0, 0), w(2, 0.2, 0, 30, -10), w(4.5, -0.5, 1.0, -20, 5, false),
                 w(6, -1.0, 1.5, 10, 0, false), w(8, 0.0, 0.0, 0, 0)};
  m.waypoints[2].roll_rad = 5 * kDeg;
  return m;
}

TEST(SimulateSmoothPath, MinimumSnapBetweenStopsAndSmoothThroughPassingKnots) {
  const SmoothPath path({{0.0, 0.0, 0.0}, {2.0, 1.0, 0.0}});
  EXPECT_DOUBLE_EQ(path.Evaluate(1.0).value, 0.5);
  EXPECT_NEAR(path.Evaluate(1.0).d1, 2.1875 / 2.0, 1e-12);  // minimum-snap peak speed 35/16 D / T
  // Jerk continuous through a passing knot.
  const SmoothPath passing({{0.0, 0.0, 0.0}, {1.0, 1.0, 1.5}, {2.0, 3.0, 0.0}});
  EXPECT_NEAR(passing.Evaluate(1.0 - 1e-9).d3, passing.Evaluate(1.0 + 1e-9).d3, 1e-5);
  EXPECT_NEAR(passing.Evaluate(1.0 - 1e-9).d2, 0.0, 1e-6);
  EXPECT_NEAR(passing.Evaluate(1.0).d1, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(path.Evaluate(-1.0).value, 0.0);
  EXPECT_DOUBLE_EQ(path.Evaluate(3.0).value, 1.0);
  EXPECT_EQ(path.Evaluate(3.0).d1, 0.0);
  const std::vector<double> v = KnotVelocities({0, 1, 2, 3}, {0, 1, 2, 2}, {true, false, false, true});
  EXPECT_DOUBLE_EQ(v[1], 1.0);  // neighbour slope
  EXPECT_DOUBLE_EQ(v[2], 0.0);  // flat after it: no overshoot
  EXPECT_DOUBLE_EQ(v[0], 0.0);
}

TEST(SimulateMotion, AnalyticDerivativesMatchNumericalOnes) {
  const MotionModel motion(WalkingMotion());
  const double h = 1e-5;
  for (double t = 0.05; t < 8.0; t += 0.173) {
    const InterfaceState s = motion.StateAt(t);
    const InterfaceState before = motion.StateAt(t - h), after = motion.StateAt(t + h);
    EXPECT_TRUE(((after.p_WI_m - before.p_WI_m) / (2 * h)).isApprox(s.v_W_mps, 1e-6)) << t;
    EXPECT_LT(((after.v_W_mps - before.v_W_mps) / (2 * h) - s.a_W_mps2).norm(), 1e-5) << t;
    // dR/dt R^T = [w]x.
    const Eigen::Matrix3d dR = (after.R_WI - before.R_WI) / (2 * h);
    const Eigen::Matrix3d W = dR * s.R_WI.transpose();
    EXPECT_LT((Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0)) - s.w_W_radps).norm(), 1e-6) << t;
    EXPECT_TRUE((s.R_WI.transpose() * s.R_WI).isIdentity(1e-12));
  }
}

TEST(SimulateMotion, AccelerationIsContinuousAtTheWaypoints) {
  const MotionOptions options = WalkingMotion();
  const MotionModel motion(options);
  for (const WaypointOptions& w : options.waypoints) {
    const InterfaceState before = motion.StateAt(w.t_s - 1e-9), after = motion.StateAt(w.t_s + 1e-9);
    EXPECT_LT((before.a_W_mps2 - after.a_W_mps2).norm(), 1e-6) << w.t_s;
    EXPECT_LT((before.w_W_radps - after.w_W_radps).norm(), 1e-6) << w.t_s;
    EXPECT_LT((before.v_W_mps - after.v_W_mps).norm(), 1e-6) << w.t_s;
  }
}

TEST(SimulateMotion, TheInterfaceIsOnTheRightShoulderAndLooksWhereTheWaypointsSay) {
  MotionOptions options;
  WaypointOptions w;
  w.x_m = 1.0;
  w.z_m = 2.0;
  w.yaw_rad = 90 * kDeg;  // facing +x (the user's start-left)
  w.pitch_rad = 20 * kDeg;
  options.waypoints = {w};
  const InterfaceState s = MotionModel(options).StateAt(0.0);
  // Facing +x, the right shoulder points to +z.
  EXPECT_TRUE(s.p_WI_m.isApprox(Eigen::Vector3d(1.0, 0.0, 2.2), 1e-12));
  const core::YawPitch yp = core::YawPitchOf(Eigen::Quaterniond(s.R_WI));
  EXPECT_NEAR(yp.yaw_rad, 90 * kDeg, 1e-12);
  EXPECT_NEAR(yp.pitch_rad, 20 * kDeg, 1e-12);
}

TEST(SimulateMotion, TheGaitBobsOnlyWhileWalking) {
  const MotionOptions options = WalkingMotion();
  const MotionModel motion(options);
  EXPECT_EQ(motion.GaitEnvelope(1.0), 0.0);  // turning on the spot
  EXPECT_GT(motion.GaitEnvelope(3.3), 0.5);  // walking
  // While standing the interface height stays exactly at the shoulder's.
  EXPECT_DOUBLE_EQ(motion.StateAt(1.0).p_WI_m.y(), 0.0);
  double highest = -1.0, lowest = 1.0;
  for (double t = 2.5; t < 5.5; t += 0.01) {
    highest = std::max(highest, motion.StateAt(t).p_WI_m.y());
    lowest = std::min(lowest, motion.StateAt(t).p_WI_m.y());
  }
  EXPECT_GT(highest - lowest, options.gait.bob_amplitude_m);
  EXPECT_LT(highest - lowest, 2.0 * options.gait.bob_amplitude_m + 1e-9);
}

}  // namespace
}  // namespace mimic::tools::simulate
