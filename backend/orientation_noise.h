#pragma once
// The orientation sensor's noise, in the two forms the estimators need. The sensor's error is
// a small rotation of its reading, z = q(e^W) ⊗ q_true with e^W ~ N(0, Σ_θ^W):
// - isotropic (the paper): R_q = σ_q² I on the quaternion's components, i.e. Σ_θ^W = (2σ_q)² I;
// - heading/tilt (a sensor spec such as the paper's Table I): Σ_θ^W = diag(σ_t², σ_h², σ_t²),
//   the heading error about the vertical y^W, tilt about the horizontal axes.
// In quaternion components, δz = ½ R(z) (0, e) = ½ G e with G = the last three columns of the
// right-product matrix R(z), so R_q = ¼ G Σ_θ Gᵀ + σ_n² z zᵀ. The last term gives the norm
// direction, which no rotation error reaches, a variance of its own (σ_n = the smallest σ_θ/2)
// so that R_q stays positive definite; with Σ_θ = 4σ_q² I this is exactly σ_q² I, since
// [z G] is orthonormal.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "backend/filter_options.h"

namespace mimic::backend {

// σ_θ of a rotation vector whose quaternion has σ_q on each component: q(θ) ≈ (1, θ/2).
inline constexpr double kRotationVectorPerQuaternionComponent = 2.0;

// Σ_θ^W [rad²] of the configured model.
Eigen::Matrix3d OrientationErrorCovariance_W(const MeasurementNoiseOptions& noise);
// R_q for the measured quaternion z (the filter's update).
Eigen::Matrix4d OrientationMeasurementCovariance(const MeasurementNoiseOptions& noise,
                                                 const Eigen::Quaterniond& z);

}  // namespace mimic::backend
