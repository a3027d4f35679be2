#pragma once
// Undelayed inverse-depth features (Civera, Davison and Montiel, "Inverse Depth Parametrization
// for Monocular SLAM", IEEE T-RO 2008), an alternative to the paper's particle initializer
// (MapManagementOptions::feature_initialization):
// - A new corner enters the state at once as InverseDepthFeature (ekf_variable.h): the anchor
//   x0 = p_WI, the angles of the ray h^W = R(q^WI) ĥ^I through the pixel, and ρ ~ N(ρ0, σ_ρ²)
//   whose 95 % interval reaches ρ ≤ 0 (infinity). From the first frame it is measured in the
//   EKF like a point: far and low-parallax features constrain the orientation while their
//   depth stays as uncertain as the parallax leaves it.
// - Angles: θ = atan2(h_x, h_z), φ = atan2(−h_y, √(h_x² + h_z²)), so with n² = |h|², r² = h_x² + h_z²
//     ∂θ/∂h = (h_z, 0, −h_x) / r²,   ∂φ/∂h = (h_x h_y / r, −r, h_z h_y / r) / n².
//   The pixel's noise enters through ∂(θ, φ)/∂h · ∂h/∂uv (RayFromPixel's Jacobians).
// - Conversion to a point once the depth's distribution is near Gaussian: Civera's linearity
//   index of the point's depth d along the ray from the current camera,
//     L = 4 σ_d / d₁ · |cos α|,   σ_d = σ_ρ / ρ²,
//   d₁ the distance from the current camera to the point and α the angle between the anchor's
//   ray m and the current one. L below max_linearity_index: y^W = x0 + m/ρ replaces it
//   (EkfState::ReplaceInverseDepthByPoint).

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "backend/ekf_state.h"
#include "backend/exposure_pose.h"
#include "core/camera.h"

namespace mimic::backend {

struct InverseDepthInitialization {
  InverseDepthFeature::Vector f_W = InverseDepthFeature::Vector::Zero();  // ρ = ρ0
  Eigen::Matrix<double, 6, 3> J_p = Eigen::Matrix<double, 6, 3>::Zero();   // ∂f/∂p_WI
  Eigen::Matrix<double, 6, 4> J_q = Eigen::Matrix<double, 6, 4>::Zero();   // ∂f/∂q_WI
  Eigen::Matrix<double, 6, 2> J_uv = Eigen::Matrix<double, 6, 2>::Zero();  // ∂f/∂uv
};

// The feature through pixel uv_px seen from (p_WI, q_WI) at inverse depth rho0_per_m;
// std::nullopt where RayFromPixel fails or the ray is vertical (θ undefined).
std::optional<InverseDepthInitialization> InverseDepthFromPixel(const core::CameraModel& camera,
                                                                const Eigen::Vector3d& p_WI_m,
                                                                const Eigen::Vector4d& q_WI_wxyz,
                                                                const Eigen::Vector2d& uv_px,
                                                                double rho0_per_m);

// Adds it to the state, correlated with the pose; N = J_uv σ_px² J_uvᵀ + σ_ρ² e_ρ e_ρᵀ.
// nullptr when InverseDepthFromPixel fails.
std::shared_ptr<InverseDepthFeature> AddInverseDepthFromPixel(const core::CameraModel& camera,
                                                              const Eigen::Vector2d& uv_px,
                                                              double sigma_px, double rho0_per_m,
                                                              double sigma_rho_per_m, EkfState* state,
                                                              const ExposurePose* exposure = nullptr);

// Civera's linearity index of the feature seen from p_WI (see above); +inf while ρ ≤ 0.
double LinearityIndex(const EkfState& state, const InverseDepthFeature& feature,
                      const Eigen::Vector3d& p_WI_m);

}  // namespace mimic::backend
