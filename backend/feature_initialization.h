#pragma once
// Entering new features into the state (MonoSLAM's partially initialized feature):
// a pixel seen for the first time becomes Davison's 3-D line (RayFeature) through the camera
// centre, r^W = p^W, h^W = R(q^WI) ĥ^I with ĥ^I = u^I/|u^I| and u^I = Unproject(uv) (z = 1).
// Its Jacobians:
//   ∂r/∂p = I,  ∂h/∂q = ∂(R(q) ĥ^I)/∂q,
//   ∂h/∂uv = R(q) · (I − ĥĥᵀ)/|u^I| · ∂u^I/∂uv,  ∂u^I/∂uv = [(∂uv/∂(x, y))⁻¹; 0 0],
// the last from the projection's own Jacobian at u^I (on the plane z = 1, Project and Unproject
// are inverse maps, so their Jacobians are inverse matrices). The pixel noise enters as
// N_hh = ∂h/∂uv · σ² I · ∂h/∂uvᵀ. The depth stays with the frontend's particles until
// EkfState::ReplaceRayByPoint turns the line into a point.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "backend/ekf_state.h"
#include "backend/exposure_pose.h"
#include "core/camera.h"

namespace mimic::backend {

struct RayInitialization {
  RayFeature::Vector ray_W = RayFeature::Vector::Zero();
  Eigen::Matrix<double, 6, 3> J_p = Eigen::Matrix<double, 6, 3>::Zero();    // ∂ray/∂p_WI
  Eigen::Matrix<double, 6, 4> J_q = Eigen::Matrix<double, 6, 4>::Zero();    // ∂ray/∂q_WI
  Eigen::Matrix<double, 6, 2> J_uv = Eigen::Matrix<double, 6, 2>::Zero();   // ∂ray/∂uv
};

// The line through pixel uv_px seen from (p_WI, q_WI). std::nullopt when the camera cannot
// invert the pixel (its ray does not project back to it: outside the model's domain).
std::optional<RayInitialization> RayFromPixel(const core::CameraModel& camera,
                                              const Eigen::Vector3d& p_WI_m,
                                              const Eigen::Vector4d& q_WI_wxyz,
                                              const Eigen::Vector2d& uv_px);

// Adds the line through uv_px (pixel noise sigma_px) to the state, correlated with the pose.
// nullptr when RayFromPixel fails.
std::shared_ptr<RayFeature> AddRayFromPixel(const core::CameraModel& camera,
                                            const Eigen::Vector2d& uv_px, double sigma_px,
                                            EkfState* state,
                                            const ExposurePose* exposure = nullptr);

}  // namespace mimic::backend
