#include "backend/feature_initialization.h"

#include <glog/logging.h>

#include <cmath>

#include "core/rotation.h"

namespace mimic::backend {

namespace {

// The projection's 2x2 Jacobian on z = 1 is treated as singular below this |det|/|J|².
// A real camera has |det|/|J|² ≈ 1/2 (f² over 2 f²); only a degenerate model gets near 0.
constexpr double kMinRelativeDeterminant = 1e-12;

}  // namespace

std::optional<RayInitialization> RayFromPixel(const core::CameraModel& camera,
                                              const Eigen::Vector3d& p_WI_m,
                                              const Eigen::Vector4d& q_WI_wxyz,
                                              const Eigen::Vector2d& uv_px) {
  const Eigen::Vector3d u_I = camera.Unproject(uv_px);
  Eigen::Vector2d uv_back;
  Eigen::Matrix<double, 2, 3> J_uv_yI;
  if (!u_I.allFinite() || !camera.Project(u_I, &uv_back, &J_uv_yI)) return std::nullopt;
  // On z = 1 the pixel depends on (x, y) only through the first two columns.
  const Eigen::Matrix2d J_uv_xy = J_uv_yI.leftCols<2>();
  // |det| relative to the entries' scale²: a folded-over distortion would make it vanish.
  if (!(std::abs(J_uv_xy.determinant()) > kMinRelativeDeterminant * J_uv_xy.squaredNorm())) {
    return std::nullopt;
  }
  Eigen::Matrix<double, 3, 2> du_duv = Eigen::Matrix<double, 3, 2>::Zero();
  du_duv.topRows<2>() = J_uv_xy.inverse();

  const double norm = u_I.norm();
  const Eigen::Vector3d h_I = u_I / norm;
  const Eigen::Matrix3d dh_I_du = (Eigen::Matrix3d::Identity() - h_I * h_I.transpose()) / norm;
  const Eigen::Matrix3d R_WI = core::RotationMatrixFromWxyz(q_WI_wxyz);

  RayInitialization out;
  out.ray_W = RayFeature::Make(p_WI_m, R_WI * h_I);
  out.J_p.middleRows<3>(RayFeature::kOriginOffset) = Eigen::Matrix3d::Identity();
  out.J_q.middleRows<3>(RayFeature::kDirectionOffset) = core::dRotate_dWxyz(q_WI_wxyz, h_I);
  out.J_uv.middleRows<3>(RayFeature::kDirectionOffset) = R_WI * dh_I_du * du_duv;
  if (!out.ray_W.allFinite() || !out.J_q.allFinite() || !out.J_uv.allFinite()) return std::nullopt;
  return out;
}

std::shared_ptr<RayFeature> AddRayFromPixel(const core::CameraModel& camera,
                                            const Eigen::Vector2d& uv_px, double sigma_px,
                                            EkfState* state, const ExposurePose* exposure) {
  CHECK(state != nullptr);
  std::optional<ExposurePose> at_state;
  const ExposurePose& pose = ExposureOrState(*state, exposure, &at_state);
  const std::optional<RayInitialization> init =
      RayFromPixel(camera, pose.p_WI_m, pose.q_WI_wxyz, uv_px);
  if (!init) return nullptr;
  const Eigen::Matrix<double, 6, 6> N =
      sigma_px * sigma_px * init->J_uv * init->J_uv.transpose();
  return state->AddRayFeature(init->ray_W, ExposurePoseBlocks(*state, pose, init->J_p, init->J_q), N);
}

}  // namespace mimic::backend
