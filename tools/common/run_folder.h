#pragma once
// The run folder: what one run of the teleoperation pipeline leaves behind, read by the
// evaluation and the offline refinement. docs/run-folder.md defines every file (headers,
// columns, units, frames); this is its reader and writer.
//
//   RUN/trajectory.tum        pose of I in W per camera frame (TUM, t in s)   required
//   RUN/map.csv               the map at the end of the run                     required
//   RUN/timing.csv            time per frame and map size                       required
//   RUN/pose_covariance.csv   position and orientation covariance per frame     optional
//   RUN/tracks.csv            per frame and feature: where, and matched or not  optional
//   RUN/commands.csv          robot commands, sent or suppressed and why        optional
//   RUN/summary.json          what was run, on what, and how it ended           optional
//   RUN/consistency.csv       the consistency monitor per settled keyframe     --smoother
//   RUN/smoother.csv          the smoother's window solves                      --smoother
//   RUN/time_offset.csv       the camera-inertial time offset per frame         when estimated
//
// "Required" is what ReadRunFolder needs; the teleoperation tool writes all of them.
// Readers throw core::Error naming the file and line (or the missing file); writers go through
// a temporary file renamed into place, so a reader never sees a half-written file.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/time.h"
#include "core/trajectory.h"
#include "backend/smoother/background_smoother.h"
#include "backend/smoother/consistency_monitor.h"
#include "robot/command_policy.h"
#include "tools/common/time_offset_csv.h"

namespace mimic::tools {

// The file names inside a run folder.
class RunFolderLayout {
 public:
  explicit RunFolderLayout(std::string root) : root_(std::move(root)) {}
  const std::string& root() const { return root_; }
  std::string Trajectory() const;      // trajectory.tum
  std::string Map() const;             // map.csv
  std::string Timing() const;          // timing.csv
  std::string PoseCovariance() const;  // pose_covariance.csv
  std::string Tracks() const;          // tracks.csv
  std::string Commands() const;        // commands.csv
  std::string Summary() const;         // summary.json
  std::string Consistency() const;     // consistency.csv
  std::string Smoother() const;        // smoother.csv
  std::string TimeOffset() const;      // time_offset.csv

 private:
  std::string root_;
};

// One row of map.csv: a feature of the map at the end of the run.
struct MapFeature {
  std::int64_t id = 0;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();            // final estimate
  Eigen::Matrix3d P_p_W_m2 = Eigen::Matrix3d::Zero();         // its covariance in W
  bool known = false;                                         // a known feature (defines W)
  std::int64_t first_frame = 0;     // frame it was detected (depth initialization began)
  std::int64_t promoted_frame = 0;  // frame it became a 3D point feature of the state
  Eigen::Vector3d p_W_at_promotion_m = Eigen::Vector3d::Zero();  // its mean at promotion
  std::string tag;                  // optional label ("" = none), e.g. a known object's name
  // The pixel where it was detected in first_frame's image; NaN for known features and for
  // map.csv files written before the column existed.
  Eigen::Vector2d first_uv_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// One row of pose_covariance.csv: the filter's marginal covariance of the pose at t_ns.
struct PoseCovariance {
  core::Timestamp_ns t_ns = 0;
  Eigen::Matrix3d P_p_W_m2 = Eigen::Matrix3d::Zero();         // position p^W
  // Orientation as the rotation-vector error dθ^W in W: q_true = q(dθ^W) ⊗ q_est.
  Eigen::Matrix3d P_theta_W_rad2 = Eigen::Matrix3d::Zero();
};

// One row of timing.csv.
struct FrameTiming {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  int features_in_map = 0;          // point features in the state (known ones included)
  int features_measured = 0;        // features matched in this frame
  std::vector<double> stage_ms;     // one per RunTiming::stage_names
  double total_ms = 0.0;            // wall time of the whole frame
};

struct RunTiming {
  std::vector<std::string> stage_names;  // without the "_ms" suffix, e.g. "predict"
  std::vector<FrameTiming> frames;
};

// kRejected: the image search matched it, the outlier tests rejected the match (u, v: the match).
enum class TrackStatus { kMatched, kFailed, kNotTried, kRejected };

// One row of tracks.csv.
struct TrackObservation {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  std::int64_t feature_id = 0;
  // Matched: the measured image position; failed / not tried: the predicted one (NaN when the
  // feature is behind the camera).
  double u_px = 0.0;
  double v_px = 0.0;
  TrackStatus status = TrackStatus::kNotTried;
};

// summary.json: a flat object of text and numbers (keys unique, in the order given).
struct RunSummary {
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<std::pair<std::string, double>> numbers;
};

struct RunFolder {
  core::Trajectory trajectory;                        // W <- I, one pose per camera frame
  std::vector<MapFeature> map;
  RunTiming timing;
  std::optional<std::vector<PoseCovariance>> pose_covariance;
  std::vector<TrackObservation> tracks;               // empty when tracks.csv is absent
  // commands.csv, the robot layer's decision log (robot/command_log.h, docs/robot.md);
  // empty when absent.
  std::vector<robot::CommandDecision> commands;
  RunSummary summary;
  // Written when present (mimic_teleop --smoother; smoother_csv.h); not read back.
  std::optional<std::vector<backend::smoother::ConsistencyReport>> consistency;
  std::optional<std::vector<backend::smoother::SmootherUpdate>> smoother_updates;
  // Written when present (filter.time_offset.estimate; time_offset_csv.h); not read back.
  std::optional<std::vector<TimeOffsetRow>> time_offset;
};

// Reads the required files and those optional ones that exist (summary.json is not parsed).
// Throws core::Error naming the folder and the missing file, or the file and line.
RunFolder ReadRunFolder(const std::string& dir);
// Creates `dir` if needed and writes every file (the optional ones too: pose_covariance.csv
// only when present, tracks and commands with their header even when empty).
void WriteRunFolder(const std::string& dir, const RunFolder& run);

std::vector<MapFeature> ReadMapCsv(const std::string& path);
void WriteMapCsv(const std::string& path, const std::vector<MapFeature>& map);
std::vector<PoseCovariance> ReadPoseCovarianceCsv(const std::string& path);
void WritePoseCovarianceCsv(const std::string& path, const std::vector<PoseCovariance>& rows);
RunTiming ReadTimingCsv(const std::string& path);
void WriteTimingCsv(const std::string& path, const RunTiming& timing);
std::vector<TrackObservation> ReadTracksCsv(const std::string& path);
void WriteTracksCsv(const std::string& path, const std::vector<TrackObservation>& tracks);
void WriteSummaryJson(const std::string& path, const RunSummary& summary);

std::string TrackStatusName(TrackStatus status);    // "matched", "failed", "not_tried"

}  // namespace mimic::tools
