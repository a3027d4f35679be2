#include "tools/robot_path/timed_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace mimic::tools::robot_path {

Eigen::Vector2d PositionAt(const TimedPath2& path, core::Timestamp_ns t_ns) {
  const auto after = std::lower_bound(path.begin(), path.end(), t_ns,
                                      [](const TimedPoint& p, core::Timestamp_ns t) { return p.t_ns < t; });
  if (after == path.begin()) return path.front().p_WE_m;
  if (after == path.end()) return path.back().p_WE_m;
  const TimedPoint& a = *(after - 1);
  const TimedPoint& b = *after;
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return a.p_WE_m + f * (b.p_WE_m - a.p_WE_m);
}

namespace {

// Mean (and max) of |robot(t) − user(t − delay)| over the robot's positions in the user's span.
struct Distances {
  int samples = 0;
  double mean_m = 0.0;
  double max_m = 0.0;
};

Distances DistancesAt(const TimedPath2& robot, const TimedPath2& user, core::Timestamp_ns delay_ns) {
  Distances d;
  for (const TimedPoint& r : robot) {
    if (r.t_ns < user.front().t_ns || r.t_ns > user.back().t_ns) continue;
    const double distance = (r.p_WE_m - PositionAt(user, r.t_ns - delay_ns)).norm();
    d.mean_m += distance;
    d.max_m = std::max(d.max_m, distance);
    ++d.samples;
  }
  if (d.samples > 0) d.mean_m /= d.samples;
  return d;
}

}  // namespace

TimedComparison CompareInTime(const TimedPath2& robot, const TimedPath2& user_truth,
                              const LagSearchOptions& options) {
  if (robot.empty() || user_truth.empty()) throw core::Error("timed comparison needs two non-empty paths");
  if (!(options.step_s > 0.0) || !(options.max_lag_s >= 0.0)) {
    throw core::Error("timed comparison: the lag step must be positive and the largest lag not negative");
  }
  const Distances now = DistancesAt(robot, user_truth, 0);
  if (now.samples == 0) {
    throw core::Error("no robot position lies within the user's time span (is the steady-clock offset right?)");
  }
  TimedComparison c;
  c.samples = now.samples;
  c.mean_m = now.mean_m;
  c.max_m = now.max_m;
  c.mean_at_lag_m = now.mean_m;
  const int steps = static_cast<int>(std::floor(options.max_lag_s / options.step_s + 0.5));
  for (int k = 1; k <= steps; ++k) {
    const double lag_s = k * options.step_s;
    const Distances d = DistancesAt(robot, user_truth, core::SecondsToNanoseconds(lag_s));
    if (d.mean_m < c.mean_at_lag_m) {
      c.mean_at_lag_m = d.mean_m;
      c.lag_s = lag_s;
    }
  }
  return c;
}

}  // namespace mimic::tools::robot_path
