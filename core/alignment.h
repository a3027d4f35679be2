#pragma once
// Aligning an estimated trajectory onto a reference one before comparing them.
//
// Every method finds the similarity S = (s, R, t) that minimizes
//   sum_i || p_ref_i - (s R p_est_i + t) ||^2
// over matched positions (the same least-squares objective evo and the TUM/KITTI tools use):
// - Umeyama SE(3): rotation and translation (s = 1); for metric estimates in another frame.
// - Umeyama Sim(3): also the scale; for monocular estimates of arbitrary scale.
// - Position + yaw: translation and a rotation about the gravity ("up") axis only (4 DoF),
//   for visual-inertial estimates whose roll and pitch are observable through gravity.
// - None: the identity, when the estimate is already in the reference frame (mimic's runs:
//   the known features define W, as in the paper).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/trajectory.h"

namespace mimic::core {

enum class AlignmentMethod { kNone, kSe3, kSim3, kPositionYaw };

// "none", "se3", "sim3", "posyaw". ParseAlignmentMethod throws core::Error naming the text and
// the allowed values.
AlignmentMethod ParseAlignmentMethod(const std::string& text);
std::string AlignmentMethodName(AlignmentMethod method);

// A similarity transform from the estimate's frame E into the reference frame R:
// p_R = scale * R_RE * p_E + t_RE.
struct Similarity3 {
  double scale = 1.0;
  Eigen::Matrix3d R_RE = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_RE = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& p_E) const { return scale * R_RE * p_E + t_RE; }
};

// Umeyama (IEEE PAMI 1991): the least-squares (s,) R, t taking `p_est` onto `p_ref`, matched by
// index. Throws core::Error when the sizes differ, there are fewer than 3 points, or the points
// are degenerate (all on a line, so the rotation is not determined).
Similarity3 UmeyamaAlignment(const std::vector<Eigen::Vector3d>& p_est,
                             const std::vector<Eigen::Vector3d>& p_ref, bool with_scale);

// Least-squares translation and rotation about `up` (a unit vector, the same in both frames)
// taking `p_est` onto `p_ref` (4 DoF). Throws core::Error when the sizes differ, there are
// fewer than 2 points, or the points have no horizontal spread (all on one vertical line), so
// the yaw is undetermined.
Similarity3 PositionYawAlignment(const std::vector<Eigen::Vector3d>& p_est,
                                 const std::vector<Eigen::Vector3d>& p_ref,
                                 const Eigen::Vector3d& up);

// Dispatches on `method`; `up` is used by kPositionYaw only.
Similarity3 ComputeAlignment(AlignmentMethod method, const std::vector<Eigen::Vector3d>& p_est,
                             const std::vector<Eigen::Vector3d>& p_ref,
                             const Eigen::Vector3d& up);

// The estimate's poses expressed in R: p' = s R p + t, q' = q(R) q (the scale does not act on
// orientations).
Trajectory ApplyAlignment(const Similarity3& S_RE, const Trajectory& trajectory_E);

// The positions of a trajectory, for the alignment functions.
std::vector<Eigen::Vector3d> PositionsOf(const Trajectory& trajectory);

}  // namespace mimic::core
