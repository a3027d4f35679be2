#include "tools/eval/timing_table.h"

#include <map>

#include "core/error.h"

namespace mimic::tools::eval {

namespace {
constexpr double kMillisecondsPerSecond = 1000.0;
}  // namespace

TimingTable ComputeTimingTable(const RunTiming& timing, const TimingOptions& options) {
  if (options.bin_width_features < 1) {
    throw core::Error("timing bin width must be at least 1 feature, got " +
                      std::to_string(options.bin_width_features));
  }
  TimingTable table;
  table.stage_names = timing.stage_names;
  table.mean_stage_ms.assign(timing.stage_names.size(), 0.0);

  std::map<int, std::vector<const FrameTiming*>> by_bin;
  std::vector<double> all_ms;
  double sum_n = 0.0, sum_t = 0.0, sum_nn = 0.0, sum_nt = 0.0;
  for (const FrameTiming& frame : timing.frames) {
    by_bin[frame.features_in_map / options.bin_width_features].push_back(&frame);
    all_ms.push_back(frame.total_ms);
    for (std::size_t s = 0; s < frame.stage_ms.size() && s < table.mean_stage_ms.size(); ++s) {
      table.mean_stage_ms[s] += frame.stage_ms[s];
    }
    const double n = frame.features_in_map;
    sum_n += n;
    sum_t += frame.total_ms;
    sum_nn += n * n;
    sum_nt += n * frame.total_ms;
  }
  table.total_ms = Summarize(all_ms);
  const double count = static_cast<double>(timing.frames.size());
  if (count > 0) {
    for (double& ms : table.mean_stage_ms) ms /= count;
    const double denominator = count * sum_nn - sum_n * sum_n;
    // Zero exactly when every frame had the same map size: no line is determined.
    if (denominator > 0.0) {
      table.has_fit = true;
      table.fit_slope_ms_per_feature = (count * sum_nt - sum_n * sum_t) / denominator;
      table.fit_intercept_ms = (sum_t - table.fit_slope_ms_per_feature * sum_n) / count;
    }
  }
  for (const auto& [bin, frames] : by_bin) {
    TimingBin row;
    row.min_features = bin * options.bin_width_features;
    row.max_features = row.min_features + options.bin_width_features - 1;
    row.frames = frames.size();
    std::vector<double> ms;
    double features = 0.0;
    for (const FrameTiming* frame : frames) {
      ms.push_back(frame->total_ms);
      features += frame->features_in_map;
    }
    row.mean_features = features / static_cast<double>(frames.size());
    row.total_ms = Summarize(ms);
    row.rate_hz = row.total_ms.mean > 0.0 ? kMillisecondsPerSecond / row.total_ms.mean : 0.0;
    table.bins.push_back(row);
  }
  return table;
}

}  // namespace mimic::tools::eval
