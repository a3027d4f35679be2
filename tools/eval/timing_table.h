#pragma once
// The paper's Table III: the time per frame against the number of features in the map, from
// the run's timing.csv, in bins of map size; plus a least-squares line through all frames
// (time per frame = intercept + slope * features) and the mean time of each stage.

#include <string>
#include <vector>

#include "tools/common/run_folder.h"
#include "tools/eval/statistics.h"

namespace mimic::tools::eval {

struct TimingOptions {
  // Map sizes [k*w, (k+1)*w - 1] share a row. The paper lists 4, 10, 20 and 30 features;
  // 5 gives rows at a similar spacing while keeping enough frames per row.
  int bin_width_features = 5;
};

struct TimingBin {
  int min_features = 0;
  int max_features = 0;
  std::size_t frames = 0;
  double mean_features = 0.0;
  ErrorStatistics total_ms;  // of the frames in the bin
  double rate_hz = 0.0;      // 1000 / mean ms
};

struct TimingTable {
  std::vector<TimingBin> bins;
  ErrorStatistics total_ms;          // over all frames
  std::vector<std::string> stage_names;
  std::vector<double> mean_stage_ms;
  bool has_fit = false;              // needs two distinct map sizes
  double fit_intercept_ms = 0.0;
  double fit_slope_ms_per_feature = 0.0;
};

TimingTable ComputeTimingTable(const RunTiming& timing, const TimingOptions& options);

}  // namespace mimic::tools::eval
