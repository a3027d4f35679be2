#include "tools/refine/map_cleaning.h"

#include <Eigen/Eigenvalues>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "core/rotation.h"

namespace mimic::tools::refine {

namespace smoother = backend::smoother;

const char* RemovalReasonName(RemovalReason reason) {
  switch (reason) {
    case RemovalReason::kUnobserved: return "unobserved";
    case RemovalReason::kParallax: return "parallax";
    case RemovalReason::kResiduals: return "residuals";
    case RemovalReason::kSigma: return "sigma";
  }
  return "unknown";
}

double LargestSigma(const Eigen::Matrix3d& covariance_m2) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance_m2, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eigen.eigenvalues().maxCoeff()));
}

std::optional<RemovalReason> FailedTest(const smoother::PointDiagnostics& d,
                                        const smoother::RefineOptions& options) {
  if (d.rms_residual_sigma > options.max_reprojection_rms_sigma) return RemovalReason::kResiduals;
  if (d.parallax_rad < options.min_triangulation_angle_deg * core::kRadiansPerDegree) {
    return RemovalReason::kParallax;
  }
  if (!d.covariance_W_m2 || LargestSigma(*d.covariance_W_m2) > options.max_point_sigma_m) {
    return RemovalReason::kSigma;
  }
  return std::nullopt;
}

CleaningOutcome SolveAndClean(smoother::SmootherGraph* graph, const smoother::RefineOptions& options,
                              ceres::IterationCallback* progress) {
  CleaningOutcome outcome;
  // Each round removes at least one point or ends the loop, so it ends.
  while (true) {
    outcome.solves.push_back(graph->Solve(options.solver, progress));
    const int solve = static_cast<int>(outcome.solves.size());
    if (!outcome.solves.back().IsSolutionUsable()) return outcome;  // the caller refuses it
    int removed = 0;
    for (const smoother::PointDiagnostics& d : graph->DiagnosePoints(/*with_covariance=*/false)) {
      if (d.rms_residual_sigma > options.max_reprojection_rms_sigma) {
        outcome.removed[d.id] = {RemovalReason::kResiduals, solve, d};
        graph->RemovePoint(d.id);
        ++removed;
      }
    }
    LOG(INFO) << "refine: solve " << solve << ": " << removed
              << " points taken out for their residuals";
    if (removed == 0) break;
  }
  const std::vector<smoother::PointDiagnostics> diagnostics = graph->DiagnosePoints(true);
  outcome.marginal_covariance =
      std::none_of(diagnostics.begin(), diagnostics.end(),
                   [](const smoother::PointDiagnostics& d) { return d.covariance_conditional; });
  for (const smoother::PointDiagnostics& d : diagnostics) {
    if (const std::optional<RemovalReason> reason = FailedTest(d, options)) {
      outcome.removed[d.id] = {*reason, 0, d};
    } else {
      outcome.kept[d.id] = d;
    }
  }
  return outcome;
}

}  // namespace mimic::tools::refine
