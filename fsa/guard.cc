#include "fsa/guard.h"

#include <algorithm>
#include <functional>
#include <limits>

#include "base/check.h"

namespace agrl::fsa {

std::string SopToString(const Sop& sop, const std::vector<std::string>& names) {
  if (sop.empty()) return "false";
  std::string out;
  for (size_t k = 0; k < sop.size(); ++k) {
    const Cube& c = sop[k];
    if (k > 0) out += " | ";
    if (c.care == 0) return "true";
    bool first = true;
    for (size_t i = 0; i < names.size() && i < 64; ++i) {
      if (!(c.care >> i & 1)) continue;
      if (!first) out += " & ";
      first = false;
      if (!(c.value >> i & 1)) out += '!';
      out += names[i];
    }
  }
  return out;
}

Formula SopToFormula(const Sop& sop, const std::vector<Formula>& atoms) {
  if (sop.empty()) return Formula::False();
  std::vector<Formula> products;
  for (const Cube& c : sop) {
    if (c.care == 0) return Formula::True();
    std::vector<Formula> lits;
    for (size_t i = 0; i < atoms.size() && i < 64; ++i) {
      if (!(c.care >> i & 1)) continue;
      lits.push_back(c.value >> i & 1 ? atoms[i] : Formula::Not(atoms[i]));
    }
    products.push_back(Formula::And(std::move(lits)));
  }
  return Formula::Or(std::move(products));
}

double SopRobustness(const Sop& sop, const double* rho, double rho_max) {
  double best = -rho_max;
  for (const Cube& c : sop) {
    double v = rho_max;
    uint64_t care = c.care;
    while (care != 0) {
      int i = __builtin_ctzll(care);
      care &= care - 1;
      double r = (c.value >> i & 1) ? rho[i] : -rho[i];
      v = r < v ? r : v;
    }
    best = best < v ? v : best;
  }
  return best;
}

void SortSop(Sop* sop) {
  auto key_less = [](const Cube& a, const Cube& b) {
    if (a.num_literals() != b.num_literals()) return a.num_literals() < b.num_literals();
    for (int i = 0; i < 64; ++i) {
      // Per atom: positive (0) < negative (1) < absent (2).
      int ka = !(a.care >> i & 1) ? 2 : (a.value >> i & 1) ? 0 : 1;
      int kb = !(b.care >> i & 1) ? 2 : (b.value >> i & 1) ? 0 : 1;
      if (ka != kb) return ka < kb;
    }
    return false;
  };
  std::sort(sop->begin(), sop->end(), key_less);
}

namespace {

// Is cube c contained in the union of cubes[0..n)? Recursive Shannon
// splitting; the restricted lists live on `arena`, which only grows.
bool CoversIn(std::vector<Cube>* arena, size_t begin, size_t n, Cube c) {
  size_t base = arena->size();
  for (size_t k = 0; k < n; ++k) {
    const Cube d = (*arena)[begin + k];
    uint64_t common = d.care & c.care;
    if ((d.value & common) != (c.value & common)) continue;  // disjoint
    Cube r{d.care & ~c.care, d.value & ~c.care};
    if (r.care == 0) {  // d contains c
      arena->resize(base);
      return true;
    }
    arena->push_back(r);
  }
  size_t m = arena->size() - base;
  if (m == 0) return false;
  // Split on the most frequent variable.
  uint64_t any = 0;
  for (size_t k = 0; k < m; ++k) any |= (*arena)[base + k].care;
  int best = -1, best_count = -1;
  for (uint64_t bits = any; bits != 0; bits &= bits - 1) {
    int v = __builtin_ctzll(bits);
    int count = 0;
    for (size_t k = 0; k < m; ++k) count += (*arena)[base + k].care >> v & 1;
    if (count > best_count) best = v, best_count = count;
  }
  uint64_t bit = uint64_t{1} << best;
  bool covered = CoversIn(arena, base, m, Cube{bit, 0}) && CoversIn(arena, base, m, Cube{bit, bit});
  arena->resize(base);
  return covered;
}

bool Covers(const std::vector<Cube>& cubes, Cube c) {
  thread_local std::vector<Cube> arena;
  arena.assign(cubes.begin(), cubes.end());
  return CoversIn(&arena, 0, cubes.size(), c);
}

// Exact minimum cover over <= kExactSupport variables, by truth table.
struct Exact {
  int v;                     // variables
  std::vector<int> vars;     // local -> atom index
  std::vector<uint64_t> on;  // on-set bitset over 2^v minterms

  bool At(uint32_t m) const { return on[m >> 6] >> (m & 63) & 1; }
};

uint32_t Pow3(int k) {
  uint32_t p = 1;
  while (k-- > 0) p *= 3;
  return p;
}

}  // namespace

MinimizeResult MinimizeCubes(const std::vector<Cube>& input) {
  MinimizeResult result;
  if (input.size() <= 1) {  // a single product (or false) is its own minimum
    result.sop = input;
    return result;
  }
  // Drop duplicates and cubes contained in another.
  std::vector<Cube> cubes;
  for (const Cube& c : input) {
    bool absorbed = false;
    for (const Cube& d : input) {
      bool d_in_c = (d.care & c.care) == d.care && (c.value & d.care) == d.value;
      if (d_in_c && !(d == c)) absorbed = true;
    }
    if (!absorbed && std::find(cubes.begin(), cubes.end(), c) == cubes.end()) cubes.push_back(c);
  }
  if (cubes.size() <= 1) {
    result.sop = cubes;
    return result;
  }
  // Expand every cube to a prime by dropping literals (atom order) while
  // the union still covers it, then drop cubes the others cover.
  // (Dropping all negative literals at once first is a shortcut that
  // succeeds for positive unate functions, the common case for D_q.)
  for (Cube& c : cubes) {
    uint64_t negative = c.care & ~c.value;
    if (negative != 0 && negative != c.care) {
      Cube wider{c.care & ~negative, c.value};
      if (Covers(cubes, wider)) c = wider;
    }
    for (uint64_t m = c.care; m != 0; m &= m - 1) {
      uint64_t bit = m & (~m + 1);
      Cube wider{c.care & ~bit, c.value & ~bit};
      if (Covers(cubes, wider)) c = wider;
    }
  }
  std::vector<Cube> primes;
  for (const Cube& c : cubes) {
    bool absorbed = false;
    for (const Cube& d : primes)
      absorbed = absorbed || ((d.care & c.care) == d.care && (c.value & d.care) == d.value);
    if (absorbed) continue;
    primes.erase(std::remove_if(primes.begin(), primes.end(),
                                [&](const Cube& d) {
                                  return (c.care & d.care) == c.care &&
                                         (d.value & c.care) == c.value;
                                }),
                 primes.end());
    primes.push_back(c);
  }
  std::vector<Cube> others;
  for (size_t k = primes.size(); k-- > 0;) {
    others.clear();
    for (size_t j = 0; j < primes.size(); ++j)
      if (j != k) others.push_back(primes[j]);
    if (!others.empty() && Covers(others, primes[k])) primes.erase(primes.begin() + k);
  }
  SortSop(&primes);
  if (primes.size() <= 1) {
    result.sop = primes;
    return result;
  }
  // A sum of single literals over distinct atoms is minimal: each literal
  // alone covers the letter where only it holds.
  {
    uint64_t seen = 0;
    bool literals = true;
    for (const Cube& c : primes) {
      literals = literals && c.num_literals() == 1 && (seen & c.care) == 0;
      seen |= c.care;
    }
    if (literals) {
      result.sop = primes;
      return result;
    }
  }

  uint64_t support = 0;
  for (const Cube& c : primes) support |= c.care;
  int v = __builtin_popcountll(support);
  if (v > kExactSupport) {
    result.sop = primes;
    result.exact = false;
    return result;
  }

  // Truth table over the support.
  Exact ex;
  ex.v = v;
  for (uint64_t m = support; m != 0; m &= m - 1) ex.vars.push_back(__builtin_ctzll(m));
  uint32_t minterms = 1u << v;
  ex.on.assign((minterms + 63) / 64, 0);
  auto letter_of = [&](uint32_t m) {
    uint64_t l = 0;
    for (int i = 0; i < v; ++i)
      if (m >> i & 1) l |= uint64_t{1} << ex.vars[i];
    return l;
  };
  for (uint32_t m = 0; m < minterms; ++m)
    if (SopContains(primes, letter_of(m))) ex.on[m >> 6] |= uint64_t{1} << (m & 63);

  // Unate functions have a unique irredundant prime cover: the one we have.
  bool unate = true;
  for (int i = 0; i < v && unate; ++i) {
    bool up = true, down = true;
    for (uint32_t m = 0; m < minterms; ++m) {
      if (m >> i & 1) continue;
      bool f0 = ex.At(m), f1 = ex.At(m | (1u << i));
      if (f0 && !f1) up = false;
      if (f1 && !f0) down = false;
    }
    unate = up || down;
  }
  if (unate) {
    result.sop = primes;
    return result;
  }

  // All primes: imp[c] over ternary cubes (digit 0: negative, 1: positive, 2: absent).
  uint32_t n3 = Pow3(v);
  std::vector<uint8_t> imp(n3);
  std::vector<uint32_t> pow3(static_cast<size_t>(v) + 1);
  for (int i = 0; i <= v; ++i) pow3[i] = Pow3(i);
  for (uint32_t c = 0; c < n3; ++c) {
    int dash = -1;
    uint32_t m = 0;
    for (int i = 0; i < v; ++i) {
      uint32_t d = c / pow3[i] % 3;
      if (d == 2) {
        dash = i;
        break;
      }
      if (d == 1) m |= 1u << i;
    }
    if (dash < 0) {
      imp[c] = ex.At(m);
    } else {
      imp[c] = imp[c - 2 * pow3[dash]] && imp[c - pow3[dash]];
    }
  }
  std::vector<Cube> all;
  for (uint32_t c = 0; c < n3; ++c) {
    if (!imp[c]) continue;
    bool prime = true;
    Cube cube;
    for (int i = 0; i < v && prime; ++i) {
      uint32_t d = c / pow3[i] % 3;
      if (d == 2) continue;
      if (imp[c + (2 - d) * pow3[i]]) prime = false;
      cube.care |= uint64_t{1} << ex.vars[i];
      if (d == 1) cube.value |= uint64_t{1} << ex.vars[i];
    }
    if (prime) all.push_back(cube);
  }
  SortSop(&all);

  // Coverage sets and branch and bound over (products, literals).
  size_t words = ex.on.size();
  std::vector<std::vector<uint64_t>> cover(all.size(), std::vector<uint64_t>(words, 0));
  for (uint32_t m = 0; m < minterms; ++m) {
    if (!ex.At(m)) continue;
    uint64_t l = letter_of(m);
    for (size_t p = 0; p < all.size(); ++p)
      if (all[p].Contains(l)) cover[p][m >> 6] |= uint64_t{1} << (m & 63);
  }
  std::vector<size_t> best_set;
  for (size_t k = 0; k < primes.size(); ++k)
    best_set.push_back(std::find(all.begin(), all.end(), primes[k]) - all.begin());
  auto cost = [&](const std::vector<size_t>& set) {
    int lits = 0;
    for (size_t p : set) lits += all[p].num_literals();
    return std::pair<size_t, int>(set.size(), lits);
  };
  auto best_cost = cost(best_set);
  long budget = 2'000'000;
  bool exhausted = false;
  std::vector<size_t> chosen;
  std::vector<uint64_t> covered(words, 0);
  std::function<void()> search = [&]() {
    if (--budget < 0) {
      exhausted = true;
      return;
    }
    // Fewest-covers uncovered minterm.
    int pick = -1;
    size_t pick_count = std::numeric_limits<size_t>::max();
    for (uint32_t m = 0; m < minterms; ++m) {
      if (!ex.At(m) || (covered[m >> 6] >> (m & 63) & 1)) continue;
      size_t count = 0;
      for (size_t p = 0; p < all.size(); ++p) count += cover[p][m >> 6] >> (m & 63) & 1;
      if (count < pick_count) pick = static_cast<int>(m), pick_count = count;
    }
    if (pick < 0) {
      auto c = cost(chosen);
      if (c < best_cost) best_cost = c, best_set = chosen;
      return;
    }
    if (chosen.size() + 1 > best_cost.first) return;  // cannot beat the best
    for (size_t p = 0; p < all.size(); ++p) {
      if (!(cover[p][pick >> 6] >> (pick & 63) & 1)) continue;
      std::vector<uint64_t> saved = covered;
      for (size_t w = 0; w < words; ++w) covered[w] |= cover[p][w];
      chosen.push_back(p);
      search();
      chosen.pop_back();
      covered = saved;
      if (exhausted) return;
    }
  };
  search();
  result.sop.clear();
  for (size_t p : best_set) result.sop.push_back(all[p]);
  SortSop(&result.sop);
  result.exact = !exhausted;
  return result;
}

}  // namespace agrl::fsa
