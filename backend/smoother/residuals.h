#pragma once
// The smoother's residuals, each whitened by the configured noise (so a consistent residual
// block is χ²(its size)), over these parameter blocks:
//   p_WI  (3)  the interface's position in W, m
//   q_WI  (4)  its orientation, (w, x, y, z), on WorldRotationManifold
//   v_W   (3)  its velocity in W, m/s
//   b_W   (3)  the world-frame accelerometer bias (the paper's b^W), m/s²
//   dtheta_WO (3)  the correction of the orientation sensor's alignment, R^WO = R(δθ) R̂^WO,
//              one block for the whole run (the filter's SensorAlignment)
//   p_W   (3)  a point feature in W, m
//   s     (1)  the scale of the camera's focal lengths against the calibration's, f = s f̂ (one
//              block for the whole run; held at 1 unless smoother.sigma_focal_scale > 0)
//
//   reprojection   r = (c + s (π(R_WIᵀ (p_W − p_WI)) − c) − z_px) / σ_px, c the principal
//                  point                                               2   (analytic Jacobian)
//   orientation    r = θ(q_WI ⊗ (q(δθ) ⊗ ẑ_WI)⁻¹) / σ_θ              3   (automatic)
//   accelerometer  the (Δp, Δv) of accel_preintegration.h against p, v, b of the two keyframes,
//                  whitened by its covariance, and the bias walk (b_j − b_i)/(σ_b' √T)   9
//   gyroscope      r = L⁻¹ θ(ΔR^I⁻¹ ⊗ q_WI,i⁻¹ ⊗ q_WI,j), ΔR^I of gyro_preintegration.h,
//                  Σ = L Lᵀ its covariance (in I_j)                                     3   (automatic)
//
// The orientation sensor's σ: the filter's R_q = σ_q² I on the quaternion's components is
// σ_θ = 2 σ_q on the rotation vector (q(θ) ≈ (1, θ/2)).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/sized_cost_function.h>
#include <memory>

#include "backend/smoother/accel_preintegration.h"
#include "backend/smoother/gyro_preintegration.h"
#include "core/camera.h"

namespace mimic::backend::smoother {

// Blocks p_WI, q_WI, p_W, s. `camera` must outlive the cost function.
//
// Why s scales the image about the principal point: for the pinhole with radial-tangential
// distortion u = cu + fu xd, v = cv + fv yd, with the distortion applied to normalized
// coordinates, so f = s f̂ gives exactly c + s (π̂ − c). (For Davison's radial model, whose
// distortion acts on pixel radii, it is a uniform magnification error instead.)
class ReprojectionCost final : public ceres::SizedCostFunction<2, 3, 4, 3, 1> {
 public:
  ReprojectionCost(const core::CameraModel& camera, const Eigen::Vector2d& z_px, double sigma_px);
  // False (the step is rejected) when the point is not in front of the camera.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const core::CameraModel& camera_;
  Eigen::Vector2d z_px_;
  Eigen::Vector2d c_px_;  // the principal point
  double inv_sigma_px_;
};

// Blocks q_WI, dtheta_WO. z_WI = q̂^WO ⊗ q^OS ⊗ q^IS* (OrientationFromSensor), sigma_rad = σ_θ.
std::unique_ptr<ceres::CostFunction> MakeOrientationCost(const Eigen::Quaterniond& z_WI,
                                                         double sigma_rad);
// The same with an anisotropic error covariance Σ_θ^W (the heading/tilt model): r = L⁻¹ θ,
// Σ_θ = L Lᵀ.
std::unique_ptr<ceres::CostFunction> MakeOrientationCost(const Eigen::Quaterniond& z_WI,
                                                         const Eigen::Matrix3d& covariance_W_rad2);

// Blocks p_i, v_i, b_i, p_j, v_j, b_j, dtheta_WO. gravity_mps2: g^W = (0, −gravity, 0);
// sigma_bias_rate_mps3: the filter's σ_b' (random walk of the bias).
std::unique_ptr<ceres::CostFunction> MakeAccelerationCost(const PreintegratedAccel& preintegrated,
                                                          double gravity_mps2,
                                                          double sigma_bias_rate_mps3);

// Blocks q_i, q_j (the two keyframes' q_WI).
std::unique_ptr<ceres::CostFunction> MakeGyroCost(const PreintegratedRotation& preintegrated);

}  // namespace mimic::backend::smoother
