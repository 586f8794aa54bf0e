#include "learn/intervals.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace agrl::learn {

Interval WilsonInterval(long long successes, long long trials, double z) {
  if (trials <= 0) return {0, 1};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(std::clamp(successes, 0LL, trials)) / n;
  const double z2 = z * z;
  const double denominator = 1 + z2 / n;
  const double centre = (p + z2 / (2 * n)) / denominator;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denominator;
  // At p = 0 (or 1) the low (high) end is 0 (1) exactly, not a rounding of it.
  return {p == 0 ? 0.0 : std::max(0.0, centre - half), p == 1 ? 1.0 : std::min(1.0, centre + half)};
}

double MeanOfMeans(const std::vector<std::vector<double>>& groups) {
  double sum = 0;
  int used = 0;
  for (const std::vector<double>& g : groups) {
    if (g.empty()) continue;
    double s = 0;
    for (double v : g) s += v;
    sum += s / static_cast<double>(g.size());
    ++used;
  }
  return used == 0 ? 0 : sum / used;
}

Interval BootstrapMeanInterval(const std::vector<std::vector<double>>& groups, int resamples,
                               uint64_t seed, double level) {
  int used = 0;
  for (const std::vector<double>& g : groups) used += g.empty() ? 0 : 1;
  if (used == 0 || resamples < 1) return {0, 0};
  std::mt19937_64 rng(seed);
  std::vector<double> stats(static_cast<size_t>(resamples));
  for (double& stat : stats) {
    double sum = 0;
    for (const std::vector<double>& g : groups) {
      if (g.empty()) continue;
      std::uniform_int_distribution<size_t> pick(0, g.size() - 1);
      double s = 0;
      for (size_t k = 0; k < g.size(); ++k) s += g[pick(rng)];
      sum += s / static_cast<double>(g.size());
    }
    stat = sum / used;
  }
  std::sort(stats.begin(), stats.end());
  // Nearest-rank percentiles: the ceil(q B)-th smallest of the B resamples.
  auto rank = [&](double q) {
    const double r = std::ceil(q * resamples - 1e-9);
    return stats[static_cast<size_t>(std::clamp(r, 1.0, static_cast<double>(resamples))) - 1];
  };
  const double tail = (1 - level) / 2;
  return {rank(tail), rank(1 - tail)};
}

}  // namespace agrl::learn
