#pragma once
// Camera models: projection of points given in the interface frame I (x left, y up, z along
// the optical axis; docs/design.md, "Frames and conventions") to distorted pixels, and back.
//
// Pixel coordinates are OpenCV's: (0, 0) is the centre of the top-left pixel, u grows to the
// right, v downward. Without distortion both models are the paper's
//   u = u0 − f·ku · y_x / y_z,   v = v0 − f·kv · y_y / y_z,
// so a point to the left (x_I > 0) lands left of the principal point (u < u0) and a point
// above (y_I > 0) lands above it (v < v0).

#include <Eigen/Core>
#include <memory>

#include "core/camera_calibration.h"

namespace mimic::core {

class CameraModel {
 public:
  virtual ~CameraModel() = default;
  CameraModel(const CameraModel&) = delete;
  CameraModel& operator=(const CameraModel&) = delete;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }

  // The distorted pixel of the point y_I, and optionally d(uv)/d(y_I) (including the
  // distortion). Returns false, leaving the outputs untouched, when the point is not in front
  // of the camera (y_I.z() <= kMinDepth), when the input is not finite, when the point lies
  // beyond the range where the model is valid (see the implementations), or when the result
  // would not be finite. A true return says nothing about the pixel being inside the image:
  // use IsInImage. uv_px must not be null.
  bool Project(const Eigen::Vector3d& y_I, Eigen::Vector2d* uv_px,
               Eigen::Matrix<double, 2, 3>* J_uv_yI = nullptr) const;

  // The ray through the (distorted) pixel, in I, scaled to z = 1. Exact inverse of Project
  // (to well below 1e-6 px) for pixels inside the image; MakeCamera verifies that.
  virtual Eigen::Vector3d Unproject(const Eigen::Vector2d& uv_px) const = 0;

  // The principal point (u0, v0) [px]: the pixel of the optical axis, the centre about which
  // the focal lengths scale the image.
  virtual Eigen::Vector2d principal_point_px() const = 0;

  // True when uv lies at least margin_px inside the image, i.e. margin <= u <= width−1−margin
  // and the same for v (pixel centres run from 0 to width−1). False for non-finite uv.
  bool IsInImage(const Eigen::Vector2d& uv_px, double margin_px = 0.0) const;

  // Points with y_z at or below this are rejected by Project. Small enough never to reject a
  // real point (a millimetre would already be inside the lens), large enough that x/z stays
  // far from overflow for any point a filter can produce.
  static constexpr double kMinDepth = 1e-6;

 protected:
  CameraModel(int width_px, int height_px) : width_px_(width_px), height_px_(height_px) {}

  // Project for a finite y_I with y_I.z() > kMinDepth. Returns false when the point lies
  // outside the model's domain. J_uv_yI may be null.
  virtual bool ProjectInFront(const Eigen::Vector3d& y_I, Eigen::Vector2d* uv_px,
                              Eigen::Matrix<double, 2, 3>* J_uv_yI) const = 0;

 private:
  int width_px_;
  int height_px_;
};

// OpenCV's pinhole camera with radial-tangential distortion (k1, k2, p1, p2), applied in the
// OpenCV optical frame C: x_C = −x_I, y_C = −y_I, z_C = z_I. With (xn, yn) = (x_C, y_C)/z and
// r² = xn² + yn²,
//   xd = xn (1 + k1 r² + k2 r⁴) + 2 p1 xn yn + p2 (r² + 2 xn²),
//   yd = yn (1 + k1 r² + k2 r⁴) + p1 (r² + 2 yn²) + 2 p2 xn yn,
//   u = cu + fu xd,  v = cv + fv yd,
// exactly as cv::projectPoints does for a point converted to C.
// With k1 < 0 the radial polynomial r (1 + k1 r² + k2 r⁴) may turn back (reach a maximum and
// decrease) at some radius; points beyond that radius would fold back into the image at a
// wrong place, so Project rejects them. (For EuRoC's cam0 it never turns back.)
class PinholeRadTanCamera final : public CameraModel {
 public:
  // fu, fv, cu, cv in px; distortion = (k1, k2, p1, p2). No validation here (see MakeCamera).
  PinholeRadTanCamera(int width_px, int height_px, double fu_px, double fv_px, double cu_px,
                      double cv_px, const Eigen::Vector4d& distortion);

  // Undistorts by Gauss-Newton on the distortion map, starting at the distorted point.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv_px) const override;
  Eigen::Vector2d principal_point_px() const override { return {cu_, cv_}; }

  // The normalized radius² (r² above) beyond which Project rejects points; +inf when the
  // radial polynomial never turns back.
  double max_normalized_radius2() const { return max_r2_; }

 protected:
  bool ProjectInFront(const Eigen::Vector3d& y_I, Eigen::Vector2d* uv_px,
                      Eigen::Matrix<double, 2, 3>* J_uv_yI) const override;

 private:
  // (xn, yn) -> (xd, yd) in the OpenCV frame, and its 2x2 Jacobian when J is not null.
  Eigen::Vector2d Distort(const Eigen::Vector2d& xn, Eigen::Matrix2d* J) const;

  double fu_, fv_, cu_, cv_;
  double k1_, k2_, p1_, p2_;
  double max_r2_;
};

// SceneLib's one-parameter radial model (Davison). The undistorted pixel is
//   (uu, vu) = (u0 − fku·x/z, v0 − fkv·y/z);
// with r_u its distance from (u0, v0), the distorted pixel lies in the same direction at
//   r_d = r_u / sqrt(1 + 2·kd1·r_u²),
// and back, r_u = r_d / sqrt(1 − 2·kd1·r_d²). kd1 >= 0 (barrel distortion); r_d then stays
// below 1/sqrt(2·kd1) for every r_u, and pixels at or beyond that radius have no ray (Unproject
// clamps them just inside it; MakeCamera requires the whole image to be inside).
class DavisonRadialCamera final : public CameraModel {
 public:
  DavisonRadialCamera(int width_px, int height_px, double fku_px, double fkv_px, double u0_px,
                      double v0_px, double kd1_per_px2);

  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv_px) const override;
  Eigen::Vector2d principal_point_px() const override { return {u0_, v0_}; }

  // The distorted radius (px from (u0, v0)) that no point reaches; +inf when kd1 = 0.
  double max_distorted_radius_px() const;

 protected:
  bool ProjectInFront(const Eigen::Vector3d& y_I, Eigen::Vector2d* uv_px,
                      Eigen::Matrix<double, 2, 3>* J_uv_yI) const override;

 private:
  double fku_, fkv_, u0_, v0_, kd1_;
};

// The model the calibration names (kNone: the pinhole with zero distortion). Throws
// core::Error when the calibration is unusable: non-positive size or focal lengths,
// non-finite values, a negative kd1, or a distortion that cannot be inverted over the whole
// image (checked by a project/unproject round trip at the image border).
std::unique_ptr<CameraModel> MakeCamera(const CameraCalibration& calibration);

}  // namespace mimic::core
