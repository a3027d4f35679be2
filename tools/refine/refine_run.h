#pragma once
// mimic_refine's computation: replays a recorded run (its run folder and the dataset's
// orientation and inertial samples) through the smoother's feed into one SmootherGraph holding
// every keyframe, solves it once (sparse Schur), and returns the refined run folder and what
// changed. No file is written here (refine_output.h does that). docs/refine.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/iteration_callback.h>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "backend/smoother/smoother_graph.h"
#include "tools/common/app_config.h"
#include "tools/common/run_folder.h"
#include "tools/refine/command_line.h"
#include "tools/refine/map_cleaning.h"

namespace mimic::tools::refine {

// One feature of the input map.csv, before and after.
struct FeatureChange {
  std::int64_t id = 0;
  bool known = false;    // held fixed (it defines W)
  bool refined = false;  // in the refined map with the batch's estimate (not known, not removed)
  int observations = 0;  // reprojection residuals of it in the problem (when it left, if removed)
  // Why it is not in the refined map (map_cleaning.h); nullopt for the known and refined ones.
  std::optional<RemovalReason> removed;
  // Taken out of the problem after this solve (residuals); 0: it stayed in the problem.
  int removed_after_solve = 0;
  // What the problem said of it after the last solve that held it (without a covariance, for
  // one taken out for its residuals; nothing for an unobserved one).
  std::optional<backend::smoother::PointDiagnostics> diagnostics;
  Eigen::Vector3d p_before_W_m = Eigen::Vector3d::Zero();  // the filter's final estimate
  Eigen::Vector3d p_after_W_m = Eigen::Vector3d::Zero();   // refined (= before when not refined)
  double displacement_m() const { return (p_after_W_m - p_before_W_m).norm(); }
};

struct SolveOutcome {
  int solves = 0;               // one, and one more after each round that removed points
  int iterations = 0;           // Ceres iterations of all solves (each one's 0th, the
                                // evaluation at its start, excluded)
  double initial_cost = 0.0;    // Ceres' cost ½ Σ ρ(‖r‖²) at the first solve's start and the
  double final_cost = 0.0;      // last one's end (over the points left then)
  double solve_time_s = 0.0;    // Ceres' total time, all solves
  std::string termination;      // the last solve's: CONVERGENCE, NO_CONVERGENCE, ...
  bool usable = false;          // Ceres' IsSolutionUsable(), of every solve
  // The points' covariances (map.csv's P, the sigma test) are marginal ones; false: the
  // problem was rank-deficient, and they are each point's given the poses.
  bool marginal_point_covariance = false;
  backend::smoother::ResidualStatistics before;  // χ² per residual kind at the start ...
  backend::smoother::ResidualStatistics after;   // ... and at the end
  Eigen::Vector3d alignment_correction_rad = Eigen::Vector3d::Zero();  // δθ of R^WO
  // The refined f over the calibration's (1 when smoother.sigma_focal_scale = 0).
  double focal_scale = 1.0;
  std::optional<double> focal_scale_sigma;  // its standard deviation, when computable
};

struct RefineResult {
  RunFolder refined;                 // the folder to write: the refined poses and map
  int frames = 0;                    // camera frames of the run (trajectory.tum)
  int keyframes = 0;                 // poses in the problem (= frames with the default refine:)
  bool every_frame = false;          // refined trajectory.tum has one pose per frame
  int matched_observations = 0;      // tracks.csv rows with status matched (and a finite pixel)
  int residual_blocks = 0;
  bool pose_covariance_from_run = false;  // false: zero, the start prior's floors apply
  std::string orientation_source;    // orient0, ahrs or none
  int alignment_readings = 0;        // orientation readings averaged into R̂^WO
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();  // R̂^WO fed to the smoother
  std::vector<FeatureChange> features;  // in map.csv order (the refined map holds the known
                                        // and refined ones)
  SolveOutcome solve;
};

// The checks the folders and files of the flags pass before anything is read: --run and
// --dataset are folders, the run has trajectory.tum and tracks.csv, --scenario (when given) is
// a file. Throws core::Error naming the flag and the path.
void CheckInputFolders(const RefineFlags& flags);

// Throws core::Error naming the file (and line) or flag on bad input: a missing or malformed
// run folder (tracks.csv is required here), a dataset that does not load, pose_covariance.csv
// rows that do not match trajectory.tum, tracks.csv frames outside the trajectory, no
// orientation reading within the run while the config uses the orientation sensor or
// accelerometer. `progress` (may be null) sees every Ceres iteration.
RefineResult RefineRun(const RefineFlags& flags, const AppConfig& config,
                       ceres::IterationCallback* progress);

// v_W at each pose by finite differences of the positions: central inside, one-sided at the
// ends (zero for a single pose). The filter's own velocity is not in the run folder.
std::vector<Eigen::Vector3d> FiniteDifferenceVelocities(const core::Trajectory& trajectory_WI);

}  // namespace mimic::tools::refine
