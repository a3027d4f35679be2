#pragma once
// The accelerometer between two keyframes, integrated in the world frame (the paper's model
// h_a = a^W + b^W, with the measurement already rotated into W by the orientation sensor, so
// no rotation enters the integral and no IMU preintegration on SO(3) is needed).
//
// Each sample holds s^W = R̂^WO R^OS f^S, the specific force turned into W with the current
// alignment R̂^WO. The true acceleration is a^W = R(δθ) s^W + g^W − b^W (δθ the alignment's
// correction, R^WO = R(δθ) R̂^WO). Between samples s^W is interpolated linearly, so over
// [t_i, t_j] with T = t_j − t_i
//   v_j = v_i + R(δθ) Δv + (g − b) T,          Δv = ∫ s dt
//   p_j = p_i + v_i T + R(δθ) Δp + (g − b) T²/2, Δp = ∫∫ s = ∫ (t_j − τ) s(τ) dτ.
// Both integrals are linear in the samples, Δv = Σ w_k s_k and Δp = Σ u_k s_k, and with white
// noise of σ_a per sample (the filter's R_a) their covariance is σ_a² Σ [u²  uw; uw  w²] ⊗ I₃.

#include <Eigen/Core>
#include <vector>

#include "core/time.h"

namespace mimic::backend::smoother {

struct WorldAccelSample {
  core::Timestamp_ns t_ns = 0;
  Eigen::Vector3d s_W_mps2 = Eigen::Vector3d::Zero();  // R̂^WO R^OS f^S (gravity not added)
};

struct PreintegratedAccel {
  double dt_s = 0.0;
  Eigen::Vector3d dp_W_m = Eigen::Vector3d::Zero();    // Δp
  Eigen::Vector3d dv_W_mps = Eigen::Vector3d::Zero();  // Δv
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  // of (Δp, Δv)
};

// Integrates over [t_i_ns, t_j_ns] (t_j > t_i). `samples` must be in time order and non-empty;
// before the first and after the last sample the nearest one is held. sigma_accel_mps2 > 0.
PreintegratedAccel PreintegrateAccel(const std::vector<WorldAccelSample>& samples,
                                     core::Timestamp_ns t_i_ns, core::Timestamp_ns t_j_ns,
                                     double sigma_accel_mps2);

}  // namespace mimic::backend::smoother
