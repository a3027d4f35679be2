#pragma once
// Views of a textured plane for the warp tests: each pixel's ray is cast onto the plane and
// the plane's texture is sampled there, so a view is exactly what the camera sees of it (no
// warp model involved). The texture is blurred noise on a 1 mm grid in the plane's own
// coordinates, blurred over about a pixel's footprint at 1-2 m (12 mm) so that views do not alias.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/camera.h"
#include "frontend/patch_warp.h"

namespace mimic::frontend::test {

// The patch and the warp region of configs/paper.yaml.
inline constexpr int kPatchPx = 11;
inline constexpr int kRegionPx = 33;

struct TexturedPlane {
  Eigen::Vector3d origin_W_m;   // a point of the plane, texture coordinate (0, 0)
  Eigen::Vector3d axis_u_W;     // unit, in the plane
  Eigen::Vector3d axis_v_W;     // unit, in the plane, orthogonal to axis_u_W
  cv::Mat texture;              // CV_32FC1 grey levels, texel (0, 0) at origin_W_m
  double texel_m = 1e-3;

  Eigen::Vector3d normal_W() const { return axis_u_W.cross(axis_v_W).normalized(); }
};

// A plane through origin_W_m with the given in-plane axes and a smooth random texture of
// side_texels (blurred uniform noise stretched to [20, 235]).
inline TexturedPlane MakeTexturedPlane(const Eigen::Vector3d& origin_W_m, const Eigen::Vector3d& axis_u_W,
                                       const Eigen::Vector3d& axis_v_W, unsigned seed, int side_texels = 1200,
                                       double blur_texels = 12.0) {
  TexturedPlane plane{origin_W_m, axis_u_W.normalized(), axis_v_W.normalized(), cv::Mat(), 1e-3};
  cv::Mat noise(side_texels, side_texels, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, plane.texture, cv::Size(0, 0), blur_texels);
  cv::normalize(plane.texture, plane.texture, 20.0, 235.0, cv::NORM_MINMAX);
  return plane;
}

// The 8-bit image of the plane seen from T_WI (texture centred on origin_W_m; outside it and
// behind the camera: grey 0).
inline cv::Mat RenderPlane(const TexturedPlane& plane, const core::CameraModel& camera,
                           const CameraPose& T_WI) {
  cv::Mat map_x(camera.height_px(), camera.width_px(), CV_32FC1);
  cv::Mat map_y(camera.height_px(), camera.width_px(), CV_32FC1);
  const Eigen::Vector3d n_W = plane.normal_W();
  const double half_side = plane.texture.cols / 2.0;
  for (int v = 0; v < camera.height_px(); ++v) {
    for (int u = 0; u < camera.width_px(); ++u) {
      const Eigen::Vector3d d_W = T_WI.R_WI * camera.Unproject(Eigen::Vector2d(u, v));
      const double lambda = n_W.dot(plane.origin_W_m - T_WI.p_WI_m) / n_W.dot(d_W);
      const Eigen::Vector3d X = T_WI.p_WI_m + lambda * d_W - plane.origin_W_m;
      const bool hit = lambda > 0.0;
      map_x.at<float>(v, u) = hit ? static_cast<float>(X.dot(plane.axis_u_W) / plane.texel_m + half_side) : -1.0f;
      map_y.at<float>(v, u) = hit ? static_cast<float>(X.dot(plane.axis_v_W) / plane.texel_m + half_side) : -1.0f;
    }
  }
  cv::Mat grey;
  cv::remap(plane.texture, grey, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat out;
  grey.convertTo(out, CV_8UC1);
  return out;
}

// A camera at p_WI_m looking at target_W_m, its x axis horizontal (y^W up; the camera frame
// is x left, y up, z forward).
inline CameraPose LookAt(const Eigen::Vector3d& p_WI_m, const Eigen::Vector3d& target_W_m) {
  const Eigen::Vector3d z = (target_W_m - p_WI_m).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  CameraPose pose;
  pose.R_WI.col(0) = x;
  pose.R_WI.col(1) = y;
  pose.R_WI.col(2) = z;
  pose.p_WI_m = p_WI_m;
  return pose;
}

// The pixel where T_WI sees p_W_m (CHECK-free: the tests place points in view).
inline Eigen::Vector2d PixelOf(const core::CameraModel& camera, const CameraPose& T_WI,
                               const Eigen::Vector3d& p_W_m) {
  Eigen::Vector2d uv_px = Eigen::Vector2d::Constant(-1.0);
  camera.Project(T_WI.R_WI.transpose() * (p_W_m - T_WI.p_WI_m), &uv_px);
  return uv_px;
}

// The point of the plane (unit normal n_W, through p_W_m) that the pixel's ray from T_WI meets.
inline Eigen::Vector3d SeenOnPlane(const core::CameraModel& camera, const CameraPose& T_WI,
                                   const Eigen::Vector2d& uv_px, const Eigen::Vector3d& n_W,
                                   const Eigen::Vector3d& p_W_m) {
  return Eigen::ParametrizedLine<double, 3>(T_WI.p_WI_m, (T_WI.R_WI * camera.Unproject(uv_px)).normalized())
      .intersectionPoint(Eigen::Hyperplane<double, 3>(n_W, p_W_m));
}

}  // namespace mimic::frontend::test
