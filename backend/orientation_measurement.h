#pragma once
// The orientation sensor's measurement model (paper Sec. III.B): h_q = q^WI, the 4-vector
// (w, x, y, z), with R = σ_q² I₄ on the components. H = ∂h_q/∂q_WI = I₄, zero elsewhere.
//
// Frames (docs/design.md): the sensor reports q^OS (its frame S in its own gravity-aligned
// reference O); R^IS is the mounting; R^WO is fixed at bootstrap from the first vision pose.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "backend/ekf_state.h"
#include "backend/measurement_stack.h"

namespace mimic::backend {

// q and −q are the same rotation but not the same 4-vector: the innovation z − h must compare
// like with like, so the measurement is taken in the state's hemisphere: −q_m when
// dot(q_m, q_state) < 0, else q_m. Idempotent.
Eigen::Vector4d FlipToHemisphere(const Eigen::Vector4d& q_measured_wxyz,
                                 const Eigen::Vector4d& q_state_wxyz);

// The bootstrap alignment R^WO = R^WI R^IS (R^OS)⁻¹, as a quaternion q^WO = q^WI ⊗ q^IS ⊗ q^OS*.
Eigen::Quaterniond AlignSensorReference(const Eigen::Quaterniond& q_WI, const Eigen::Quaterniond& q_IS,
                                        const Eigen::Quaterniond& q_OS);

// The sensor's measurement of q^WI: q(R^WO R^OS R^SI) = q^WO ⊗ q^OS ⊗ q^IS* (not yet flipped).
Eigen::Quaterniond OrientationFromSensor(const Eigen::Quaterniond& q_WO, const Eigen::Quaterniond& q_OS,
                                         const Eigen::Quaterniond& q_IS);

// h_q(q_WI) = q_WI and, optionally, its Jacobian I₄.
Eigen::Vector4d PredictOrientation(const Eigen::Vector4d& q_WI_wxyz, Eigen::Matrix4d* H_q = nullptr);

// With the alignment correction δθ in the state (SensorAlignment: R^WO = R(δθ) R̂^WO), the
// measurement z = q̂^WO ⊗ q^OS ⊗ q^IS* made with the fixed R̂^WO equals q(δθ)* ⊗ q^WI, so
//   h_q(q_WI, δθ) = q(−δθ) ⊗ q_WI,
//   ∂h/∂q_WI = L(q(−δθ)),   ∂h/∂δθ = −R(q_WI) · ∂q(θ)/∂θ at θ = −δθ
// (L, R: the quaternion product matrices, p ⊗ q = L(p) q = R(q) p). At δθ = 0 this is the
// paper's h_q = q_WI.
Eigen::Vector4d PredictAlignedOrientation(const Eigen::Vector4d& q_WI_wxyz,
                                          const Eigen::Vector3d& dtheta_WO_rad,
                                          Eigen::Matrix4d* H_q = nullptr,
                                          Eigen::Matrix<double, 4, 3>* H_dtheta = nullptr);

// Appends the 4 rows of an orientation measurement (flipped to the state's hemisphere here)
// with R = sigma² I₄ (the paper), or with the given 4x4 R (orientation_noise.h; it is
// unchanged by the flip, being even in z). `alignment` (may be null: the paper's model) is the state's δθ, and
// q_WI_measured must then be made with the fixed R̂^WO.
void AppendOrientationMeasurement(const EkfState& state, const Eigen::Quaterniond& q_WI_measured,
                                  double sigma, MeasurementStack* stack,
                                  const SensorAlignment* alignment = nullptr);
void AppendOrientationMeasurement(const EkfState& state, const Eigen::Quaterniond& q_WI_measured,
                                  const Eigen::Matrix4d& R, MeasurementStack* stack,
                                  const SensorAlignment* alignment = nullptr);

}  // namespace mimic::backend
