#pragma once
// Data lost on the way, the scenario's `faults.dropouts` section (docs/simulator.md): gaps in
// the camera, imu0 and orient0 streams, and camera frames dropped at random. A dropped sample
// is absent from its stream's data.csv (a dropped frame has no image file either); nothing
// else changes: every other sample keeps its values and its noise (each frame's noise has its
// own stream, the inertial streams are drawn whole and then thinned), and the ground truth
// stays complete.
//
// A gap [start_s, start_s + duration_s) is on the true clock (a frame's exposure time, not a
// late stamp of faults.camera_stamp_offset_s). A frame is dropped at random with probability
// camera_drop_fraction, by one uniform draw per frame index from its own stream
// (RandomStream::kFrameDrops, index = frame), so the pattern depends only on the seed and the
// fraction, not on the gaps or on the other streams; a frame in a gap counts as the gap's.
// Frames of marker events are never dropped at random (the loader refuses a gap over one).

#include <cstdint>
#include <vector>

#include "core/config.h"
#include "core/time.h"

namespace mimic::tools::simulate {

struct TimeGapOptions {
  double start_s = 0.0;
  double duration_s = 0.0;  // positive

  double end_s() const { return start_s + duration_s; }
  // True for t in [start, end), both ends rounded to the nanosecond as the stamps are.
  bool Contains(core::Timestamp_ns t_ns) const;
};

struct DropoutOptions {
  // Each list sorted by start_s, the gaps apart (none overlaps the next).
  std::vector<TimeGapOptions> camera_gaps;
  std::vector<TimeGapOptions> imu_gaps;
  std::vector<TimeGapOptions> orientation_gaps;
  double camera_drop_fraction = 0.0;  // probability that a frame is dropped, [0, 1)

  bool Any() const;
};

// Reads the `faults.dropouts` section: the gap lists (`camera_gaps`, `imu_gaps`,
// `orientation_gaps`, each a list of {start_s, duration_s}) and `camera_drop_fraction`.
// Throws core::Error naming the file and key for an unknown key, a wrong type, a negative
// start, a duration that is not positive, gaps out of order or overlapping, or a fraction
// outside [0, 1). That each gap lies inside the run is checked against the scenario
// (fault_checks.h).
DropoutOptions LoadDropoutOptions(const core::ConfigNode& node);

// True when t lies in one of the gaps.
bool InAnyGap(const std::vector<TimeGapOptions>& gaps, core::Timestamp_ns t_ns);

// Why a camera frame is not in the dataset.
enum class FrameDrop { kKept, kGap, kRandom };

// Frame k, exposed at t_ns; `protected_frame` (a marker event's) is never dropped at random.
FrameDrop CameraFrameDrop(const DropoutOptions& dropouts, std::uint64_t seed, std::uint64_t k,
                          core::Timestamp_ns t_ns, bool protected_frame);

}  // namespace mimic::tools::simulate
