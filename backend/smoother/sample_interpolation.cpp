#include "backend/smoother/sample_interpolation.h"

#include <algorithm>

namespace mimic::backend::smoother {

SampleCombination SampleAt(const std::vector<core::Timestamp_ns>& sample_t_ns,
                           core::Timestamp_ns t_ns) {
  const int n = static_cast<int>(sample_t_ns.size());
  const int k1 = static_cast<int>(std::upper_bound(sample_t_ns.begin(), sample_t_ns.end(), t_ns) -
                                  sample_t_ns.begin());  // first sample later than t
  if (k1 == 0) return {{{0, 1.0}, {0, 0.0}}};
  if (k1 == n) return {{{n - 1, 1.0}, {n - 1, 0.0}}};
  const int k0 = k1 - 1;
  const double span = static_cast<double>(sample_t_ns[k1] - sample_t_ns[k0]);
  const double alpha = span > 0.0 ? static_cast<double>(t_ns - sample_t_ns[k0]) / span : 0.0;
  return {{{k0, 1.0 - alpha}, {k1, alpha}}};
}

std::vector<core::Timestamp_ns> IntegrationKnots(const std::vector<core::Timestamp_ns>& sample_t_ns,
                                                 core::Timestamp_ns t_i_ns,
                                                 core::Timestamp_ns t_j_ns) {
  std::vector<core::Timestamp_ns> knots{t_i_ns};
  for (const core::Timestamp_ns t : sample_t_ns) {
    if (t > t_i_ns && t < t_j_ns) knots.push_back(t);
  }
  knots.push_back(t_j_ns);
  return knots;
}

}  // namespace mimic::backend::smoother
