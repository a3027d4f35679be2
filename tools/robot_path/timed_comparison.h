#pragma once
// The robot's path against the user's in time, not only in shape: DeviationOf (path_report.h)
// is geometric, so a robot that drives the user's path a second late scores as well as one on
// time. Here each logged robot position is compared with the user's true position (mapped into
// WE) at the same moment, both on the dataset's clock: the robot's steady-clock stamps less the
// run's `realtime_steady_minus_sensor_ns` (summary.json of a --realtime run; robot and
// teleoperation on one host, one steady clock). And the robot's lag: the delay s of the user's
// path (the user at t − s) that brings the two closest on average.

#include <Eigen/Core>
#include <vector>

#include "core/time.h"

namespace mimic::tools::robot_path {

struct TimedPoint {
  core::Timestamp_ns t_ns = 0;  // the dataset's clock
  Eigen::Vector2d p_WE_m = Eigen::Vector2d::Zero();
};
using TimedPath2 = std::vector<TimedPoint>;  // by time

struct LagSearchOptions {
  double max_lag_s = 10.0;  // delays tried: 0, step, ..., max [s] (the policy lags by seconds)
  double step_s = 0.01;
};

struct TimedComparison {
  int samples = 0;            // robot positions within the user's time span
  double mean_m = 0.0;        // |robot(t) − user(t)|, mean and max
  double max_m = 0.0;
  double lag_s = 0.0;         // the delay s minimizing the mean of |robot(t) − user(t − s)|
  double mean_at_lag_m = 0.0;
};

// The user's position at `t_ns`, linear between the samples (the first or last outside them).
// `path` non-empty.
Eigen::Vector2d PositionAt(const TimedPath2& path, core::Timestamp_ns t_ns);

// Throws core::Error when either path is empty or no robot position lies in the user's span,
// or when the options are not positive.
TimedComparison CompareInTime(const TimedPath2& robot, const TimedPath2& user_truth,
                              const LagSearchOptions& options = {});

}  // namespace mimic::tools::robot_path
