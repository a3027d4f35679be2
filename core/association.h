#pragma once
// Pairing the poses of two trajectories before comparing them.
//
// By timestamp, with evo's semantics (evo.core.sync.associate_trajectories), so figures
// computed here agree with evo's: every pose of the SHORTER trajectory is paired with the
// pose of the longer one nearest in time, if that is within `max_difference_ns`; ties go to
// the earlier pose; with equal lengths the estimate's poses are the ones iterated. A pose of the longer trajectory may be used by several pairs (evo does not
// enforce one-to-one). For the usual case, an estimate sparser than its ground truth, this is
// "for each estimated pose, the nearest reference pose".
// By index, for formats without time (KITTI): pose i with pose i.

#include <cstddef>
#include <vector>

#include "core/time.h"
#include "core/trajectory.h"

namespace mimic::core {

struct AssociationOptions {
  // Largest |t_ref - (t_est + estimate_offset_ns)| accepted for a pair. evo's default, 0.01 s.
  Timestamp_ns max_difference_ns = 10'000'000;
  // Added to the estimate's stamps before matching (a known clock offset).
  Timestamp_ns estimate_offset_ns = 0;
};

// Matched indices, in increasing order of the shorter trajectory's index.
struct Association {
  std::vector<std::size_t> reference_index;
  std::vector<std::size_t> estimate_index;
  std::size_t size() const { return reference_index.size(); }
};

// Both trajectories must be sorted by time (the readers guarantee it). The result may be
// empty; callers decide whether that is an error.
Association AssociateByTimestamp(const Trajectory& reference, const Trajectory& estimate,
                                 const AssociationOptions& options = {});

// Pairs pose i with pose i for i < min(sizes).
Association AssociateByIndex(std::size_t reference_size, std::size_t estimate_size);

// The index of the pose of `trajectory` (sorted by time) nearest to `t_ns`, the earlier on a
// tie; -1 when it is empty or the nearest is farther than `max_difference_ns`.
long NearestPoseIndex(const Trajectory& trajectory, Timestamp_ns t_ns,
                      Timestamp_ns max_difference_ns);

// The paired poses, in association order: {reference[ref_i]...}, {estimate[est_i]...}.
Trajectory SelectReference(const Trajectory& reference, const Association& association);
Trajectory SelectEstimate(const Trajectory& estimate, const Association& association);

}  // namespace mimic::core
