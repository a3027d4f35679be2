#include "tools/eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mimic::tools::eval {

ErrorStatistics Summarize(const std::vector<double>& errors) {
  ErrorStatistics stats;
  stats.count = errors.size();
  if (errors.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    stats.rmse = stats.mean = stats.median = stats.std = stats.min = stats.max = nan;
    return stats;
  }
  const double n = static_cast<double>(errors.size());
  double sum = 0.0;
  double sum_squares = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_squares += e * e;
  }
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_squares / n);
  // The deviation from the mean in a second pass: sum_squares/n - mean^2 cancels badly when
  // the spread is small against the mean.
  double sum_deviation_squares = 0.0;
  for (const double e : errors) sum_deviation_squares += (e - stats.mean) * (e - stats.mean);
  stats.std = std::sqrt(sum_deviation_squares / n);

  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t middle = sorted.size() / 2;
  stats.median = sorted.size() % 2 == 1 ? sorted[middle] : 0.5 * (sorted[middle - 1] + sorted[middle]);
  stats.min = sorted.front();
  stats.max = sorted.back();
  return stats;
}

}  // namespace mimic::tools::eval
