#include "tests/support/learn_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "fsa/parse.h"

namespace agrl::learn::test {

fsa::Formula Task(const std::string& text) {
  static fsa::PredicateTable* preds = [] {
    auto* t = new fsa::PredicateTable;
    t->Define("red", fsa::Source{"t", "dist_red < 0.1"});
    t->Define("green", fsa::Source{"t", "dist_green < 0.1"});
    return t;
  }();
  fsa::ParseOptions o;
  o.predicates = preds;
  fsa::Formula phi = fsa::Parse(text, o).formula;
  EXPECT_FALSE(phi.is_null()) << text;
  return phi;
}

void Reach1D::Reset(uint64_t seed) {
  std::mt19937_64 r(seed);
  x_ = std::uniform_real_distribution<double>(-2, 2)(r);
  t_ = 0;
}

EnvStep Reach1D::Step(const double* a) {
  x_ += std::clamp(a[0], -0.2, 0.2);
  return {false, ++t_ >= 50};
}

}  // namespace agrl::learn::test
