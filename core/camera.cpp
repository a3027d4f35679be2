#include "core/camera.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace mimic::core {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// ---- Pinhole undistortion (Gauss-Newton on the distortion map) ------------------------------
// Newton converges quadratically from the distorted point; EuRoC's image corners, the worst
// case there (the undistorted radius is about 1.4 times the distorted one), need 5. The cap only stops a
// calibration that cannot be inverted, which MakeCamera rejects anyway.
constexpr int kMaxUndistortIterations = 50;
// Stop when the Newton step is below this, in normalized image units (times f ≈ 450 px, about
// 5e-10 px): with quadratic convergence the remaining error is then far smaller still.
constexpr double kUndistortStepTolerance = 1e-12;
// A step that increases the residual is halved up to this many times (a safeguard for strong
// distortion; with mild distortion the full Newton step always decreases it).
constexpr int kMaxStepHalvings = 30;
constexpr double kStepShrink = 0.5;

// ---- Davison undistortion -------------------------------------------------------------------
// Pixels at or beyond r_d = 1/sqrt(2·kd1) have 1 − 2·kd1·r_d² <= 0 and no ray; the factor
// 1/sqrt(·) is clamped here: those pixels map to a ray some 3e4 times farther off axis than
// the pixel itself (finite, and obviously wrong if it is ever used).
constexpr double kMinUndistortDenominator = 1e-9;

// ---- MakeCamera validation ------------------------------------------------------------------
// Round-trip points per image edge (plus the corners); distortion grows with the radius, so
// the border is where an uninvertible calibration shows first.
constexpr int kBorderSamplesPerEdge = 32;
// Accepted project(unproject(uv)) error at the border.
constexpr double kRoundTripTolerance_px = 1e-6;

// The smallest r² > 0 at which d/dr [r (1 + k1 r² + k2 r⁴)] = 1 + 3 k1 s + 5 k2 s² (s = r²)
// vanishes, i.e. where the radial distortion turns back; +inf when it never does.
double RadialFoldRadius2(double k1, double k2) {
  if (k2 == 0.0) return k1 < 0.0 ? -1.0 / (3.0 * k1) : kInfinity;
  const double discriminant = 9.0 * k1 * k1 - 20.0 * k2;
  if (discriminant < 0.0) return kInfinity;  // k2 > 0 here, and the derivative stays > 0
  // Roots of 5 k2 s² + 3 k1 s + 1 = 0 without cancellation: q = −(3 k1 ± sqrt(disc))/2 with
  // the sign of k1, roots q/(5 k2) and 1/q (their product is 1/(5 k2)). q is nonzero: q = 0
  // would need k1 = 0 and disc = −20 k2 = 0.
  const double sign = k1 >= 0.0 ? 1.0 : -1.0;
  const double q = -0.5 * (3.0 * k1 + sign * std::sqrt(discriminant));
  double smallest = kInfinity;
  for (const double s : {q / (5.0 * k2), 1.0 / q}) {
    if (s > 0.0) smallest = std::min(smallest, s);
  }
  return smallest;
}

bool AllFinite(const Eigen::Vector2d& v) { return v.allFinite(); }

std::string Describe(const Eigen::Vector2d& uv) {
  std::ostringstream out;
  out << "(" << uv.x() << ", " << uv.y() << ")";
  return out.str();
}

[[noreturn]] void ThrowCalibrationError(const std::string& message) {
  throw Error("camera calibration: " + message);
}

}  // namespace

// ---- CameraModel ----------------------------------------------------------------------------

bool CameraModel::Project(const Eigen::Vector3d& y_I, Eigen::Vector2d* uv_px,
                          Eigen::Matrix<double, 2, 3>* J_uv_yI) const {
  CHECK(uv_px != nullptr);
  if (!y_I.allFinite() || !(y_I.z() > kMinDepth)) return false;
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> J;
  if (!ProjectInFront(y_I, &uv, J_uv_yI != nullptr ? &J : nullptr)) return false;
  if (!AllFinite(uv) || (J_uv_yI != nullptr && !J.allFinite())) return false;
  *uv_px = uv;
  if (J_uv_yI != nullptr) *J_uv_yI = J;
  return true;
}

bool CameraModel::IsInImage(const Eigen::Vector2d& uv_px, double margin_px) const {
  // Written so that NaN compares false and the pixel is rejected.
  return uv_px.x() >= margin_px && uv_px.x() <= width_px_ - 1 - margin_px &&
         uv_px.y() >= margin_px && uv_px.y() <= height_px_ - 1 - margin_px;
}

// ---- PinholeRadTanCamera --------------------------------------------------------------------

PinholeRadTanCamera::PinholeRadTanCamera(int width_px, int height_px, double fu_px, double fv_px,
                                         double cu_px, double cv_px,
                                         const Eigen::Vector4d& distortion)
    : CameraModel(width_px, height_px),
      fu_(fu_px),
      fv_(fv_px),
      cu_(cu_px),
      cv_(cv_px),
      k1_(distortion[0]),
      k2_(distortion[1]),
      p1_(distortion[2]),
      p2_(distortion[3]),
      max_r2_(RadialFoldRadius2(distortion[0], distortion[1])) {}

Eigen::Vector2d PinholeRadTanCamera::Distort(const Eigen::Vector2d& n, Eigen::Matrix2d* J) const {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1_ + r2 * k2_);
  const Eigen::Vector2d d(x * radial + 2.0 * p1_ * x * y + p2_ * (r2 + 2.0 * x * x),
                          y * radial + p1_ * (r2 + 2.0 * y * y) + 2.0 * p2_ * x * y);
  if (J != nullptr) {
    // d radial / d(x, y) = (2 k1 + 4 k2 r²) (x, y).
    const double dradial_dr2 = k1_ + 2.0 * k2_ * r2;
    const double dradial_dx = 2.0 * dradial_dr2 * x;
    const double dradial_dy = 2.0 * dradial_dr2 * y;
    (*J)(0, 0) = radial + x * dradial_dx + 2.0 * p1_ * y + 6.0 * p2_ * x;
    (*J)(0, 1) = x * dradial_dy + 2.0 * p1_ * x + 2.0 * p2_ * y;
    (*J)(1, 0) = y * dradial_dx + 2.0 * p1_ * x + 2.0 * p2_ * y;
    (*J)(1, 1) = radial + y * dradial_dy + 6.0 * p1_ * y + 2.0 * p2_ * x;
  }
  return d;
}

bool PinholeRadTanCamera::ProjectInFront(const Eigen::Vector3d& y_I, Eigen::Vector2d* uv_px,
                                         Eigen::Matrix<double, 2, 3>* J_uv_yI) const {
  const double inv_z = 1.0 / y_I.z();
  // Normalized coordinates in the OpenCV frame: x_C = −x_I, y_C = −y_I, z_C = z_I.
  const Eigen::Vector2d n(-y_I.x() * inv_z, -y_I.y() * inv_z);
  if (!(n.squaredNorm() < max_r2_)) return false;
  Eigen::Matrix2d J_d_n;
  const Eigen::Vector2d d = Distort(n, J_uv_yI != nullptr ? &J_d_n : nullptr);
  *uv_px = Eigen::Vector2d(cu_ + fu_ * d.x(), cv_ + fv_ * d.y());
  if (J_uv_yI != nullptr) {
    // d n / d y_I: n = (−x/z, −y/z)  ->  [[−1/z, 0, −n_x/z], [0, −1/z, −n_y/z]].
    Eigen::Matrix<double, 2, 3> J_n_y;
    J_n_y << -inv_z, 0.0, -n.x() * inv_z,
             0.0, -inv_z, -n.y() * inv_z;
    const Eigen::Matrix2d J_uv_d = Eigen::Vector2d(fu_, fv_).asDiagonal();
    *J_uv_yI = J_uv_d * J_d_n * J_n_y;
  }
  return true;
}

Eigen::Vector3d PinholeRadTanCamera::Unproject(const Eigen::Vector2d& uv_px) const {
  const Eigen::Vector2d target((uv_px.x() - cu_) / fu_, (uv_px.y() - cv_) / fv_);
  Eigen::Vector2d n = target;  // the distortion is mild near the axis: a good first guess
  Eigen::Matrix2d J;
  Eigen::Vector2d residual = Distort(n, &J) - target;
  for (int iteration = 0; iteration < kMaxUndistortIterations; ++iteration) {
    const Eigen::Vector2d step = J.partialPivLu().solve(residual);
    if (!AllFinite(step)) break;
    // Full Newton step, halved while it makes the residual worse.
    double scale = 1.0;
    Eigen::Vector2d candidate = n - step;
    Eigen::Matrix2d candidate_J;
    Eigen::Vector2d candidate_residual = Distort(candidate, &candidate_J) - target;
    for (int halving = 0; halving < kMaxStepHalvings &&
                          !(candidate_residual.norm() <= residual.norm());
         ++halving) {
      scale *= kStepShrink;
      candidate = n - scale * step;
      candidate_residual = Distort(candidate, &candidate_J) - target;
    }
    n = candidate;
    J = candidate_J;
    residual = candidate_residual;
    if (scale * step.norm() < kUndistortStepTolerance) break;
  }
  // Back from the OpenCV frame to I.
  return Eigen::Vector3d(-n.x(), -n.y(), 1.0);
}

// ---- DavisonRadialCamera --------------------------------------------------------------------

DavisonRadialCamera::DavisonRadialCamera(int width_px, int height_px, double fku_px,
                                         double fkv_px, double u0_px, double v0_px,
                                         double kd1_per_px2)
    : CameraModel(width_px, height_px),
      fku_(fku_px),
      fkv_(fkv_px),
      u0_(u0_px),
      v0_(v0_px),
      kd1_(kd1_per_px2) {}

double DavisonRadialCamera::max_distorted_radius_px() const {
  return kd1_ > 0.0 ? 1.0 / std::sqrt(2.0 * kd1_) : kInfinity;
}

bool DavisonRadialCamera::ProjectInFront(const Eigen::Vector3d& y_I, Eigen::Vector2d* uv_px,
                                         Eigen::Matrix<double, 2, 3>* J_uv_yI) const {
  const double inv_z = 1.0 / y_I.z();
  // Undistorted offset from (u0, v0).
  const Eigen::Vector2d du(-fku_ * y_I.x() * inv_z, -fkv_ * y_I.y() * inv_z);
  const double ru2 = du.squaredNorm();
  // An overflowing r_u² would give factor = 0 and put the point at (u0, v0); reject instead.
  if (!std::isfinite(ru2)) return false;
  const double factor = 1.0 / std::sqrt(1.0 + 2.0 * kd1_ * ru2);  // r_d / r_u
  *uv_px = Eigen::Vector2d(u0_, v0_) + factor * du;
  if (J_uv_yI != nullptr) {
    // d factor / d du = −kd1 (1 + 2 kd1 r²)^(−3/2) · 2 du = −2 kd1 factor³ du, so
    // d(factor du)/d du = factor I − 2 kd1 factor³ du duᵀ.
    const Eigen::Matrix2d J_d_du = factor * Eigen::Matrix2d::Identity() -
                                   2.0 * kd1_ * factor * factor * factor * du * du.transpose();
    // du = (−fku x/z, −fkv y/z)  ->  [[−fku/z, 0, −du_x/z], [0, −fkv/z, −du_y/z]].
    Eigen::Matrix<double, 2, 3> J_du_y;
    J_du_y << -fku_ * inv_z, 0.0, -du.x() * inv_z,
              0.0, -fkv_ * inv_z, -du.y() * inv_z;
    *J_uv_yI = J_d_du * J_du_y;
  }
  return true;
}

Eigen::Vector3d DavisonRadialCamera::Unproject(const Eigen::Vector2d& uv_px) const {
  const Eigen::Vector2d dd = uv_px - Eigen::Vector2d(u0_, v0_);
  const double denominator = std::max(1.0 - 2.0 * kd1_ * dd.squaredNorm(), kMinUndistortDenominator);
  const Eigen::Vector2d du = dd / std::sqrt(denominator);  // r_u = r_d / sqrt(1 − 2 kd1 r_d²)
  return Eigen::Vector3d(-du.x() / fku_, -du.y() / fkv_, 1.0);
}

// ---- MakeCamera -----------------------------------------------------------------------------

std::unique_ptr<CameraModel> MakeCamera(const CameraCalibration& c) {
  if (c.width_px <= 0 || c.height_px <= 0) {
    ThrowCalibrationError("resolution " + std::to_string(c.width_px) + "x" +
                          std::to_string(c.height_px) + " is not positive");
  }
  if (!std::isfinite(c.fu_px) || !std::isfinite(c.fv_px) || c.fu_px <= 0.0 || c.fv_px <= 0.0) {
    ThrowCalibrationError("focal lengths must be positive and finite");
  }
  if (!std::isfinite(c.cu_px) || !std::isfinite(c.cv_px)) {
    ThrowCalibrationError("principal point is not finite");
  }

  std::unique_ptr<CameraModel> camera;
  switch (c.distortion) {
    case DistortionModel::kNone:
      camera = std::make_unique<PinholeRadTanCamera>(c.width_px, c.height_px, c.fu_px, c.fv_px,
                                                     c.cu_px, c.cv_px, Eigen::Vector4d::Zero());
      break;
    case DistortionModel::kRadialTangential:
      if (!c.radtan.allFinite()) ThrowCalibrationError("radial-tangential coefficients are not finite");
      camera = std::make_unique<PinholeRadTanCamera>(c.width_px, c.height_px, c.fu_px, c.fv_px,
                                                     c.cu_px, c.cv_px, c.radtan);
      break;
    case DistortionModel::kDavisonRadial: {
      if (!std::isfinite(c.kd1_per_px2) || c.kd1_per_px2 < 0.0) {
        ThrowCalibrationError("davison-radial kd1 must be finite and >= 0");
      }
      auto davison = std::make_unique<DavisonRadialCamera>(c.width_px, c.height_px, c.fu_px,
                                                           c.fv_px, c.cu_px, c.cv_px,
                                                           c.kd1_per_px2);
      // The image corner farthest from (u0, v0) must have a ray.
      const double du = std::max(c.cu_px, c.width_px - 1 - c.cu_px);
      const double dv = std::max(c.cv_px, c.height_px - 1 - c.cv_px);
      const double corner_radius = std::hypot(du, dv);
      if (!(corner_radius < davison->max_distorted_radius_px())) {
        std::ostringstream out;
        out << "davison-radial kd1 = " << c.kd1_per_px2 << " px^-2 limits distorted radii to "
            << davison->max_distorted_radius_px() << " px, but the image reaches "
            << corner_radius << " px from the principal point";
        ThrowCalibrationError(out.str());
      }
      camera = std::move(davison);
      break;
    }
  }
  CHECK(camera != nullptr) << "unknown DistortionModel";

  // The distortion must be invertible over the image: round-trip the border.
  std::vector<Eigen::Vector2d> border;
  const double u_max = c.width_px - 1, v_max = c.height_px - 1;
  for (int i = 0; i <= kBorderSamplesPerEdge; ++i) {
    const double t = static_cast<double>(i) / kBorderSamplesPerEdge;
    border.emplace_back(t * u_max, 0.0);
    border.emplace_back(t * u_max, v_max);
    border.emplace_back(0.0, t * v_max);
    border.emplace_back(u_max, t * v_max);
  }
  for (const Eigen::Vector2d& uv : border) {
    Eigen::Vector2d back;
    const bool ok = camera->Project(camera->Unproject(uv), &back);
    if (!ok || !((back - uv).norm() < kRoundTripTolerance_px)) {
      ThrowCalibrationError("the distortion cannot be inverted at pixel " + Describe(uv) +
                            (ok ? " (unprojects to a ray that projects to " + Describe(back) + ")"
                                : " (unprojects to a ray outside the model's valid range)"));
    }
  }
  return camera;
}

}  // namespace mimic::core
