#pragma once
// Loading the two trajectories of `mimic_eval --estimate FILE --reference FILE` in any of the
// formats of core/trajectory.h, named by a flag or detected from the first data row:
// comma-separated with 17 fields: EuRoC ground truth; whitespace-separated with 8 fields: TUM;
// with 12: KITTI.

#include <string>

#include "core/time.h"
#include "core/trajectory.h"

namespace mimic::tools::eval {

enum class TrajectoryFormat { kAuto, kTum, kKitti, kEuroc };

// "auto", "tum", "kitti", "euroc"; throws core::Error naming the text and the allowed values.
TrajectoryFormat ParseTrajectoryFormat(const std::string& text);
std::string TrajectoryFormatName(TrajectoryFormat format);

// The format of `path` from its first data row; throws core::Error naming file:line when the
// row fits none, or the file when it has no data row.
TrajectoryFormat DetectTrajectoryFormat(const std::string& path);

// KITTI files carry no time: they are paired by index, and get t = i * kKittiPeriod_ns.
inline constexpr core::Timestamp_ns kKittiPeriod_ns = 1;

struct LoadedTrajectory {
  std::string path;
  TrajectoryFormat format = TrajectoryFormat::kTum;  // never kAuto
  core::Trajectory poses;
  bool has_time() const { return format != TrajectoryFormat::kKitti; }
};

// Reads with the named format (detecting it for kAuto). Throws core::Error naming the file
// when it is empty, or file:line on a malformed row.
LoadedTrajectory LoadTrajectory(const std::string& path, TrajectoryFormat format);

}  // namespace mimic::tools::eval
