#pragma once
// Summary statistics of a list of errors, computed as evo computes them (numpy): rmse is
// sqrt(mean(e^2)), std the population standard deviation (ddof = 0), median the mean of the
// two middle values for an even count.

#include <cstddef>
#include <vector>

namespace mimic::tools::eval {

struct ErrorStatistics {
  std::size_t count = 0;
  // All NaN when count == 0.
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

ErrorStatistics Summarize(const std::vector<double>& errors);

}  // namespace mimic::tools::eval
