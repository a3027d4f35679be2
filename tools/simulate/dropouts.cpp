#include "tools/simulate/dropouts.h"

#include <string>

#include "tools/simulate/random.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

// As the other faults' times: within the longest run (scenario.cpp); the run itself is
// checked later.
constexpr double kMaxTime_s = 3600.0;

std::vector<TimeGapOptions> LoadGaps(const ConfigNode& node, const char* key) {
  std::vector<TimeGapOptions> gaps;
  if (!node.Has(key)) return gaps;
  for (const ConfigNode& g : node.Sequence(key)) {
    TimeGapOptions gap;
    gap.start_s = g.RequireDouble("start_s", Range::Between(0.0, kMaxTime_s));
    gap.duration_s = g.RequireDouble("duration_s", Range::Between(0.0, kMaxTime_s));
    if (!(gap.duration_s > 0.0)) g.Fail("duration_s", "must be positive (a gap of 0 s drops nothing)");
    if (!gaps.empty() && !(gap.start_s >= gaps.back().end_s())) {
      g.Fail("start_s", "gaps must be in time order and apart: this one starts at " + std::to_string(gap.start_s) +
                            " s, before the previous one ends at " + std::to_string(gaps.back().end_s()) + " s");
    }
    gaps.push_back(gap);
  }
  return gaps;
}

}  // namespace

bool TimeGapOptions::Contains(core::Timestamp_ns t_ns) const {
  return t_ns >= core::SecondsToNanoseconds(start_s) && t_ns < core::SecondsToNanoseconds(end_s());
}

bool DropoutOptions::Any() const {
  return !camera_gaps.empty() || !imu_gaps.empty() || !orientation_gaps.empty() || camera_drop_fraction > 0.0;
}

DropoutOptions LoadDropoutOptions(const ConfigNode& node) {
  DropoutOptions d;
  d.camera_gaps = LoadGaps(node, "camera_gaps");
  d.imu_gaps = LoadGaps(node, "imu_gaps");
  d.orientation_gaps = LoadGaps(node, "orientation_gaps");
  d.camera_drop_fraction = node.GetDouble("camera_drop_fraction", d.camera_drop_fraction, Range::Between(0.0, 1.0));
  if (!(d.camera_drop_fraction < 1.0)) node.Fail("camera_drop_fraction", "must be below 1 (1 drops every frame)");
  return d;
}

bool InAnyGap(const std::vector<TimeGapOptions>& gaps, core::Timestamp_ns t_ns) {
  for (const TimeGapOptions& g : gaps) {
    if (g.Contains(t_ns)) return true;
  }
  return false;
}

FrameDrop CameraFrameDrop(const DropoutOptions& dropouts, std::uint64_t seed, std::uint64_t k,
                          core::Timestamp_ns t_ns, bool protected_frame) {
  if (InAnyGap(dropouts.camera_gaps, t_ns)) return FrameDrop::kGap;
  if (dropouts.camera_drop_fraction <= 0.0 || protected_frame) return FrameDrop::kKept;
  Rng rng(StreamSeed(seed, RandomStream::kFrameDrops, k));
  return rng.Uniform01() < dropouts.camera_drop_fraction ? FrameDrop::kRandom : FrameDrop::kKept;
}

}  // namespace mimic::tools::simulate
