#include "backend/smoother/consistency_monitor.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include <glog/logging.h>

#include "core/chi_square.h"
#include "core/rotation.h"
#include "core/time.h"

namespace mimic::backend::smoother {
namespace {

constexpr int kPoseDof = 6;
constexpr int kPointDof = 3;
constexpr int kFocalScaleDof = 1;

// xᵀ P⁻¹ x, or nullopt when P is not positive definite (a fixed or broken covariance).
template <int N>
std::optional<double> Mahalanobis2(const Eigen::Matrix<double, N, 1>& x,
                                   const Eigen::Matrix<double, N, N>& P) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(P);
  if (llt.info() != Eigen::Success) return std::nullopt;
  return x.dot(llt.solve(x));
}

int Rank(ConsistencyLevel level) { return static_cast<int>(level); }

}  // namespace

const char* ToString(ConsistencyLevel level) {
  switch (level) {
    case ConsistencyLevel::kConsistent: return "consistent";
    case ConsistencyLevel::kDoubtful: return "doubtful";
    case ConsistencyLevel::kInconsistent: return "inconsistent";
  }
  return "?";
}

ConsistencyMonitor::ConsistencyMonitor(const ConsistencyOptions& options, double sigma_focal_scale)
    : options_(options), sigma_focal_scale_(sigma_focal_scale) {}

PooledTest ConsistencyMonitor::Test(double statistic, int dof, bool enough) const {
  PooledTest t;
  t.statistic = statistic;
  t.dof = dof;
  if (dof <= 0) return t;
  t.doubtful_bound = core::ChiSquareQuantile(options_.doubtful_probability, dof);
  t.inconsistent_bound = core::ChiSquareQuantile(options_.inconsistent_probability, dof);
  if (!enough) return t;
  if (statistic > t.inconsistent_bound) {
    t.level = ConsistencyLevel::kInconsistent;
  } else if (statistic > t.doubtful_bound) {
    t.level = ConsistencyLevel::kDoubtful;
  }
  return t;
}

ConsistencyReport ConsistencyMonitor::Add(const SettledKeyframe& settled) {
  const FilterEstimate& f = settled.input.filter;
  ConsistencyReport r;
  r.frame = settled.input.frame;
  r.t_ns = settled.input.t_ns;

  Entry e;
  e.t_ns = settled.input.t_ns;
  e.innovations = settled.input.innovations;
  // [dp; dθ^W] with q_smoother = q(dθ) ⊗ q_filter, the filter's covariance convention, under
  // the filter's joint 6x6 pose covariance.
  Eigen::Matrix<double, 6, 1> dx;
  dx << settled.estimate.p_WI_m - f.p_WI_m,
      core::RotationVectorFromQuat(settled.estimate.q_WI * f.q_WI.conjugate());
  Eigen::Matrix<double, 6, 6> P_pose;
  P_pose << f.P_p_W_m2, f.P_p_theta_W, f.P_p_theta_W.transpose(), f.P_theta_W_rad2;
  if (const auto pose = Mahalanobis2<6>(dx, P_pose)) {
    r.pose_nees = *pose;
    e.nees += r.pose_nees;
    e.nees_dof += kPoseDof;
  }
  if (options_.check_features) {
    for (const PointEstimate& p : settled.input.points) {
      const auto it = settled.shared_points.find(p.id);
      if (it == settled.shared_points.end()) continue;
      const auto d2 = Mahalanobis2<3>(it->second - p.p_W_m, p.P_p_W_m2);
      if (!d2) continue;
      VLOG(2) << "consistency: keyframe " << settled.input.frame << " feature " << p.id
              << " d2 " << *d2 << " smoother " << it->second.transpose() << " filter "
              << p.p_W_m.transpose() << " sigma_m " << p.P_p_W_m2.diagonal().cwiseSqrt().transpose();
      r.feature_nees += *d2;
      ++r.features;
      e.nees += *d2;
      e.nees_dof += kPointDof;
    }
  }
  entries_.push_back(e);
  // Keep what either test pools: the last window_keyframes, and everything within nis_window_s.
  const auto within_nis_window = [&](const Entry& x) {
    return core::NanosecondsToSeconds(e.t_ns - x.t_ns) <= options_.nis_window_s;
  };
  while (static_cast<int>(entries_.size()) > options_.window_keyframes &&
         !within_nis_window(entries_.front())) {
    entries_.pop_front();
  }

  double nees = 0.0;
  int nees_dof = 0;
  int pooled_keyframes = 0;
  for (auto it = entries_.rbegin(); it != entries_.rend() && pooled_keyframes < options_.window_keyframes;
       ++it, ++pooled_keyframes) {
    nees += it->nees;
    nees_dof += it->nees_dof;
  }
  r.nees = Test(nees, nees_dof, pooled_keyframes >= options_.min_window_keyframes);

  // The innovations of the keyframes within nis_window_s of this one.
  InnovationTally pooled;
  for (const Entry& x : entries_) {
    if (within_nis_window(x)) pooled.Add(x.innovations);
  }
  r.nis_image = Test(pooled.image.nis, pooled.image.dof, true);
  r.nis_orientation = Test(pooled.orientation.nis, pooled.orientation.dof, true);
  r.nis_inertial = Test(pooled.inertial.nis, pooled.inertial.dof, true);

  r.focal_scale = settled.focal_scale;
  if (sigma_focal_scale_ > 0.0 && settled.focal_scale_variance) {
    const double prior_variance = sigma_focal_scale_ * sigma_focal_scale_;
    const double posterior_variance = std::max(*settled.focal_scale_variance, 0.0);
    r.focal_scale_sigma = std::sqrt(posterior_variance);
    const double explained_variance = prior_variance - posterior_variance;
    // explained_variance > 0 also when min_calibration_information is 0: a window that learnt
    // nothing of s (P = σ_s²) gives no verdict rather than 0/0.
    const bool enough = explained_variance > 0.0 &&
                        explained_variance / prior_variance >= options_.min_calibration_information;
    const double residual = settled.focal_scale - 1.0;
    const double statistic = enough ? residual * residual / explained_variance : 0.0;
    r.calibration = Test(statistic, kFocalScaleDof, enough);
  }

  const ResidualStatistics& s = settled.statistics;
  if (s.reprojection_residuals > 0) {
    r.reprojection_chi2_per_residual = s.reprojection_chi2 / s.reprojection_residuals;
  }
  if (s.orientation_residuals > 0) {
    r.orientation_chi2_per_residual = s.orientation_chi2 / s.orientation_residuals;
  }
  if (s.accel_residuals > 0) r.accel_chi2_per_residual = s.accel_chi2 / s.accel_residuals;
  if (s.gyro_residuals > 0) r.gyro_chi2_per_residual = s.gyro_chi2 / s.gyro_residuals;

  const std::pair<const char*, const PooledTest*> tests[] = {{"nees", &r.nees},
                                                             {"nis_image", &r.nis_image},
                                                             {"nis_orientation", &r.nis_orientation},
                                                             {"nis_inertial", &r.nis_inertial},
                                                             {"calibration", &r.calibration}};
  for (const auto& [name, test] : tests) {
    if (Rank(test->level) > Rank(r.level)) r.level = test->level;
  }
  for (const auto& [name, test] : tests) {
    if (r.level != ConsistencyLevel::kConsistent && test->level == r.level) {
      if (!r.reason.empty()) r.reason += "+";
      r.reason += name;
    }
  }
  return r;
}

}  // namespace mimic::backend::smoother
