#include "tools/simulate/smooth_path.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

namespace mimic::tools::simulate {

namespace {

constexpr double kMaxSecantRatio = 3.0;

// In s = (t - t0)/T with value p0, velocity v0 and zero acceleration and jerk at s = 0:
// c0 = p0, c1 = T v0, c2 = c3 = 0. With P = p1 - c0 - c1 and V = T v1 - c1, the conditions
// at s = 1 (value P, slope V, zero second and third derivative) are
//   [ 1  1   1   1 ] [c4]   [P]
//   [ 4  5   6   7 ] [c5] = [V]
//   [12 20  30  42 ] [c6]   [0]
//   [24 60 120 210 ] [c7]   [0]
// whose inverse's first two columns give the coefficients below.
constexpr double kP[4] = {35.0, -84.0, 70.0, -20.0};
constexpr double kV[4] = {-15.0, 39.0, -34.0, 10.0};
constexpr int kFirstFreeCoefficient = 4;

// Taylor coefficients -> derivatives: p''= 2! * (p''/2!), p''' = 3! * (p'''/3!).
constexpr double kSecondFactorial = 2.0;
constexpr double kThirdFactorial = 6.0;

}  // namespace

SmoothPath::SmoothPath(const std::vector<Knot>& knots) {
  CHECK(!knots.empty());
  first_value_ = knots.front().value;
  last_value_ = knots.back().value;
  last_t_s_ = knots.back().t_s;
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const Knot& a = knots[i];
    const Knot& b = knots[i + 1];
    CHECK_GT(b.t_s, a.t_s) << "knot times must increase strictly";
    Segment s;
    s.t0_s = a.t_s;
    s.duration_s = b.t_s - a.t_s;
    s.c[0] = a.value;
    s.c[1] = s.duration_s * a.velocity;
    const double P = b.value - s.c[0] - s.c[1];
    const double V = s.duration_s * b.velocity - s.c[1];
    for (int k = 0; k < kCoefficients - kFirstFreeCoefficient; ++k) {
      s.c[kFirstFreeCoefficient + k] = kP[k] * P + kV[k] * V;
    }
    starts_s_.push_back(s.t0_s);
    segments_.push_back(s);
  }
}

PathSample SmoothPath::Evaluate(double t_s) const {
  PathSample out;
  if (segments_.empty() || t_s <= starts_s_.front()) {
    out.value = first_value_;
    return out;
  }
  if (t_s >= last_t_s_) {
    out.value = last_value_;
    return out;
  }
  const size_t i = static_cast<size_t>(std::upper_bound(starts_s_.begin(), starts_s_.end(), t_s) -
                                       starts_s_.begin()) - 1;
  const Segment& seg = segments_[i];
  const double inv_T = 1.0 / seg.duration_s;
  const double s = (t_s - seg.t0_s) * inv_T;
  // Horner's scheme extended to the Taylor coefficients p, p', p''/2!, p'''/3! at s.
  double p = 0.0, d1 = 0.0, d2 = 0.0, d3 = 0.0;
  for (int k = kCoefficients - 1; k >= 0; --k) {
    d3 = d3 * s + d2;
    d2 = d2 * s + d1;
    d1 = d1 * s + p;
    p = p * s + seg.c[k];
  }
  out.value = p;
  out.d1 = d1 * inv_T;
  out.d2 = kSecondFactorial * d2 * inv_T * inv_T;
  out.d3 = kThirdFactorial * d3 * inv_T * inv_T * inv_T;
  return out;
}

std::vector<double> KnotVelocities(const std::vector<double>& t_s, const std::vector<double>& values,
                                   const std::vector<bool>& stop) {
  CHECK_EQ(t_s.size(), values.size());
  CHECK_EQ(t_s.size(), stop.size());
  std::vector<double> v(values.size(), 0.0);
  for (size_t i = 1; i + 1 < values.size(); ++i) {
    if (stop[i]) continue;
    const double before = values[i] - values[i - 1];
    const double after = values[i + 1] - values[i];
    if (before * after <= 0.0) continue;  // an extremum or a flat: stop there, no overshoot
    const double slope = (values[i + 1] - values[i - 1]) / (t_s[i + 1] - t_s[i - 1]);
    const double limit = kMaxSecantRatio * std::min(std::abs(before / (t_s[i] - t_s[i - 1])),
                                                    std::abs(after / (t_s[i + 1] - t_s[i])));
    v[i] = std::clamp(slope, -limit, limit);
  }
  return v;
}

SmoothPath PathThroughKnots(const std::vector<double>& t_s, const std::vector<double>& values,
                            const std::vector<bool>& stop) {
  const std::vector<double> velocities = KnotVelocities(t_s, values, stop);
  std::vector<SmoothPath::Knot> knots;
  for (size_t i = 0; i < t_s.size(); ++i) knots.push_back({t_s[i], values[i], velocities[i]});
  return SmoothPath(knots);
}

}  // namespace mimic::tools::simulate
