#pragma once
// A sampled signal between two keyframes, taken as linear between its samples (and held before
// the first and after the last): the knots of [t_i, t_j] and the signal at a time as a
// combination of at most two samples. Shared by the accelerometer's and the gyroscope's
// integrals, so both read their samples the same way.

#include <array>
#include <utility>
#include <vector>

#include "core/time.h"

namespace mimic::backend::smoother {

// s(t) = Σ weight · s[index], over at most two samples.
using SampleCombination = std::array<std::pair<int, double>, 2>;

// `sample_t_ns` in time order, non-empty.
SampleCombination SampleAt(const std::vector<core::Timestamp_ns>& sample_t_ns,
                           core::Timestamp_ns t_ns);

// The times of `samples` (anything with a t_ns), in their order.
template <typename Sample>
std::vector<core::Timestamp_ns> SampleTimes(const std::vector<Sample>& samples) {
  std::vector<core::Timestamp_ns> t_ns;
  t_ns.reserve(samples.size());
  for (const Sample& s : samples) t_ns.push_back(s.t_ns);
  return t_ns;
}

// Both ends and every sample time strictly between them, in order (t_j > t_i).
std::vector<core::Timestamp_ns> IntegrationKnots(const std::vector<core::Timestamp_ns>& sample_t_ns,
                                                 core::Timestamp_ns t_i_ns,
                                                 core::Timestamp_ns t_j_ns);

}  // namespace mimic::backend::smoother
