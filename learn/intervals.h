#pragma once
// Confidence intervals for evaluation results: a success rate's Wilson
// score interval, and a mean's percentile bootstrap interval over trials
// grouped by run. `agrl experiment` puts one beside every figure it reports.

#include <cstdint>
#include <vector>

namespace agrl::learn {

struct Interval {
  double low = 0, high = 0;
  bool Overlaps(const Interval& o) const { return low <= o.high && o.low <= high; }
};

/// z for a two-sided 95 % interval.
inline constexpr double kZ95 = 1.959963984540054;

/// The Wilson score interval of a proportion: `successes` of `trials`
/// (Wilson 1927; Newcombe 1998's method 3). [0, 1] when trials is 0.
Interval WilsonInterval(long long successes, long long trials, double z = kZ95);

/// The percentile bootstrap interval (level 0.95 by default) of the mean of
/// the groups' means: each resample draws every group's values with
/// replacement from that group (stratified by group, e.g. by run), so each
/// group keeps its weight. Deterministic for a given `seed`. Empty groups
/// are skipped; [0, 0] when every group is empty.
Interval BootstrapMeanInterval(const std::vector<std::vector<double>>& groups,
                               int resamples = 10000, uint64_t seed = 0, double level = 0.95);

/// The mean of the groups' means (the statistic BootstrapMeanInterval
/// bounds); 0 when every group is empty.
double MeanOfMeans(const std::vector<std::vector<double>>& groups);

}  // namespace agrl::learn
