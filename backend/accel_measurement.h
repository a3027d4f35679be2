#pragma once
// The accelerometer's measurement model (paper Sec. III.B): h_a = a^W + b^W, R = σ_a² I₃, with
// H = [∂h/∂a_W, ∂h/∂b_W] = [I, I], zero elsewhere.
//
// The accelerometer reports the specific force f^S in its frame S (what it feels: a − g, so
// +g up at rest). The world-frame measurement the model compares with is
//   a_m^W = R^WO R^OS f^S + g^W,   g^W = (0, −g, 0)  (W has y up),
// using the orientation sensor's own rotation R^WO R^OS (docs/design.md), so a_m^W = 0 at rest.
// The lever arm between S and I is neglected, as in the paper.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "backend/ekf_state.h"
#include "backend/measurement_stack.h"

namespace mimic::backend {

// g^W = (0, −gravity_mps2, 0).
Eigen::Vector3d GravityInWorld(double gravity_mps2);

// a_m^W = R^WO R^OS f^S + g^W.
Eigen::Vector3d WorldAccelFromSpecificForce(const Eigen::Quaterniond& q_WO,
                                            const Eigen::Quaterniond& q_OS,
                                            const Eigen::Vector3d& f_S_mps2, double gravity_mps2);

// h_a = a_W + b_W and, optionally, its Jacobians (both I₃).
Eigen::Vector3d PredictAcceleration(const Eigen::Vector3d& a_W_mps2, const Eigen::Vector3d& b_W_mps2,
                                    Eigen::Matrix3d* H_a = nullptr, Eigen::Matrix3d* H_b = nullptr);

// With the alignment correction δθ in the state (SensorAlignment: R^WO = R(δθ) R̂^WO), the
// measurement a_m^W = R̂^WO R^OS f^S + g^W made with the fixed R̂^WO sees the specific force
// rotated by R(δθ)ᵀ, so with s = a^W + b^W − g^W (the specific force in W):
//   h_a(a, b, δθ) = R(δθ)ᵀ s + g^W,
//   ∂h/∂a = ∂h/∂b = R(δθ)ᵀ,   ∂h/∂δθ = ∂(R(q)ᵀ s)/∂q · ∂q(θ)/∂θ at q = q(δθ).
// At δθ = 0 this is the paper's h_a = a^W + b^W.
Eigen::Vector3d PredictAlignedAcceleration(const Eigen::Vector3d& a_W_mps2,
                                           const Eigen::Vector3d& b_W_mps2,
                                           const Eigen::Vector3d& dtheta_WO_rad, double gravity_mps2,
                                           Eigen::Matrix3d* H_a = nullptr,
                                           Eigen::Matrix3d* H_b = nullptr,
                                           Eigen::Matrix3d* H_dtheta = nullptr);

// Appends the 3 rows of an acceleration measurement a_m^W with R = sigma² I₃. `alignment`
// (may be null: the paper's model) is the state's δθ, and a_m^W must then be made with the
// fixed R̂^WO; gravity_mps2 is used only with an alignment.
void AppendAccelerationMeasurement(const EkfState& state, const Eigen::Vector3d& a_W_measured_mps2,
                                   double sigma_mps2, MeasurementStack* stack,
                                   const SensorAlignment* alignment = nullptr,
                                   double gravity_mps2 = 0.0);

}  // namespace mimic::backend
