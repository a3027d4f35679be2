#include "tools/simulate/motion.h"

#include <cmath>

namespace mimic::tools::simulate {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// Sway and roll repeat once per stride, two steps.
constexpr double kStrideOverStepFrequency = 0.5;

// A * e(t) * sin(k t) and its first two derivatives, from the envelope e and its derivatives.
struct Oscillation {
  double value = 0.0, d1 = 0.0, d2 = 0.0;
};
Oscillation Modulated(double amplitude, const PathSample& e, double k_radps, double t_s) {
  const double s = std::sin(k_radps * t_s), c = std::cos(k_radps * t_s);
  Oscillation o;
  o.value = amplitude * e.value * s;
  o.d1 = amplitude * (e.d1 * s + e.value * k_radps * c);
  o.d2 = amplitude * (e.d2 * s + 2.0 * e.d1 * k_radps * c - e.value * k_radps * k_radps * s);
  return o;
}

Eigen::Matrix3d RotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d RotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d RotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

MotionModel::MotionModel(const MotionOptions& options)
    : options_(options),
      x_(PathThroughWaypoints(options.waypoints, &WaypointOptions::x_m)),
      y_(PathThroughWaypoints(options.waypoints, &WaypointOptions::y_m)),
      z_(PathThroughWaypoints(options.waypoints, &WaypointOptions::z_m)),
      yaw_(PathThroughWaypoints(options.waypoints, &WaypointOptions::yaw_rad)),
      pitch_(PathThroughWaypoints(options.waypoints, &WaypointOptions::pitch_rad)),
      roll_(PathThroughWaypoints(options.waypoints, &WaypointOptions::roll_rad)) {}

PathSample MotionModel::Envelope(const PathSample& x, const PathSample& z) const {
  // u = s^2 = x'^2 + z'^2 and g(u) = u / (u + u0):
  //   u' = 2 (x' x'' + z' z''),  u'' = 2 (x''^2 + z''^2 + x' x''' + z' z'''),
  //   g' = u0 / (u + u0)^2,      g'' = -2 u0 / (u + u0)^3,
  //   e' = g' u',                e'' = g'' u'^2 + g' u''.
  const double u0 = options_.gait.half_amplitude_speed_mps * options_.gait.half_amplitude_speed_mps;
  const double u = x.d1 * x.d1 + z.d1 * z.d1;
  const double du = 2.0 * (x.d1 * x.d2 + z.d1 * z.d2);
  const double ddu = 2.0 * (x.d2 * x.d2 + z.d2 * z.d2 + x.d1 * x.d3 + z.d1 * z.d3);
  const double denominator = u + u0;
  const double dg = u0 / (denominator * denominator);
  const double ddg = -2.0 * u0 / (denominator * denominator * denominator);
  PathSample e;
  e.value = u / denominator;
  e.d1 = dg * du;
  e.d2 = ddg * du * du + dg * ddu;
  return e;
}

double MotionModel::GaitEnvelope(double t_s) const {
  return Envelope(x_.Evaluate(t_s), z_.Evaluate(t_s)).value;
}

InterfaceState MotionModel::StateAt(double t_s) const {
  const PathSample x = x_.Evaluate(t_s), y = y_.Evaluate(t_s), z = z_.Evaluate(t_s);
  const PathSample yaw = yaw_.Evaluate(t_s), pitch = pitch_.Evaluate(t_s), roll = roll_.Evaluate(t_s);
  const GaitOptions& gait = options_.gait;
  const PathSample envelope = Envelope(x, z);
  const double step_radps = kTwoPi * gait.step_frequency_hz;
  const double stride_radps = kStrideOverStepFrequency * step_radps;
  const Oscillation bob = Modulated(gait.bob_amplitude_m, envelope, step_radps, t_s);
  const Oscillation sway = Modulated(gait.sway_amplitude_m, envelope, stride_radps, t_s);
  const Oscillation gait_roll = Modulated(gait.roll_amplitude_rad, envelope, stride_radps, t_s);

  // The body axis point, bobbing.
  const Eigen::Vector3d p_B(x.value, y.value + bob.value, z.value);
  const Eigen::Vector3d v_B(x.d1, y.d1 + bob.d1, z.d1);
  const Eigen::Vector3d a_B(x.d2, y.d2 + bob.d2, z.d2);

  // The interface's offset q in B (the shoulder, swaying sideways) turned by the yaw:
  //   r = R_y q,  r' = w_y x r + R_y q',
  //   r'' = al_y x r + w_y x (w_y x r) + 2 w_y x (R_y q') + R_y q'',
  // with w_y = yaw' e_y and al_y = yaw'' e_y.
  const Eigen::Matrix3d R_y = RotY(yaw.value);
  const Eigen::Vector3d q = options_.p_BI_m + Eigen::Vector3d(sway.value, 0.0, 0.0);
  const Eigen::Vector3d dq(sway.d1, 0.0, 0.0), ddq(sway.d2, 0.0, 0.0);
  const Eigen::Vector3d w_y = yaw.d1 * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d al_y = yaw.d2 * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d r = R_y * q;
  const Eigen::Vector3d Rdq = R_y * dq;
  const Eigen::Vector3d dr = w_y.cross(r) + Rdq;
  const Eigen::Vector3d ddr = al_y.cross(r) + w_y.cross(w_y.cross(r)) + 2.0 * w_y.cross(Rdq) + R_y * ddq;

  InterfaceState s;
  s.p_WI_m = p_B + r;
  s.v_W_mps = v_B + dr;
  s.a_W_mps2 = a_B + ddr;

  // R_WI = R_y(yaw) R_x(-pitch) R_z(roll); each factor's rate is about its own axis, carried
  // into W by the factors to its left.
  const double roll_total = roll.value + gait_roll.value;
  const Eigen::Matrix3d R_yx = R_y * RotX(-pitch.value);
  s.R_WI = R_yx * RotZ(roll_total);
  s.w_W_radps = w_y + R_y * (-pitch.d1 * Eigen::Vector3d::UnitX()) +
                R_yx * ((roll.d1 + gait_roll.d1) * Eigen::Vector3d::UnitZ());
  return s;
}

Pose MotionModel::PoseAt(double t_s) const {
  const InterfaceState s = StateAt(t_s);
  return Pose{s.R_WI, s.p_WI_m};
}

}  // namespace mimic::tools::simulate
