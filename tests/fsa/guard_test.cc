#include "fsa/guard.h"

#include <gtest/gtest.h>

#include <random>

namespace agrl::fsa {
namespace {

// Brute-force minimum SOP of a function over v variables: all primes, then
// covers by increasing size; cost (products, literals).
std::pair<size_t, int> BruteMinimumCost(uint32_t table, int v) {
  auto f = [&](uint32_t m) { return table >> m & 1; };
  std::vector<Cube> primes;
  int n3 = 1;
  for (int i = 0; i < v; ++i) n3 *= 3;
  auto implicant = [&](Cube c) {
    for (uint32_t m = 0; m < (1u << v); ++m)
      if (c.Contains(m) && !f(m)) return false;
    return true;
  };
  for (int t = 0; t < n3; ++t) {
    Cube c;
    int x = t;
    for (int i = 0; i < v; ++i, x /= 3) {
      if (x % 3 == 2) continue;
      c.care |= 1u << i;
      if (x % 3 == 1) c.value |= 1u << i;
    }
    if (!implicant(c)) continue;
    bool prime = true;
    for (int i = 0; i < v; ++i)
      if (c.care >> i & 1 && implicant(Cube{c.care & ~(1ull << i), c.value & ~(1ull << i)}))
        prime = false;
    if (prime) primes.push_back(c);
  }
  uint32_t on = 0;
  for (uint32_t m = 0; m < (1u << v); ++m) on |= f(m) << m;
  if (on == 0) return {0, 0};
  std::pair<size_t, int> best{1000, 1000};
  size_t np = primes.size();
  for (uint64_t set = 1; set < (uint64_t{1} << np); ++set) {
    size_t count = __builtin_popcountll(set);
    if (count > best.first) continue;
    uint32_t covered = 0;
    int lits = 0;
    for (size_t p = 0; p < np; ++p) {
      if (!(set >> p & 1)) continue;
      lits += primes[p].num_literals();
      for (uint32_t m = 0; m < (1u << v); ++m)
        if (primes[p].Contains(m)) covered |= 1u << m;
    }
    if (covered == on) best = std::min(best, std::make_pair(count, lits));
  }
  return best;
}

TEST(Guard, MinimizeIsExactOnRandomFunctions) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 400; ++k) {
    int v = 2 + k % 3;  // 2..4 variables
    uint32_t table = static_cast<uint32_t>(rng()) & ((1u << (1u << v)) - 1);
    std::vector<Cube> minterms;
    for (uint32_t m = 0; m < (1u << v); ++m)
      if (table >> m & 1) minterms.push_back(Cube{(1u << v) - 1, m});
    MinimizeResult r = MinimizeCubes(minterms);
    EXPECT_TRUE(r.exact);
    for (uint32_t m = 0; m < (1u << v); ++m)
      ASSERT_EQ(SopContains(r.sop, m), (table >> m & 1) != 0) << "table " << table;
    int lits = 0;
    for (const Cube& c : r.sop) lits += c.num_literals();
    EXPECT_EQ(std::make_pair(r.sop.size(), lits), BruteMinimumCost(table, v)) << "table " << table;
  }
}

TEST(Guard, TextFormulaAndRobustness) {
  std::vector<std::string> names = {"red", "green", "blue"};
  Sop s = {Cube{0b011, 0b001}, Cube{0b100, 0b100}};
  EXPECT_EQ(SopToString(s, names), "red & !green | blue");
  EXPECT_EQ(SopToString({}, names), "false");
  EXPECT_EQ(SopToString({Cube{}}, names), "true");
  double rho[3] = {0.5, -0.2, -1.0};
  EXPECT_DOUBLE_EQ(SopRobustness(s, rho, 1.0), 0.2);  // max(min(0.5, 0.2), -1)
  EXPECT_DOUBLE_EQ(SopRobustness({Cube{}}, rho, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(SopRobustness({}, rho, 1.0), -1.0);
}

TEST(Guard, XorNeedsTwoProducts) {
  MinimizeResult r = MinimizeCubes({Cube{3, 1}, Cube{3, 2}});
  EXPECT_EQ(r.sop.size(), 2u);
  EXPECT_EQ(SopToString(r.sop, {"a", "b"}), "a & !b | !a & b");
}

}  // namespace
}  // namespace agrl::fsa
