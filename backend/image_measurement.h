#pragma once
// The image measurement model of a map feature (paper Sec. III.B, MonoSLAM):
//   y^I = R^IW(q^WI) (y^W − p^W),   h_y = Project(y^I)   (the camera model, distortion included),
// with R^IW = R(q)ᵀ, R(q) the quadratic-form rotation matrix of core/rotation.h (exactly the
// rotation for the unit q the filter keeps). Chain rule, with J = ∂uv/∂y^I (2x3, from the camera):
//   ∂h/∂p^W = −J R(q)ᵀ,   ∂h/∂q = J ∂(R(q)ᵀ d)/∂q |_{d = y^W − p^W},   ∂h/∂y^W = J R(q)ᵀ.
// A partially initialized feature (RayFeature) is measured at a hypothesised depth λ as the
// point y^W = r^W + λ h^W, so ∂h/∂(r, h) = ∂h/∂y^W · [I, λ I]. R = σ_px² I₂.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "backend/ekf_state.h"
#include "backend/exposure_pose.h"
#include "backend/measurement_stack.h"
#include "core/camera.h"

namespace mimic::backend {

// The projection of a direction d^W seen from the camera's orientation (the camera's centre
// at d's origin): d^I = R^IW d^W, uv = Project(d^I); Project is invariant to d's scale, which
// is what lets an inverse-depth feature be projected as ρ (y^W − p^W) without dividing by ρ.
struct DirectionProjection {
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();
  Eigen::Vector3d d_I = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 2, 3> H_d = Eigen::Matrix<double, 2, 3>::Zero();  // ∂uv/∂d^W
  Eigen::Matrix<double, 2, 4> H_q = Eigen::Matrix<double, 2, 4>::Zero();  // ∂uv/∂q_WI (wxyz)
};
std::optional<DirectionProjection> ProjectWorldDirection(const core::CameraModel& camera,
                                                         const Eigen::Vector4d& q_WI_wxyz,
                                                         const Eigen::Vector3d& d_W);

// The projection of one world point and its Jacobians.

struct PointProjection {
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();
  Eigen::Vector3d y_I_m = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 2, 3> H_p = Eigen::Matrix<double, 2, 3>::Zero();  // ∂uv/∂p_WI
  Eigen::Matrix<double, 2, 4> H_q = Eigen::Matrix<double, 2, 4>::Zero();  // ∂uv/∂q_WI (wxyz)
  Eigen::Matrix<double, 2, 3> H_y = Eigen::Matrix<double, 2, 3>::Zero();  // ∂uv/∂y_W
};

// std::nullopt when the camera cannot project the point (behind it, outside the model's
// domain, non-finite); a projection outside the image is still returned (use IsInImage).
std::optional<PointProjection> ProjectWorldPoint(const core::CameraModel& camera,
                                                 const Eigen::Vector3d& p_WI_m,
                                                 const Eigen::Vector4d& q_WI_wxyz,
                                                 const Eigen::Vector3d& y_W_m);

// The predicted measurement of one feature in the current state: what the frontend needs for
// the 3σ search ellipse (uv, S) and what the update needs (the Jacobian blocks, R).
struct ImagePrediction {
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();
  double depth_m = 0.0;                             // y^I_z, along the optical axis
  std::vector<JacobianBlock> H;  // w.r.t. p_WI, q_WI (with a time offset also v_W, w_W, a_W, t_d), the feature
  Eigen::Matrix2d R_px2 = Eigen::Matrix2d::Zero();  // σ_px² I
  Eigen::Matrix2d S_px2 = Eigen::Matrix2d::Zero();  // H P Hᵀ + R from the sparse H, O(1) in the map size
};

// `exposure`: the pose the frame was taken from (exposure_pose.h: with a time offset in the
// state, extrapolated to the exposure, and the Jacobians carried to the state); null: the
// state's pose.
std::optional<ImagePrediction> PredictPointFeature(const EkfState& state,
                                                   const core::CameraModel& camera,
                                                   const PointFeature& feature, double sigma_px,
                                                   const ExposurePose* exposure = nullptr);
// The ray feature seen at depth_m along its line (one depth-initialization particle).
std::optional<ImagePrediction> PredictRayFeature(const EkfState& state,
                                                 const core::CameraModel& camera,
                                                 const RayFeature& feature, double depth_m,
                                                 double sigma_px,
                                                 const ExposurePose* exposure = nullptr);

// The inverse-depth feature (backend/inverse_depth.h): d^W = ρ (x0 − p^W) + m(θ, φ), so
//   ∂h/∂p^W = −ρ H_d,   ∂h/∂x0 = ρ H_d,   ∂h/∂(θ, φ) = H_d ∂m/∂(θ, φ),   ∂h/∂ρ = H_d (x0 − p^W),
// with H_d = ∂uv/∂d^W (ProjectWorldDirection). depth_m is +inf for a feature at ρ ≤ 0 in front.
std::optional<ImagePrediction> PredictInverseDepthFeature(const EkfState& state,
                                                          const core::CameraModel& camera,
                                                          const InverseDepthFeature& feature,
                                                          double sigma_px,
                                                          const ExposurePose* exposure = nullptr);

// Appends the 2 rows of a matched feature: z = the measured pixel, h = prediction.uv_px.
void AppendImageMeasurement(const ImagePrediction& prediction, const Eigen::Vector2d& uv_measured_px,
                            MeasurementStack* stack);

}  // namespace mimic::backend
