#pragma once
// The interface block of the state (paper Sec. III.A): x_I = (p^W, q^WI, v^W, ω^W, a^W, b^W),
// 3 + 4 + 3 + 3 + 3 + 3 = 19 numbers, and the layout of that block in one place.
//
// The motion model is a function of this block alone, so it works on the plain 19-vector;
// everything that addresses the whole state (features included) goes through the typed
// variables of EkfState, which places the interface block at rows 0..18 with this layout.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::backend {

// Where each quantity sits inside the 19-dim interface block (and inside F = ∂f/∂x_I).
struct InterfaceLayout {
  static constexpr int kPosition = 0;         // p^W_I, m
  static constexpr int kOrientation = 3;      // q^WI, Hamilton (w, x, y, z)
  static constexpr int kVelocity = 7;         // v^W, m/s
  static constexpr int kAngularVelocity = 10; // ω^W, rad/s, in W
  static constexpr int kAcceleration = 13;    // a^W, m/s²
  static constexpr int kAccelBias = 16;       // b^W, m/s², the accelerometer bias in W
  static constexpr int kSize = 19;
};

// The noise vector of Armesto's model, n = (j^W, ᾱ^W, b̄'^W) (paper Sec. III.A).
struct ProcessNoiseLayout {
  static constexpr int kJerk = 0;          // j^W, m/s³
  static constexpr int kAngularAccel = 3;  // ᾱ^W, rad/s²
  static constexpr int kBiasRate = 6;      // b̄'^W, m/s³
  static constexpr int kSize = 9;
};

using InterfaceVector = Eigen::Matrix<double, InterfaceLayout::kSize, 1>;
using InterfaceMatrix = Eigen::Matrix<double, InterfaceLayout::kSize, InterfaceLayout::kSize>;
using ProcessNoiseVector = Eigen::Matrix<double, ProcessNoiseLayout::kSize, 1>;
using ProcessNoiseMatrix = Eigen::Matrix<double, ProcessNoiseLayout::kSize, ProcessNoiseLayout::kSize>;
using InterfaceNoiseJacobian = Eigen::Matrix<double, InterfaceLayout::kSize, ProcessNoiseLayout::kSize>;

// The same block with named members, for callers (bootstrap, simulation, reports).
struct InterfaceState {
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_W_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_W_mps2 = Eigen::Vector3d::Zero();

  InterfaceVector ToVector() const;
  static InterfaceState FromVector(const InterfaceVector& x_I);
};

// Standard deviations of the interface state at bootstrap.
struct InterfaceSigmas {
  double position_m = 0.0;
  double orientation_rad = 0.0;  // of a small rotation δθ^W applied on the left: q(δθ) ⊗ q
  double velocity_mps = 0.0;
  double angular_velocity_radps = 0.0;
  double accel_mps2 = 0.0;
  double bias_mps2 = 0.0;
};

// The 19x19 covariance of independent errors with these sigmas. The orientation error is a
// world-frame rotation vector δθ ~ N(0, σ² I) with q = q(δθ) ⊗ q̂, so
//   P_qq = J σ² Jᵀ,  J = ∂ wxyz(q(δθ) ⊗ q̂)/∂δθ at 0 = QuatRightMatrix(q̂) · [0ᵀ; I/2],
// a rank-3 matrix tangent to the unit sphere at q̂.
InterfaceMatrix InterfaceCovariance(const Eigen::Quaterniond& q_WI, const InterfaceSigmas& sigmas);

}  // namespace mimic::backend
