#include "core/association.h"

#include <algorithm>

namespace mimic::core {

namespace {

Timestamp_ns AbsoluteDifference(Timestamp_ns a, Timestamp_ns b) { return a > b ? a - b : b - a; }

// The index in `stamps` (sorted, read through `stamp_of(i)`) nearest to t, the first such
// index on a tie (numpy's argmin over |stamps - t|, which evo uses, returns the first
// minimum). -1 when empty.
template <typename StampOf>
long NearestIndex(std::size_t size, const StampOf& stamp_of, Timestamp_ns t_ns) {
  if (size == 0) return -1;
  // The first index whose stamp is >= t, by bisection.
  const auto first_not_before = [&](Timestamp_ns value, std::size_t end) {
    std::size_t lo = 0;
    std::size_t hi = end;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (stamp_of(mid) < value) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo;
  };
  const std::size_t after = first_not_before(t_ns, size);
  long best = after < size ? static_cast<long>(after) : -1;
  if (after > 0) {
    // The first of the run of equal stamps just before t.
    const Timestamp_ns before_ns = stamp_of(after - 1);
    const long before = static_cast<long>(first_not_before(before_ns, after));
    if (best < 0 || AbsoluteDifference(before_ns, t_ns) <= AbsoluteDifference(stamp_of(after), t_ns)) {
      best = before;
    }
  }
  return best;
}

long NearestIndex(const std::vector<Timestamp_ns>& stamps, Timestamp_ns t_ns) {
  return NearestIndex(stamps.size(), [&](std::size_t i) { return stamps[i]; }, t_ns);
}

std::vector<Timestamp_ns> StampsOf(const Trajectory& trajectory, Timestamp_ns offset_ns) {
  std::vector<Timestamp_ns> stamps;
  stamps.reserve(trajectory.size());
  for (const StampedPose& pose : trajectory) stamps.push_back(pose.t_ns + offset_ns);
  return stamps;
}

Trajectory Select(const Trajectory& trajectory, const std::vector<std::size_t>& indices) {
  Trajectory selected;
  selected.reserve(indices.size());
  for (const std::size_t i : indices) selected.push_back(trajectory.at(i));
  return selected;
}

}  // namespace

Association AssociateByTimestamp(const Trajectory& reference, const Trajectory& estimate,
                                 const AssociationOptions& options) {
  const std::vector<Timestamp_ns> reference_stamps = StampsOf(reference, 0);
  const std::vector<Timestamp_ns> estimate_stamps = StampsOf(estimate, options.estimate_offset_ns);
  // evo iterates over the shorter trajectory, the estimate (its second one) when both are
  // equally long.
  const bool estimate_shorter = estimate.size() <= reference.size();
  const std::vector<Timestamp_ns>& short_stamps = estimate_shorter ? estimate_stamps : reference_stamps;
  const std::vector<Timestamp_ns>& long_stamps = estimate_shorter ? reference_stamps : estimate_stamps;

  Association association;
  for (std::size_t i = 0; i < short_stamps.size(); ++i) {
    const long j = NearestIndex(long_stamps, short_stamps[i]);
    if (j < 0 || AbsoluteDifference(long_stamps[j], short_stamps[i]) > options.max_difference_ns) {
      continue;
    }
    association.reference_index.push_back(estimate_shorter ? static_cast<std::size_t>(j) : i);
    association.estimate_index.push_back(estimate_shorter ? i : static_cast<std::size_t>(j));
  }
  return association;
}

Association AssociateByIndex(std::size_t reference_size, std::size_t estimate_size) {
  Association association;
  const std::size_t n = std::min(reference_size, estimate_size);
  for (std::size_t i = 0; i < n; ++i) {
    association.reference_index.push_back(i);
    association.estimate_index.push_back(i);
  }
  return association;
}

long NearestPoseIndex(const Trajectory& trajectory, Timestamp_ns t_ns,
                      Timestamp_ns max_difference_ns) {
  const auto stamp_of = [&](std::size_t k) { return trajectory[k].t_ns; };
  const long i = NearestIndex(trajectory.size(), stamp_of, t_ns);
  if (i < 0 || AbsoluteDifference(trajectory[i].t_ns, t_ns) > max_difference_ns) return -1;
  return i;
}

Trajectory SelectReference(const Trajectory& reference, const Association& association) {
  return Select(reference, association.reference_index);
}

Trajectory SelectEstimate(const Trajectory& estimate, const Association& association) {
  return Select(estimate, association.estimate_index);
}

}  // namespace mimic::core
