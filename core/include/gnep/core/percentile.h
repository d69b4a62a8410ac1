// Nearest-rank percentile, the one definition behind every p50/p99/max this
// project reports (solve times, latencies).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gnep::core {

// p in [0, 100]; NaN for an empty sample (summary.json writes it as null:
// a figure that does not exist).
inline double percentile(std::vector<double> sample, double p) {
  if (sample.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(sample.begin(), sample.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sample.size()));
  return sample[static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(sample.size()))) - 1];
}

// The arithmetic mean beside the percentiles (a mean adds up over parts, a
// percentile does not); NaN for an empty sample.
inline double mean(const std::vector<double>& sample) {
  if (sample.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double x : sample) sum += x;
  return sum / static_cast<double>(sample.size());
}

}  // namespace gnep::core
