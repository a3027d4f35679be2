#pragma once
// mimic_refine's cleaning of the map (docs/refine.md, "Cleaning the map"). After the solve:
//   residuals  a point whose whitened reprojection residuals have an RMS above
//              refine.max_reprojection_rms_sigma does not agree with its own observations (a
//              track that slid, a moving or occluding-contour feature): it is taken out of the
//              problem, and the rest is solved again without it, until none is left;
//   parallax   a point whose observing keyframes' rays span less than
//              refine.min_triangulation_angle_deg, or
//   sigma      whose marginal covariance has a standard deviation above refine.max_point_sigma_m,
//              is not fixed by the window: it is left out of the refined map, but stays in the
//              problem (free, under its weak prior), where its depth follows the poses and its
//              bearing still constrains them (taking the loose points of a stretch of the walk
//              out leaves those poses to the inertial sensors alone).
// Points of the map the problem never held (fewer than smoother.min_observations keyframes
// matched them) are "unobserved". Known points are never tested.

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "backend/smoother/smoother_graph.h"
#include "backend/smoother/smoother_options.h"

namespace mimic::tools::refine {

enum class RemovalReason { kUnobserved, kParallax, kResiduals, kSigma };

// "unobserved", "parallax", "residuals", "sigma" (the report's names).
const char* RemovalReasonName(RemovalReason reason);

// The largest standard deviation of a covariance [m] (the square root of its largest
// eigenvalue).
double LargestSigma(const Eigen::Matrix3d& covariance_m2);

// Why `d` fails the tests of `options`, or nullopt when it passes. A point without a
// covariance (even given the poses, its information is singular) fails the sigma test.
std::optional<RemovalReason> FailedTest(const backend::smoother::PointDiagnostics& d,
                                        const backend::smoother::RefineOptions& options);

// A point left out of the refined map, with what the problem said of it then.
struct RemovedPoint {
  RemovalReason reason = RemovalReason::kParallax;
  // Taken out of the problem after this solve (the residuals test); 0: it stayed in the
  // problem to the end (the parallax and sigma tests).
  int removed_after_solve = 0;
  backend::smoother::PointDiagnostics diagnostics;
};

struct CleaningOutcome {
  std::vector<ceres::Solver::Summary> solves;  // in order; the last one is the result's
  std::map<int, RemovedPoint> removed;         // by point id
  // The points of the refined map, as the last solve leaves them (they pass every test).
  std::map<int, backend::smoother::PointDiagnostics> kept;
  // False: the problem was rank-deficient, so the sigma test had each point's covariance given
  // the poses, which leaves out what loose poses add.
  bool marginal_covariance = true;
};

// Solves `graph` and cleans it as above. `progress` (may be null) sees every Ceres iteration
// of every solve.
CleaningOutcome SolveAndClean(backend::smoother::SmootherGraph* graph,
                              const backend::smoother::RefineOptions& options,
                              ceres::IterationCallback* progress);

}  // namespace mimic::tools::refine
