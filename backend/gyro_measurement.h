#pragma once
// The gyroscope's measurement model (not in the paper, whose InertiaCube3 fuses its gyros
// internally and reports only an orientation): the state's angular velocity ω^W seen in the
// interface frame,
//   h_ω = R(q^WI)ᵀ ω^W,   z = R^IS ω^S,   R = σ_ω² I₃,
// with H = [∂h/∂q_WI, ∂h/∂ω_W] = [d(R(q)ᵀ ω)/dq, R(q)ᵀ]. The measurement is taken in I (not
// rotated into W with the orientation sensor's R^WO R^OS, as the accelerometer's is) so the
// sensor's orientation error (about 1° of yaw) does not scale with the rate: at 9 rad/s a 1°
// error would be 0.16 rad/s. The gyro bias is not in the state: it is small against σ_ω
// (the simulated unit: 2e-3 rad/s) and the orientation sensor bounds its effect on q.
// Why it is measured at all: between two orientation readings (33 ms) the motion model alone
// predicts the rotation, and the paper's shake changes ω by 9 rad/s within 50 ms.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "backend/ekf_state.h"
#include "backend/measurement_stack.h"

namespace mimic::backend {

// z = R^IS ω^S: the measured rate in the interface frame.
Eigen::Vector3d InterfaceRateFromGyro(const Eigen::Quaterniond& q_IS, const Eigen::Vector3d& w_S_radps);

// h_ω = R(q_WI)ᵀ ω_W and, optionally, its Jacobians (3x4 on q_WI, 3x3 on ω_W).
Eigen::Vector3d PredictInterfaceRate(const Eigen::Vector4d& q_WI_wxyz, const Eigen::Vector3d& w_W_radps,
                                     Eigen::Matrix<double, 3, 4>* H_q = nullptr,
                                     Eigen::Matrix3d* H_w = nullptr);

// Appends the 3 rows of a gyro measurement z = R^IS ω^S with R = sigma² I₃.
void AppendGyroMeasurement(const EkfState& state, const Eigen::Vector3d& w_I_measured_radps,
                           double sigma_radps, MeasurementStack* stack);

}  // namespace mimic::backend
