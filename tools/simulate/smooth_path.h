#pragma once
// A scalar function of time through timed knots: degree-7 Hermite segments matching value,
// velocity, acceleration (zero) and jerk (zero) at each knot, so the path is C3 — position,
// velocity, acceleration and jerk continuous. Continuous acceleration is what the inertial
// data need to agree with the images; continuous jerk keeps the walking gait (whose amplitude
// follows the speed, see motion.h) C2 as well. All derivatives are analytic. Between two knots
// that both have zero velocity the segment is the minimum-snap profile
// 35s^4 - 84s^5 + 70s^6 - 20s^7, a smooth point-to-point motion like a person's.

#include <vector>

namespace mimic::tools::simulate {

// Value and time derivatives at an instant.
struct PathSample {
  double value = 0.0;
  double d1 = 0.0;  // per second
  double d2 = 0.0;  // per second^2
  double d3 = 0.0;  // per second^3
};

class SmoothPath {
 public:
  struct Knot {
    double t_s = 0.0;
    double value = 0.0;
    double velocity = 0.0;  // acceleration and jerk at every knot are zero
  };

  // Knots with strictly increasing times (CHECKed); at least one. Before the first knot and
  // after the last the path holds still at their values (their velocities must then be zero
  // for continuity, which KnotVelocities ensures).
  explicit SmoothPath(const std::vector<Knot>& knots);

  PathSample Evaluate(double t_s) const;

 private:
  static constexpr int kCoefficients = 8;
  struct Segment {
    double t0_s = 0.0;
    double duration_s = 1.0;
    double c[kCoefficients] = {};  // value = sum c[k] s^k with s = (t - t0) / duration
  };
  std::vector<double> starts_s_;
  std::vector<Segment> segments_;
  double first_value_ = 0.0;
  double last_value_ = 0.0;
  double last_t_s_ = 0.0;
};

// Knot velocities for values at times: zero at the first and last knot, where `stop` is set,
// and where the value is a local extremum or flat (so the path does not overshoot a knot);
// elsewhere the slope of the neighbours, (x[i+1] - x[i-1]) / (t[i+1] - t[i-1]), limited to
// three times the smaller neighbouring secant (Fritsch and Carlson's bound).
std::vector<double> KnotVelocities(const std::vector<double>& t_s, const std::vector<double>& values,
                                   const std::vector<bool>& stop);

// The path through values at times (strictly increasing), stopping where `stop` is set, with
// the knot velocities of KnotVelocities.
SmoothPath PathThroughKnots(const std::vector<double>& t_s, const std::vector<double>& values,
                            const std::vector<bool>& stop);

// One channel (`member`) of timed waypoints, any struct with t_s and stop (the user's, the
// occluder's).
template <typename Waypoint>
SmoothPath PathThroughWaypoints(const std::vector<Waypoint>& waypoints, double Waypoint::*member) {
  std::vector<double> t_s, values;
  std::vector<bool> stop;
  for (const Waypoint& w : waypoints) {
    t_s.push_back(w.t_s);
    values.push_back(w.*member);
    stop.push_back(w.stop);
  }
  return PathThroughKnots(t_s, values, stop);
}

}  // namespace mimic::tools::simulate
