#pragma once
// mimic_eval's computation, without any I/O of the report: a run folder against its dataset
// (markers, known objects, trajectory, consistency, timing), or two trajectory files against
// each other (trajectory only). docs/eval.md explains every figure.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/alignment.h"
#include "core/association.h"
#include "core/markers.h"
#include "core/time.h"
#include "core/trajectory.h"
#include "tools/common/run_folder.h"
#include "tools/eval/absolute_error.h"
#include "tools/eval/consistency.h"
#include "tools/eval/known_objects.h"
#include "tools/eval/map_accuracy.h"
#include "tools/eval/marker_table.h"
#include "tools/eval/relative_error.h"
#include "tools/eval/timing_table.h"
#include "tools/eval/trajectory_input.h"

namespace mimic::tools::eval {

// What the dataset's ground-truth rows are the pose of.
enum class GroundTruthFrame {
  kInterface,  // the interface I in W (mimic's datasets): compared as is
  kBody,       // the EuRoC body B (the IMU): converted to I with cam0's T_BS and C -> I
};

struct EvalOptions {
  // Run mode: --run and --dataset.
  std::string run_dir;
  std::string dataset_dir;
  GroundTruthFrame ground_truth_frame = GroundTruthFrame::kInterface;
  // --scenario: the scenario the dataset was simulated from; when set (run mode, with ground
  // truth), the map's accuracy against the scene (MapAccuracy). Empty: no map section.
  std::string scenario_file;
  // File mode: --estimate and --reference.
  std::string estimate_file;
  std::string reference_file;
  TrajectoryFormat estimate_format = TrajectoryFormat::kAuto;
  TrajectoryFormat reference_format = TrajectoryFormat::kAuto;

  // Unset: "none" in run mode (the known features define W, as in the paper), "se3" in file
  // mode (an estimate in its own frame).
  std::optional<core::AlignmentMethod> alignment;
  // The gravity axis of the reference frame, for posyaw and the top-down plot: +y for
  // mimic's W; +z for TUM and EuRoC ground truth; -y for KITTI's camera frame.
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();

  core::AssociationOptions association;  // evo's default tolerance, 0.01 s
  std::vector<double> rpe_distances_m = {1.0, 2.0, 5.0};
  std::vector<double> rpe_time_deltas_s = {1.0};
  // A marker event takes the camera frame nearest in time within this (a 30 Hz camera has a
  // frame every 33 ms, so 50 ms always finds one while tracking).
  core::Timestamp_ns marker_max_difference_ns = 50'000'000;
  ConsistencyOptions consistency;
  KnownObjectOptions objects;
  TimingOptions timing;

  bool run_mode() const { return !run_dir.empty(); }
};

struct TrajectorySection {
  std::string reference_source;
  std::string estimate_source;
  std::string reference_format;
  std::string estimate_format;
  bool associated_by_index = false;
  std::size_t reference_poses = 0;
  std::size_t estimate_poses = 0;
  std::size_t pairs = 0;
  AbsoluteError ape;
  std::vector<RelativeError> rpe;
  core::Trajectory reference_full;  // every reference pose, for the plots
};

struct EvalReport {
  std::string mode;  // "run" or "files"
  EvalOptions options;
  core::AlignmentMethod alignment = core::AlignmentMethod::kNone;
  core::Similarity3 S_RE;               // the alignment applied (identity for none)
  core::Trajectory estimate_aligned;    // every estimated pose, aligned, for the plots

  std::optional<TrajectorySection> trajectory;
  std::optional<MarkerTable> markers;
  core::MarkerMap marker_map;
  std::optional<std::vector<KnownObjectRow>> known_objects;
  std::optional<MapAccuracy> map_accuracy;  // with --scenario
  std::optional<ConsistencyResult> consistency;
  std::optional<TimingTable> timing;
  RunTiming timing_frames;              // timing.csv as read, for the plot
  std::vector<std::string> notes;       // sections left out, and why
};

// Throws core::Error naming the file, line, key or flag on any bad input: a missing or
// malformed file, formats that do not match, no overlapping timestamps, a degenerate
// alignment, an option out of range.
EvalReport Evaluate(const EvalOptions& options);

// Ground truth of the body B converted to the interface I: T_RI = T_RB T_BC T_CI, with
// T_BC cam0's T_BS and C the OpenCV optical frame (x_C = -x_I, y_C = -y_I).
core::Trajectory InterfacePosesFromBody(const core::Trajectory& body_poses,
                                        const Eigen::Isometry3d& T_BC);

}  // namespace mimic::tools::eval
