#pragma once
// Rotations for the filter: Hamilton quaternions, their rotation-vector exponential, and the
// Jacobians the motion and measurement models need.
//
// Conventions (docs/design.md, "Frames and conventions"):
// - Hamilton product, p ⊗ q = (pw qw − pv·qv, pw qv + qw pv + pv × qv); a unit q rotates a
//   vector x as q ⊗ (0, x) ⊗ q*, and q^WI rotates I-vectors into W.
// - Values are Eigen::Quaterniond. The filter state stores a quaternion as the 4-vector
//   (w, x, y, z) ("wxyz"); Eigen's own coeffs() order is (x, y, z, w), so always convert with
//   QuatToWxyz / QuatFromWxyz rather than touching coeffs().
// - A rotation vector θ means the rotation about axis θ/|θ| by angle |θ| (right-hand rule),
//   the paper's q(θ).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::core {

// ---- Storage form ---------------------------------------------------------------------------

inline constexpr double kRadiansPerDegree = EIGEN_PI / 180.0;

// (w, x, y, z) of q. No normalization either way.
Eigen::Vector4d QuatToWxyz(const Eigen::Quaterniond& q);
Eigen::Quaterniond QuatFromWxyz(const Eigen::Vector4d& q_wxyz);

// ---- Rotation vector <-> quaternion ---------------------------------------------------------

// q(θ) = (cos(|θ|/2), θ · sin(|θ|/2)/|θ|), a unit quaternion. Exact at and near θ = 0
// (a Taylor series replaces sin(|θ|/2)/|θ| for tiny angles, where the quotient is 0/0).
Eigen::Quaterniond QuatFromRotationVector(const Eigen::Vector3d& theta);

// The inverse of QuatFromRotationVector: θ with |θ| in [0, π]. q need not be unit (it is
// normalized first; q must not be zero), and q and −q give the same θ (both are the same
// rotation; the one with w >= 0 is used). Exact near the identity.
Eigen::Vector3d RotationVectorFromQuat(const Eigen::Quaterniond& q);

// d wxyz(q(θ)) / dθ, analytic; exact at and near θ = 0 (where it is [0; I/2]).
Eigen::Matrix<double, 4, 3> dQuatFromRotationVector_dTheta(const Eigen::Vector3d& theta);

// ---- Quaternion product as a matrix ---------------------------------------------------------

// wxyz(p ⊗ q) = QuatLeftMatrix(p) * wxyz(q) = QuatRightMatrix(q) * wxyz(p).
// These are also the Jacobians of the product w.r.t. its right and left factor.
Eigen::Matrix4d QuatLeftMatrix(const Eigen::Quaterniond& p);
Eigen::Matrix4d QuatRightMatrix(const Eigen::Quaterniond& q);

// ---- Normalization --------------------------------------------------------------------------

// v / |v|. v must not be zero (checked: a zero quaternion is a bug upstream, not bad input).
Eigen::Vector4d NormalizeWxyz(const Eigen::Vector4d& v);
// d(v/|v|)/dv = (I − n nᵀ)/|v| with n = v/|v|; used to carry the state covariance through the
// renormalization after an update.
Eigen::Matrix4d NormalizationJacobian(const Eigen::Vector4d& v);

// ---- Rotation matrix and rotating vectors ---------------------------------------------------

// The quadratic-form rotation matrix of q = (w, x, y, z):
//   [w²+x²−y²−z²   2(xy−wz)      2(xz+wy)   ]
//   [2(xy+wz)      w²−x²+y²−z²   2(yz−wx)   ]
//   [2(xz−wy)      2(yz+wx)      w²−x²−y²+z²]
// For a unit q this is the rotation matrix of q. The formula is NOT normalized: for a general
// q it equals |q|² · R(q/|q|). Callers pass unit quaternions (the filter renormalizes its
// state after each update); the point of the quadratic form is that it, and the Jacobians
// below, are polynomials defined everywhere.
Eigen::Matrix3d RotationMatrixFromWxyz(const Eigen::Vector4d& q_wxyz);

// d(R(q)·x)/dq and d(R(q)ᵀ·x)/dq (3x4, columns w, x, y, z), with R(q) the quadratic form
// above, so these are exact derivatives of RotationMatrixFromWxyz(q) * x (resp. its transpose)
// for any q. At a unit q they agree with the derivative of the truly normalized rotation
// R(q/|q|)·x along every direction tangent to the unit sphere; along q itself they differ
// (the quadratic form grows as |q|², a normalized rotation does not). For the derivative of
// the normalized rotation at any q, use dRotate_dWxyz(NormalizeWxyz(q), x) *
// NormalizationJacobian(q).
// The image measurement model y^I = R(q^WI)ᵀ (y^W − p^W) uses dRotateInverse_dWxyz.
Eigen::Matrix<double, 3, 4> dRotate_dWxyz(const Eigen::Vector4d& q_wxyz, const Eigen::Vector3d& x);
Eigen::Matrix<double, 3, 4> dRotateInverse_dWxyz(const Eigen::Vector4d& q_wxyz,
                                                 const Eigen::Vector3d& x);

// The cross-product matrix: Skew(a) * b = a × b.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// ---- Interface yaw and pitch (the robot head's pan and tilt targets) ------------------------

// The interface frame I has x left, y up, z along the optical axis; the world W has x left,
// y up, z forward. With the optical axis in W, d = R^WI (0, 0, 1):
//   yaw   = atan2(d.x, d.z)               rotation about W's y axis; positive to the left
//                                          (a positive rotation about +y swings +z toward +x),
//   pitch = atan2(d.y, hypot(d.x, d.z))   elevation of the axis; positive looking up.
// Both depend only on the optical axis, so a roll of the interface about its own z axis
// (q^WI ⊗ q(α·e_z)) leaves them unchanged. Yaw is in (−π, π], pitch in [−π/2, π/2]; at
// pitch ±π/2 the yaw is undefined and atan2 returns whatever the rounding gives.
// q_WI need not be unit (the direction of d is scale-invariant) but must not be zero.
struct YawPitch {
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
};
double InterfaceYaw_rad(const Eigen::Quaterniond& q_WI);
// The rotation about y (the vertical) nearest to q in the chordal sense: R_y(ψ) maximizing
// trace(R_y(ψ)ᵀ R(q)), ψ = atan2(R02 − R20, R00 + R22).
Eigen::Quaterniond RotationAboutVertical(const Eigen::Quaterniond& q);
double InterfacePitch_rad(const Eigen::Quaterniond& q_WI);
YawPitch YawPitchOf(const Eigen::Quaterniond& q_WI);

}  // namespace mimic::core
