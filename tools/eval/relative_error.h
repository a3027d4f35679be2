#pragma once
// Relative pose error (RPE) over pairs of poses a path distance or a time apart, as evo's
// `evo_rpe ... --delta D --delta_unit m` computes it with consecutive pairs:
// for a pair (i, j), with A = T_i^-1 T_j the motion from i to j,
//   E = A_ref^-1 A_est,  translation error ||t(E)||,  rotation error angle(R(E)).
// RPE is unaffected by a rigid alignment of the estimate (A_est does not change), so the
// estimate is taken as aligned for the APE: with Sim(3) this applies its scale.

#include <cstddef>
#include <string>
#include <vector>

#include "core/time.h"
#include "core/trajectory.h"
#include "tools/eval/statistics.h"

namespace mimic::tools::eval {

struct IndexPair {
  std::size_t first = 0;
  std::size_t second = 0;
};

// evo's filter_pairs_by_path with all_pairs = False: walking along `poses`, the path length
// accumulates from the first pose; each time it reaches `delta_m` the pose is marked and the
// count restarts from zero there. Consecutive marks form the pairs (the first pose itself is
// not a mark). Pass the estimate, as evo does by default.
std::vector<IndexPair> PairsByPathDistance(const core::Trajectory& poses, double delta_m);

// The same over time: the first pose is a mark, and each pose at least `delta_ns` after the
// last mark is the next one; consecutive marks form the pairs.
std::vector<IndexPair> PairsByTimeDelta(const core::Trajectory& poses, core::Timestamp_ns delta_ns);

enum class DeltaUnit { kMeters, kSeconds };

struct RelativeError {
  DeltaUnit unit = DeltaUnit::kMeters;
  double delta = 0.0;                   // in `unit`
  std::vector<IndexPair> pairs;
  std::vector<double> translation_m;    // per pair
  std::vector<double> rotation_deg;     // per pair
  ErrorStatistics translation;          // [m]
  ErrorStatistics rotation;             // [deg]
};

// `reference` and `estimate` matched by index; `pairs` index both.
RelativeError ComputeRelativeError(const core::Trajectory& reference,
                                   const core::Trajectory& estimate,
                                   const std::vector<IndexPair>& pairs, DeltaUnit unit,
                                   double delta);

std::string DeltaUnitName(DeltaUnit unit);  // "m", "s"

}  // namespace mimic::tools::eval
