#pragma once
// The gyroscope between two keyframes: the rotation of the interface from t_i to t_j,
//   R_WI(t_j) = R_WI(t_i) ΔR^I,   ΔR^I = Π_m Exp(ω̄_m h_m),
// with the rate in I, ω^I = R^IS ω^S, linear between samples (sample_interpolation.h) and ω̄_m
// its mean over each knot interval h_m. The filter estimates no gyro bias, and neither does the smoother: over a
// keyframe interval the bias (mrad/s) moves the rotation far less than the white noise does.
//
// Noise: to first order the rotation vector of ΔR^S is Σ_k w_k ω_k, w_k the integral of sample
// k's interpolation weight over [t_i, t_j] (the accelerometer's Δv weights). With white noise of
// σ_g per sample on each axis (the filter's R_w) it has covariance σ_g² Σ w_k² I₃; an isotropic
// covariance is the same after any rotation, so it applies to the residual in I_j as it is.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/time.h"

namespace mimic::backend::smoother {

struct RateSample {
  core::Timestamp_ns t_ns = 0;
  Eigen::Vector3d w_I_radps = Eigen::Vector3d::Zero();  // the gyroscope's reading, R^IS ω^S
};

struct PreintegratedRotation {
  double dt_s = 0.0;
  Eigen::Quaterniond dq_I = Eigen::Quaterniond::Identity();  // ΔR^I: q_WI(t_j) = q_WI(t_i) ⊗ dq_I
  Eigen::Matrix3d covariance_rad2 = Eigen::Matrix3d::Zero();  // of ΔR^I's rotation vector
};

// Integrates over [t_i_ns, t_j_ns] (t_j > t_i). `samples` in time order and non-empty;
// sigma_gyro_radps > 0.
PreintegratedRotation PreintegrateGyro(const std::vector<RateSample>& samples,
                                       core::Timestamp_ns t_i_ns, core::Timestamp_ns t_j_ns,
                                       double sigma_gyro_radps);

}  // namespace mimic::backend::smoother
