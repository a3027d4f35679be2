#include "backend/inverse_depth.h"

#include <glog/logging.h>

#include <cmath>
#include <limits>

#include "backend/feature_initialization.h"

namespace mimic::backend {

namespace {

// ∂(θ, φ)/∂h for the angles of InverseDepthFeature::Angles (derivation in the header).
Eigen::Matrix<double, 2, 3> dAngles_dDirection(const Eigen::Vector3d& h) {
  const double r2 = h.x() * h.x() + h.z() * h.z();
  const double r = std::sqrt(r2);
  const double n2 = h.squaredNorm();
  Eigen::Matrix<double, 2, 3> J;
  J << h.z() / r2, 0.0, -h.x() / r2,
      h.x() * h.y() / (r * n2), -r / n2, h.z() * h.y() / (r * n2);
  return J;
}

}  // namespace

std::optional<InverseDepthInitialization> InverseDepthFromPixel(const core::CameraModel& camera,
                                                                const Eigen::Vector3d& p_WI_m,
                                                                const Eigen::Vector4d& q_WI_wxyz,
                                                                const Eigen::Vector2d& uv_px,
                                                                double rho0_per_m) {
  const std::optional<RayInitialization> ray = RayFromPixel(camera, p_WI_m, q_WI_wxyz, uv_px);
  if (!ray) return std::nullopt;
  const Eigen::Vector3d h_W = RayFeature::Direction(ray->ray_W);
  // θ is undefined along ±y (straight up or down): such a ray cannot be parametrized.
  if (!(std::hypot(h_W.x(), h_W.z()) > 0.0)) return std::nullopt;
  const Eigen::Matrix<double, 2, 3> dA_dh = dAngles_dDirection(h_W);
  const auto dh = [](const auto& J) { return J.template middleRows<3>(RayFeature::kDirectionOffset); };

  InverseDepthInitialization out;
  out.f_W << p_WI_m, InverseDepthFeature::Angles(h_W), rho0_per_m;
  out.J_p.middleRows<3>(InverseDepthFeature::kAnchorOffset) = Eigen::Matrix3d::Identity();
  out.J_q.middleRows<2>(InverseDepthFeature::kAzimuthOffset) = dA_dh * dh(ray->J_q);
  out.J_uv.middleRows<2>(InverseDepthFeature::kAzimuthOffset) = dA_dh * dh(ray->J_uv);
  if (!out.f_W.allFinite() || !out.J_q.allFinite() || !out.J_uv.allFinite()) return std::nullopt;
  return out;
}

std::shared_ptr<InverseDepthFeature> AddInverseDepthFromPixel(const core::CameraModel& camera,
                                                              const Eigen::Vector2d& uv_px,
                                                              double sigma_px, double rho0_per_m,
                                                              double sigma_rho_per_m, EkfState* state,
                                                              const ExposurePose* exposure) {
  CHECK(state != nullptr);
  std::optional<ExposurePose> at_state;
  const ExposurePose& pose = ExposureOrState(*state, exposure, &at_state);
  const std::optional<InverseDepthInitialization> init =
      InverseDepthFromPixel(camera, pose.p_WI_m, pose.q_WI_wxyz, uv_px, rho0_per_m);
  if (!init) return nullptr;
  Eigen::Matrix<double, 6, 6> N = sigma_px * sigma_px * init->J_uv * init->J_uv.transpose();
  N(InverseDepthFeature::kInverseDepthOffset, InverseDepthFeature::kInverseDepthOffset) +=
      sigma_rho_per_m * sigma_rho_per_m;
  return state->AddInverseDepthFeature(init->f_W,
                                       ExposurePoseBlocks(*state, pose, init->J_p, init->J_q), N);
}

double LinearityIndex(const EkfState& state, const InverseDepthFeature& feature,
                      const Eigen::Vector3d& p_WI_m) {
  const InverseDepthFeature::Vector f = state.Value(feature);
  const double rho = InverseDepthFeature::InverseDepth(f);
  if (!(rho > 0.0)) return std::numeric_limits<double>::infinity();
  const int i = InverseDepthFeature::kInverseDepthOffset;
  const double sigma_rho = std::sqrt(std::max(0.0, state.Covariance(feature)(i, i)));
  const double sigma_d = sigma_rho / (rho * rho);
  const Eigen::Vector3d m = InverseDepthFeature::Direction(f);
  const Eigen::Vector3d ray_now = InverseDepthFeature::Point(f) - p_WI_m;
  const double d1 = ray_now.norm();
  if (!(d1 > 0.0)) return std::numeric_limits<double>::infinity();
  const double cos_alpha = m.dot(ray_now) / d1;
  return 4.0 * sigma_d / d1 * std::abs(cos_alpha);
}

}  // namespace mimic::backend
