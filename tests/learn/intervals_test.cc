// The intervals agrl experiment reports (Wilson, bootstrap) against known
// values, and the held-out scenes' stream against every other stream.

#include "learn/intervals.h"

#include <gtest/gtest.h>

#include <vector>

#include "base/seeds.h"

namespace agrl::learn {
namespace {

TEST(Intervals, WilsonMatchesNewcombesTable) {
  // Newcombe (1998), Statistics in Medicine 17:857, Table I, method 3.
  struct Case {
    long long k, n;
    double low, high;
  } cases[] = {{81, 263, 0.2553, 0.3662},
               {15, 148, 0.0624, 0.1605},
               {0, 20, 0.0, 0.1611},
               {1, 29, 0.0061, 0.1718}};
  for (const Case& c : cases) {
    const Interval w = WilsonInterval(c.k, c.n);
    EXPECT_NEAR(w.low, c.low, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(w.high, c.high, 5e-5) << c.k << "/" << c.n;
  }
}

TEST(Intervals, WilsonAtTheEnds) {
  // 0 of n: [0, z^2 / (n + z^2)]; n of n its mirror image.
  const double z2 = kZ95 * kZ95;
  Interval none = WilsonInterval(0, 10), all = WilsonInterval(10, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, z2 / (10 + z2), 1e-12);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 1 - z2 / (10 + z2), 1e-12);
  Interval empty = WilsonInterval(0, 0);
  EXPECT_EQ(empty.low, 0.0);
  EXPECT_EQ(empty.high, 1.0);
  // The README's two claims the issue called noise: 146 vs 149 of 150.
  EXPECT_TRUE(WilsonInterval(146, 150).Overlaps(WilsonInterval(149, 150)));
  EXPECT_FALSE(WilsonInterval(40, 150).Overlaps(WilsonInterval(149, 150)));
}

TEST(Intervals, BootstrapOfTwoValuesHasTheirRange) {
  // The mean of a resample of {0, 1} is 0, 0.5 or 1 with probabilities
  // 1/4, 1/2, 1/4: its 2.5 % and 97.5 % points are 0 and 1.
  Interval b = BootstrapMeanInterval({{0.0, 1.0}}, 20000, 7);
  EXPECT_EQ(b.low, 0.0);
  EXPECT_EQ(b.high, 1.0);
  // {0, 0, 0, 1}: the mean is k/4, k ~ Binomial(4, 1/4): P(k = 4) = 0.4 %
  // and P(k >= 3) = 5.1 %, so the 97.5 % point is 3/4; P(k = 0) = 32 %.
  b = BootstrapMeanInterval({{0.0, 0.0, 0.0, 1.0}}, 20000, 7);
  EXPECT_EQ(b.low, 0.0);
  EXPECT_EQ(b.high, 0.75);
}

TEST(Intervals, BootstrapIsStratifiedAndDeterministic) {
  // A constant group adds no spread; a group of one value is that value.
  Interval c = BootstrapMeanInterval({{5, 5, 5}, {7}}, 1000, 1);
  EXPECT_EQ(c.low, 6.0);
  EXPECT_EQ(c.high, 6.0);
  EXPECT_EQ(MeanOfMeans({{5, 5, 5}, {7}, {}}), 6.0);
  // 400 trials of a 30 % success: close to the normal interval
  // 0.3 +- 1.96 sqrt(0.3 0.7 / 400) = [0.255, 0.345].
  std::vector<double> g(400, 0.0);
  for (int i = 0; i < 120; ++i) g[static_cast<size_t>(i)] = 1.0;
  Interval n = BootstrapMeanInterval({g}, 10000, 3);
  EXPECT_NEAR(n.low, 0.255, 0.006);
  EXPECT_NEAR(n.high, 0.345, 0.006);
  Interval again = BootstrapMeanInterval({g}, 10000, 3);
  EXPECT_EQ(n.low, again.low);
  EXPECT_EQ(n.high, again.high);
  // Two runs of 200: resampled within each run, the same spread.
  std::vector<double> a(g.begin(), g.begin() + 200), b(g.begin() + 200, g.end());
  Interval split = BootstrapMeanInterval({a, b}, 10000, 3);
  EXPECT_LT(split.low, 0.3);
  EXPECT_GT(split.high, 0.3);
  Interval empty = BootstrapMeanInterval({{}, {}}, 100, 0);
  EXPECT_EQ(empty.low, 0.0);
  EXPECT_EQ(empty.high, 0.0);
}

TEST(Streams, TheHeldOutScenesAreNoOtherStreams) {
  using base::SeedFor;
  using base::Stream;
  // Every stream is increasing in the seed and the index: its largest value
  // for seeds below 1000 and indices below a million is at (999, 999999).
  const Stream others[] = {
      Stream::kDemo,       Stream::kTrainEpisode, Stream::kTrainer,          Stream::kActorInit,
      Stream::kCriticInit, Stream::kCritic2Init,  Stream::kExplorationNoise, Stream::kEvaluation,
      Stream::kFinalVideo, Stream::kEvalCommand,  Stream::kRollout};
  const uint64_t held_low = SeedFor(Stream::kHeldOut, 0, 0);
  for (Stream s : others) {
    EXPECT_LT(SeedFor(s, 999, 999999), held_low) << static_cast<int>(s);
    EXPECT_LE(SeedFor(s, 0, 0), SeedFor(s, 999, 999999));
  }
  // Held-out streams of different --eval-seed values do not meet either.
  EXPECT_LT(SeedFor(Stream::kHeldOut, 0, (1 << 20) - 1), SeedFor(Stream::kHeldOut, 1, 0));
  // The tuning scenes the presets were chosen on (agrl eval's default).
  EXPECT_EQ(SeedFor(Stream::kEvalCommand, 0, 0), 700000u);
  EXPECT_EQ(SeedFor(Stream::kEvalCommand, 0, 49), 700049u);
}

}  // namespace
}  // namespace agrl::learn
