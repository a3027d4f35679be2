#pragma once
// Absolute trajectory error (APE/ATE) of matched poses after an alignment, as evo's
// `evo_ape ... -r trans_part` (translation) and `-r angle_deg` (rotation) compute it:
// translation error ||p_ref - p_est'||, rotation error the angle of q_ref^-1 ⊗ q_est', where
// est' is the estimate after the alignment S_RE onto the reference.

#include <Eigen/Core>
#include <vector>

#include "core/alignment.h"
#include "core/time.h"
#include "core/trajectory.h"
#include "tools/eval/statistics.h"

namespace mimic::tools::eval {

struct AbsoluteError {
  core::AlignmentMethod method = core::AlignmentMethod::kNone;
  core::Similarity3 S_RE;                 // estimate frame -> reference frame
  core::Trajectory reference;             // the matched reference poses
  core::Trajectory estimate_aligned;      // the matched estimate poses, aligned
  std::vector<double> translation_m;      // per pair
  std::vector<double> rotation_deg;       // per pair
  ErrorStatistics translation;            // [m]
  ErrorStatistics rotation;               // [deg]
};

// `reference` and `estimate` are matched by index (see core/association.h). The alignment
// is computed on all the pairs; `up` (unit, reference frame) is used by posyaw only.
// Throws core::Error when the alignment is degenerate or there is no pair.
AbsoluteError ComputeAbsoluteError(const core::Trajectory& reference,
                                   const core::Trajectory& estimate,
                                   core::AlignmentMethod method, const Eigen::Vector3d& up);

// The angle of the rotation q_a^-1 ⊗ q_b, in [0, 180] degrees.
double RotationAngleBetween_deg(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b);

}  // namespace mimic::tools::eval
