#pragma once
// time_offset.csv in a run folder (docs/run-folder.md), written when the filter estimated the
// camera-inertial time offset (filter.time_offset.estimate): one row per frame with a state,
//   #timestamp [ns],t_d [s],sigma_t_d [s]
// the estimate of t_d (exposure = frame stamp + t_d) and its std after the frame's update.

#include <string>
#include <vector>

#include "core/time.h"

namespace mimic::tools {

struct TimeOffsetRow {
  core::Timestamp_ns t_ns = 0;
  double t_d_s = 0.0;
  double sigma_s = 0.0;
};

void WriteTimeOffsetCsv(const std::string& path, const std::vector<TimeOffsetRow>& rows);

}  // namespace mimic::tools
