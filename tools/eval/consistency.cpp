#include "tools/eval/consistency.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/association.h"
#include "core/rotation.h"

namespace mimic::tools::eval {

namespace {
constexpr double kPoseDof = 3.0;
}  // namespace

double Nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return e.dot(llt.solve(e));
}

Eigen::Vector3d OrientationError_W(const Eigen::Quaterniond& q_true, const Eigen::Quaterniond& q_est) {
  return core::RotationVectorFromQuat(q_true * q_est.conjugate());
}

ConsistencyResult ComputeConsistency(const core::Trajectory& reference,
                                     const core::Trajectory& estimate,
                                     const std::vector<PoseCovariance>& covariances,
                                     const core::Similarity3& S_RE,
                                     const ConsistencyOptions& options) {
  ConsistencyResult result;
  result.rows = covariances.size();
  result.bounds = core::TwoSidedChiSquareInterval(kPoseDof, options.confidence);
  const Eigen::Quaterniond q_RE(S_RE.R_RE);
  std::vector<double> position_nees;
  std::vector<double> orientation_nees;
  std::size_t position_inside = 0;
  std::size_t orientation_inside = 0;
  for (const PoseCovariance& row : covariances) {
    const long i_est = core::NearestPoseIndex(estimate, row.t_ns, options.max_estimate_difference_ns);
    const long i_ref =
        core::NearestPoseIndex(reference, row.t_ns, options.max_ground_truth_difference_ns);
    if (i_est < 0 || i_ref < 0) {
      ++result.skipped_unmatched;
      continue;
    }
    const core::StampedPose& est = estimate[i_est];
    const core::StampedPose& ref = reference[i_ref];
    const Eigen::Vector3d e_p = ref.p_RB - S_RE.Apply(est.p_RB);
    const Eigen::Vector3d e_theta = OrientationError_W(ref.q_RB, q_RE * est.q_RB);
    const Eigen::Matrix3d P_p = S_RE.scale * S_RE.scale * S_RE.R_RE * row.P_p_W_m2 * S_RE.R_RE.transpose();
    const Eigen::Matrix3d P_theta = S_RE.R_RE * row.P_theta_W_rad2 * S_RE.R_RE.transpose();
    NeesSample sample;
    sample.t_ns = row.t_ns;
    sample.position = Nees(e_p, P_p);
    sample.orientation = Nees(e_theta, P_theta);
    if (std::isnan(sample.position) || std::isnan(sample.orientation)) {
      ++result.skipped_singular;
      continue;
    }
    position_nees.push_back(sample.position);
    orientation_nees.push_back(sample.orientation);
    const auto inside = [&](double nees) {
      return nees >= result.bounds.lower && nees <= result.bounds.upper;
    };
    position_inside += inside(sample.position) ? 1 : 0;
    orientation_inside += inside(sample.orientation) ? 1 : 0;
    result.samples.push_back(sample);
  }
  result.position = Summarize(position_nees);
  result.orientation = Summarize(orientation_nees);
  if (!result.samples.empty()) {
    const double n = static_cast<double>(result.samples.size());
    result.position_fraction_inside = static_cast<double>(position_inside) / n;
    result.orientation_fraction_inside = static_cast<double>(orientation_inside) / n;
  }
  return result;
}

}  // namespace mimic::tools::eval
