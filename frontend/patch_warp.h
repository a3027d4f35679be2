#pragma once
// Patch warping (the feature orientation estimation of MonoSLAM, Davison et al., PAMI 2007):
// a feature's patch, saved once at detection, is matched against later frames in the shape it
// should have there, not in its detection-time shape. Without it an 11 px template seen 30 %
// larger or at an oblique angle still matches, but its NSSD minimum slides off the corner by
// a fraction of a pixel that persists for as long as the view stays changed (a bias, not
// noise, which the filter and the smoother then average into the map).
//
// Model: the feature is a small plane through its estimated position p_W with a unit normal
// n_W facing the camera that first saw it (frontend/patch_normal.h chooses n_W). A pixel u of
// the current view is mapped to the detection image by casting its ray onto that plane and
// projecting the hit into the detection-time camera:
//   d_W = R_WI Unproject(u),   X = p_WI + λ d_W,  λ = n·(p_W − p_WI) / n·d_W,
//   u_0 = Project(R_WI0ᵀ (X − p_WI0)).
// Over one patch this mapping is affine to well below a pixel, so it is evaluated at four
// neighbours of the patch's centre only (a WarpProbe, shared by all the normals tried), and
// its 2x2 Jacobian A (central differences over half a patch) carries template offsets: the
// warped template's pixel δ is the detection image sampled (bilinearly) at uv_0 + A δ, with
// uv_0 the corner's pixel at detection. The centre therefore stays on the detected corner
// whatever the estimate's errors, which only bend the shape slightly.

#include <Eigen/Core>
#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "core/camera.h"

namespace mimic::frontend {

// A camera's pose in W. The camera models project from I (x left, y up, z along the optical
// axis; core/camera.h), so the frame is I: R_WI rotates I-frame vectors into W, p_WI_m is the
// camera's centre. T_WI0 is the pose at a feature's detection, T_WI the current one.
struct CameraPose {
  Eigen::Matrix3d R_WI = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
};

// What a feature's detection leaves for warping: the detection image's pixels around the
// corner (clipped to the image) and the camera pose estimated for that frame.
struct PatchReference {
  cv::Mat region;                                   // CV_8UC1 copy
  cv::Point origin_px;                              // image pixel of region(0, 0)
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();  // the corner (patch centre) at detection
  CameraPose T_WI0;                                 // the camera at detection
};

// Cuts the region_size_px square around uv_px (clipped to the image; uv_px must lie inside
// it, CHECKed). `image` is CV_8UC1 (CHECKed).
PatchReference MakePatchReference(const cv::Mat& image, const Eigen::Vector2d& uv_px,
                                  int region_size_px, const CameraPose& T_WI0);

// The rays of the current view through uv ± step_px along u and along v, in W.
struct WarpProbe {
  CameraPose T_WI;
  double step_px = 1.0;
  std::array<Eigen::Vector3d, 4> d_W;  // +u, −u, +v, −v
};
// The probe's step for a size_px template: half a patch (at least 1 px), so that the Jacobian is
// the mapping's mean slope across the template.
inline double WarpStepPx(int size_px) { return size_px / 2 > 1 ? size_px / 2 : 1; }

// step_px: normally WarpStepPx(size).
WarpProbe MakeWarpProbe(const core::CameraModel& camera, const CameraPose& T_WI,
                        const Eigen::Vector2d& uv_px, double step_px);

// The affine part A = ∂u_0/∂u of the current-view-to-detection mapping at the probe, for the
// plane through p_W_m with unit normal n_W. std::nullopt when the mapping does not exist
// there: the current camera on the other side of the plane from the detecting one (it would
// see the patch's back, mirrored), a ray that meets the plane behind the camera or not at all
// (plane seen edge on), a point the detection camera cannot project, a non-finite result.
std::optional<Eigen::Matrix2d> WarpJacobian(const PatchReference& reference,
                                            const core::CameraModel& camera,
                                            const Eigen::Vector3d& p_W_m,
                                            const Eigen::Vector3d& n_W, const WarpProbe& probe);

// The size_px square template (CV_8UC1, odd size) as the reference's plane appears through
// A: pixel δ (from the centre) sampled at reference.uv_px + A δ. std::nullopt when a sample
// falls outside the stored region (the view has shrunk the feature beyond what the region
// holds, or the region was clipped by the image border).
std::optional<cv::Mat> WarpTemplate(const PatchReference& reference, const Eigen::Matrix2d& A,
                                    int size_px);

// Both steps for one normal.
std::optional<cv::Mat> WarpPatch(const PatchReference& reference, const core::CameraModel& camera,
                                 const Eigen::Vector3d& p_W_m, const Eigen::Vector3d& n_W,
                                 const WarpProbe& probe, int size_px);

}  // namespace mimic::frontend
