#include "tools/eval/absolute_error.h"

#include <cmath>

#include "core/error.h"

namespace mimic::tools::eval {

namespace {
constexpr double kDegreesPerRadian = 180.0 / M_PI;
}  // namespace

double RotationAngleBetween_deg(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const Eigen::Quaterniond q_ab = q_a.conjugate() * q_b;
  // atan2 of the vector and scalar parts is accurate at small angles, where acos(w) is not;
  // |w| picks the shorter of the two equal rotations q and -q.
  return 2.0 * std::atan2(q_ab.vec().norm(), std::abs(q_ab.w())) * kDegreesPerRadian;
}

AbsoluteError ComputeAbsoluteError(const core::Trajectory& reference,
                                   const core::Trajectory& estimate,
                                   core::AlignmentMethod method, const Eigen::Vector3d& up) {
  if (reference.size() != estimate.size()) {
    throw core::Error("absolute error: " + std::to_string(reference.size()) +
                      " reference poses but " + std::to_string(estimate.size()) + " estimated");
  }
  if (reference.empty()) throw core::Error("absolute error: no matched poses");
  AbsoluteError result;
  result.method = method;
  result.S_RE = core::ComputeAlignment(method, core::PositionsOf(estimate),
                                       core::PositionsOf(reference), up);
  result.reference = reference;
  result.estimate_aligned = core::ApplyAlignment(result.S_RE, estimate);
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const core::StampedPose& ref = reference[i];
    const core::StampedPose& est = result.estimate_aligned[i];
    result.translation_m.push_back((ref.p_RB - est.p_RB).norm());
    result.rotation_deg.push_back(RotationAngleBetween_deg(ref.q_RB, est.q_RB));
  }
  result.translation = Summarize(result.translation_m);
  result.rotation = Summarize(result.rotation_deg);
  return result;
}

}  // namespace mimic::tools::eval
