#include "core/rotation.h"

#include <glog/logging.h>

#include <cmath>

namespace mimic::core {

namespace {

// Below this angle |θ| the rotation-vector functions use Taylor series in a = |θ| instead of
// sin(a/2)/a (0/0 at a = 0) and its derivative (a/2·cos(a/2) − sin(a/2))/a³, which loses
// about log10(12/a²) digits to cancellation. The series are truncated after the a⁴ term; the
// first omitted terms are a⁶/645120 (relative to 1/2) and a⁶/23224320 (relative to 1/24),
// both below double rounding for a < 1e-2, while the closed forms have lost at most ~1e-11
// relative (on a term that enters the Jacobian scaled by a²) at this threshold.
constexpr double kSeriesAngle_rad = 1e-2;

// sin(a/2)/a = Σ (−1)^n a^(2n) / (2^(2n+1) (2n+1)!) = 1/2 − a²/48 + a⁴/3840 − …
constexpr double kSinHalfOverAngle_c0 = 1.0 / 2.0;
constexpr double kSinHalfOverAngle_c2 = -1.0 / 48.0;
constexpr double kSinHalfOverAngle_c4 = 1.0 / 3840.0;
// (d/da (sin(a/2)/a)) / a = −1/24 + a²/960 − a⁴/107520 + …  (the series above, differentiated
// term by term and divided by a)
constexpr double kSinHalfOverAngleSlope_c0 = -1.0 / 24.0;
constexpr double kSinHalfOverAngleSlope_c2 = 1.0 / 960.0;
constexpr double kSinHalfOverAngleSlope_c4 = -1.0 / 107520.0;

// Inverse map: with w >= 0 and t = |v|/w, θ = v · 2·atan(t)/|v| = v · (2/w)(1 − t²/3 + t⁴/5 − …).
// Below this |v| (where w ≈ 1, so t ≈ |v|) the series is used; its first omitted term,
// t⁶/7, is below double rounding there. Above it atan2(|v|, w)/|v| is accurate (atan2 keeps
// full relative precision for small arguments); the series only avoids 0/0 at the identity.
constexpr double kSeriesSinHalfAngle = 1e-3;
constexpr double kAtanSeries_c2 = -1.0 / 3.0;
constexpr double kAtanSeries_c4 = 1.0 / 5.0;

// Half-angle: a quaternion of a rotation by angle a has w = cos(a/2).
constexpr double kHalf = 0.5;
// The quadratic form has 2·(cross terms); its derivative has 2·(linear terms).
constexpr double kTwo = 2.0;

// sin(a/2)/a for a = |θ| >= 0.
double SinHalfOverAngle(double a) {
  if (a < kSeriesAngle_rad) {
    const double a2 = a * a;
    return kSinHalfOverAngle_c0 + a2 * (kSinHalfOverAngle_c2 + a2 * kSinHalfOverAngle_c4);
  }
  return std::sin(kHalf * a) / a;
}

// (d/da (sin(a/2)/a)) / a for a >= 0.
double SinHalfOverAngleSlopeOverAngle(double a) {
  if (a < kSeriesAngle_rad) {
    const double a2 = a * a;
    return kSinHalfOverAngleSlope_c0 +
           a2 * (kSinHalfOverAngleSlope_c2 + a2 * kSinHalfOverAngleSlope_c4);
  }
  return (kHalf * a * std::cos(kHalf * a) - std::sin(kHalf * a)) / (a * a * a);
}

}  // namespace

Eigen::Vector4d QuatToWxyz(const Eigen::Quaterniond& q) {
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

Eigen::Quaterniond QuatFromWxyz(const Eigen::Vector4d& q_wxyz) {
  // Eigen's constructor takes (w, x, y, z) in that order (unlike its coeffs() storage).
  return Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
}

Eigen::Quaterniond QuatFromRotationVector(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  const Eigen::Vector3d v = SinHalfOverAngle(a) * theta;
  return Eigen::Quaterniond(std::cos(kHalf * a), v.x(), v.y(), v.z());
}

Eigen::Vector3d RotationVectorFromQuat(const Eigen::Quaterniond& q) {
  Eigen::Vector4d u = NormalizeWxyz(QuatToWxyz(q));
  // q and −q are the same rotation; w >= 0 picks the representative with angle in [0, π].
  if (u[0] < 0.0) u = -u;
  const double w = u[0];
  const Eigen::Vector3d v = u.tail<3>();
  const double n = v.norm();  // sin(angle/2)
  double angle_over_n;        // angle / sin(angle/2), with angle = 2·atan2(n, w)
  if (n < kSeriesSinHalfAngle) {
    const double t = n / w;  // w > 0.99 here
    const double t2 = t * t;
    angle_over_n = (kTwo / w) * (1.0 + t2 * (kAtanSeries_c2 + t2 * kAtanSeries_c4));
  } else {
    angle_over_n = kTwo * std::atan2(n, w) / n;
  }
  return angle_over_n * v;
}

Eigen::Matrix<double, 4, 3> dQuatFromRotationVector_dTheta(const Eigen::Vector3d& theta) {
  // With a = |θ|, s(a) = sin(a/2)/a and da/dθ = θᵀ/a:
  //   w = cos(a/2)  ->  dw/dθ = −sin(a/2)/2 · θᵀ/a = −(s/2) θᵀ
  //   v = s(a) θ    ->  dv/dθ = s I + θ (ds/da) θᵀ/a = s I + g θθᵀ,  g = (ds/da)/a.
  // Both s and g are smooth even functions of a, so neither has a singularity at θ = 0.
  const double a = theta.norm();
  const double s = SinHalfOverAngle(a);
  const double g = SinHalfOverAngleSlopeOverAngle(a);
  Eigen::Matrix<double, 4, 3> J;
  J.row(0) = -kHalf * s * theta.transpose();
  J.bottomRows<3>() = s * Eigen::Matrix3d::Identity() + g * theta * theta.transpose();
  return J;
}

Eigen::Matrix4d QuatLeftMatrix(const Eigen::Quaterniond& p) {
  // p ⊗ q = (pw qw − pv·qv, pw qv + qw pv + pv × qv), linear in q.
  const double w = p.w(), x = p.x(), y = p.y(), z = p.z();
  Eigen::Matrix4d L;
  L << w, -x, -y, -z,
       x,  w, -z,  y,
       y,  z,  w, -x,
       z, -y,  x,  w;
  return L;
}

Eigen::Matrix4d QuatRightMatrix(const Eigen::Quaterniond& q) {
  // The same product, linear in p; the cross-product block changes sign (pv × qv = −qv × pv).
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  Eigen::Matrix4d R;
  R << w, -x, -y, -z,
       x,  w,  z, -y,
       y, -z,  w,  x,
       z,  y, -x,  w;
  return R;
}

Eigen::Vector4d NormalizeWxyz(const Eigen::Vector4d& v) {
  const double n = v.norm();
  CHECK_GT(n, 0.0) << "cannot normalize a zero quaternion";
  return v / n;
}

Eigen::Matrix4d NormalizationJacobian(const Eigen::Vector4d& v) {
  // d(v/|v|)/dv = I/|v| − v vᵀ/|v|³ = (I − n nᵀ)/|v|.
  const double n = v.norm();
  CHECK_GT(n, 0.0) << "cannot normalize a zero quaternion";
  const Eigen::Vector4d u = v / n;
  return (Eigen::Matrix4d::Identity() - u * u.transpose()) / n;
}

Eigen::Matrix3d RotationMatrixFromWxyz(const Eigen::Vector4d& q_wxyz) {
  const double w = q_wxyz[0], x = q_wxyz[1], y = q_wxyz[2], z = q_wxyz[3];
  Eigen::Matrix3d R;
  R << w * w + x * x - y * y - z * z, kTwo * (x * y - w * z), kTwo * (x * z + w * y),
       kTwo * (x * y + w * z), w * w - x * x + y * y - z * z, kTwo * (y * z - w * x),
       kTwo * (x * z - w * y), kTwo * (y * z + w * x), w * w - x * x - y * y + z * z;
  return R;
}

namespace {

// The quadratic form written with vectors (v = (x, y, z)):
//   R(q) x = (w² − v·v) x + 2 (v·x) v + 2 w (v × x),
//   R(q)ᵀ x = R(q*) x = (w² − v·v) x + 2 (v·x) v − 2 w (v × x).
// Differentiating, with v × x = −[x]× v:
//   d/dw = 2 w x ± 2 (v × x),
//   d/dv = −2 x vᵀ + 2 (v·x) I + 2 v xᵀ ∓ 2 w [x]×,
// the upper signs for R x, the lower for Rᵀ x; `sign` is +1 and −1 respectively.
Eigen::Matrix<double, 3, 4> RotateJacobian(const Eigen::Vector4d& q_wxyz,
                                           const Eigen::Vector3d& x, double sign) {
  const double w = q_wxyz[0];
  const Eigen::Vector3d v = q_wxyz.tail<3>();
  Eigen::Matrix<double, 3, 4> J;
  J.col(0) = kTwo * w * x + sign * kTwo * v.cross(x);
  J.rightCols<3>() = -kTwo * x * v.transpose() + kTwo * v.dot(x) * Eigen::Matrix3d::Identity() +
                     kTwo * v * x.transpose() - sign * kTwo * w * Skew(x);
  return J;
}

constexpr double kForward = 1.0;
constexpr double kInverse = -1.0;

}  // namespace

Eigen::Matrix<double, 3, 4> dRotate_dWxyz(const Eigen::Vector4d& q_wxyz, const Eigen::Vector3d& x) {
  return RotateJacobian(q_wxyz, x, kForward);
}

Eigen::Matrix<double, 3, 4> dRotateInverse_dWxyz(const Eigen::Vector4d& q_wxyz,
                                                 const Eigen::Vector3d& x) {
  return RotateJacobian(q_wxyz, x, kInverse);
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S <<     0.0, -v.z(),  v.y(),
         v.z(),    0.0, -v.x(),
        -v.y(),  v.x(),    0.0;
  return S;
}

YawPitch YawPitchOf(const Eigen::Quaterniond& q_WI) {
  // d = R^WI (0, 0, 1) is the third column. The quadratic form (not Eigen's
  // toRotationMatrix, which assumes |q| = 1) scales it by |q|², which atan2 ignores.
  const Eigen::Vector4d q = QuatToWxyz(q_WI);
  CHECK_GT(q.norm(), 0.0) << "yaw and pitch of a zero quaternion";
  const Eigen::Vector3d d = RotationMatrixFromWxyz(q).col(2);
  YawPitch yp;
  yp.yaw_rad = std::atan2(d.x(), d.z());
  yp.pitch_rad = std::atan2(d.y(), std::hypot(d.x(), d.z()));
  return yp;
}

Eigen::Quaterniond RotationAboutVertical(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const double psi = std::atan2(R(0, 2) - R(2, 0), R(0, 0) + R(2, 2));
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitY()));
}

double InterfaceYaw_rad(const Eigen::Quaterniond& q_WI) { return YawPitchOf(q_WI).yaw_rad; }

double InterfacePitch_rad(const Eigen::Quaterniond& q_WI) { return YawPitchOf(q_WI).pitch_rad; }

}  // namespace mimic::core
