#include "tests/support/brute_force.h"

#include <cmath>
#include <functional>
#include <map>
#include <tuple>

#include "fsa/robustness.h"

namespace agrl::testing {
namespace {

using fsa::CompareOp;
using fsa::Expr;
using fsa::ExprKind;
using fsa::Formula;
using fsa::Kind;

double EvalExpr(Expr e, const fsa::Trace& tr, int t) {
  auto arg = [&](int k) { return EvalExpr(e.args()[k], tr, t); };
  switch (e.kind()) {
    case ExprKind::kNumber:
      return e.number();
    case ExprKind::kFeature:
      return tr.at(t, tr.FeatureIndex(e.name()));
    case ExprKind::kNeg:
      return -arg(0);
    case ExprKind::kAdd:
      return arg(0) + arg(1);
    case ExprKind::kSub:
      return arg(0) - arg(1);
    case ExprKind::kMul:
      return arg(0) * arg(1);
    case ExprKind::kDiv:
      return arg(0) / arg(1);
    case ExprKind::kAbs:
      return std::fabs(arg(0));
    case ExprKind::kSqrt:
      return std::sqrt(arg(0));
    case ExprKind::kMin:
      return std::fmin(arg(0), arg(1));
    case ExprKind::kMax:
      return std::fmax(arg(0), arg(1));
    case ExprKind::kNorm: {
      double s = 0;
      for (size_t k = 0; k < e.args().size(); ++k)
        s += arg(static_cast<int>(k)) * arg(static_cast<int>(k));
      return std::sqrt(s);
    }
  }
  return 0;
}

struct Brute {
  const fsa::Trace& tr;
  double R;
  std::map<std::tuple<uint32_t, int, int>, double> memo;
  std::map<std::tuple<uint32_t, int, int>, bool> bmemo;

  double Rho(Formula f, int i, int j) {
    auto key = std::make_tuple(f.id(), i, j);
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    double v = 0;
    switch (f.kind()) {
      case Kind::kTrue:
        v = R;
        break;
      case Kind::kFalse:
        v = -R;
        break;
      case Kind::kPredicate:
        v = Rho(f.definition(), i, j);
        break;
      case Kind::kCompare: {
        double l = EvalExpr(f.lhs(), tr, i), r = EvalExpr(f.rhs(), tr, i);
        v = (f.op() == CompareOp::kLt || f.op() == CompareOp::kLe) ? r - l : l - r;
        break;
      }
      case Kind::kNot:
        v = -Rho(f.child(0), i, j);
        break;
      case Kind::kAnd:
        v = R;  // (never empty)
        v = Rho(f.child(0), i, j);
        for (Formula c : f.children()) v = std::min(v, Rho(c, i, j));
        break;
      case Kind::kOr:
        v = Rho(f.child(0), i, j);
        for (Formula c : f.children()) v = std::max(v, Rho(c, i, j));
        break;
      case Kind::kImplies:
        v = std::max(-Rho(f.child(0), i, j), Rho(f.child(1), i, j));
        break;
      case Kind::kNext:
        v = i < j ? Rho(f.child(0), i + 1, j) : -R;
        break;
      case Kind::kEventually:
        v = -R;
        v = Rho(f.child(0), i, j);
        for (int k = i; k <= j; ++k) v = std::max(v, Rho(f.child(0), k, j));
        break;
      case Kind::kUntil:
      case Kind::kThen: {
        bool until = f.kind() == Kind::kUntil;
        double best = -std::numeric_limits<double>::infinity();
        for (int k = i; k <= j; ++k) {
          double left = until ? R : -R;  // the empty min / max
          for (int m = i; m < k; ++m) {
            double p = Rho(f.child(0), m, k);
            left = until ? (m == i ? p : std::min(left, p)) : (m == i ? p : std::max(left, p));
          }
          best = std::max(best, std::min(Rho(f.child(1), k, j), left));
        }
        v = best;
        break;
      }
    }
    memo.emplace(key, v);
    return v;
  }

  bool Sat(Formula f, int i, int j) {
    auto key = std::make_tuple(f.id(), i, j);
    if (auto it = bmemo.find(key); it != bmemo.end()) return it->second;
    bool v = false;
    switch (f.kind()) {
      case Kind::kTrue:
        v = true;
        break;
      case Kind::kFalse:
        v = false;
        break;
      case Kind::kPredicate:
        v = Sat(f.definition(), i, j);
        break;
      case Kind::kCompare: {
        double l = EvalExpr(f.lhs(), tr, i), r = EvalExpr(f.rhs(), tr, i);
        switch (f.op()) {
          case CompareOp::kLt:
            v = l < r;
            break;
          case CompareOp::kLe:
            v = l <= r;
            break;
          case CompareOp::kGt:
            v = l > r;
            break;
          case CompareOp::kGe:
            v = l >= r;
            break;
        }
        break;
      }
      case Kind::kNot:
        v = !Sat(f.child(0), i, j);
        break;
      case Kind::kAnd:
        v = true;
        for (Formula c : f.children()) v = v && Sat(c, i, j);
        break;
      case Kind::kOr:
        v = false;
        for (Formula c : f.children()) v = v || Sat(c, i, j);
        break;
      case Kind::kImplies:
        v = !Sat(f.child(0), i, j) || Sat(f.child(1), i, j);
        break;
      case Kind::kNext:
        v = i < j && Sat(f.child(0), i + 1, j);
        break;
      case Kind::kEventually:
        for (int k = i; k <= j && !v; ++k) v = Sat(f.child(0), k, j);
        break;
      case Kind::kUntil:
        for (int k = i; k <= j && !v; ++k) {
          bool all = true;
          for (int m = i; m < k && all; ++m) all = Sat(f.child(0), m, k);
          v = Sat(f.child(1), k, j) && all;
        }
        break;
      case Kind::kThen:
        for (int k = i; k <= j && !v; ++k) {
          bool some = false;
          for (int m = i; m < k && !some; ++m) some = Sat(f.child(0), m, k);
          v = Sat(f.child(1), k, j) && some;
        }
        break;
    }
    bmemo.emplace(key, v);
    return v;
  }
};

}  // namespace

double BruteRobustnessWindow(Formula phi, const fsa::Trace& trace, int i, int j, double rho_max) {
  Brute b{trace, rho_max, {}, {}};
  return b.Rho(phi, i, j);
}

double BruteRobustness(Formula phi, const fsa::Trace& trace, double rho_max) {
  return BruteRobustnessWindow(phi, trace, 0, trace.num_steps() - 1, rho_max);
}

bool BruteSatisfied(Formula phi, const fsa::Trace& trace) {
  Brute b{trace, 1.0, {}, {}};
  return b.Sat(phi, 0, trace.num_steps() - 1);
}

RandomWorld::RandomWorld() {
  const char* names[] = {"a", "b", "c", "d"};
  for (const char* n : names) {
    std::string feature = std::string("x") + n;
    features.push_back(feature);
    fsa::Source src;
    src.text = feature + " > 0";
    predicates.Define(n, src);
    atoms.push_back(predicates.Find(n)->predicate);
  }
}

Formula RandomFormula(std::mt19937_64& rng, const RandomWorld& world, int depth, int num_atoms) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<uint64_t>(n)); };
  std::function<Formula(int, bool)> state = [&](int d, bool) -> Formula {
    if (d <= 0 || pick(3) == 0) {
      int r = pick(20);
      if (r == 0) return Formula::True();
      if (r == 1) return Formula::False();
      return world.atoms[pick(num_atoms)];
    }
    switch (pick(4)) {
      case 0:
        return Formula::Not(state(d - 1, true));
      case 1:
        return Formula::And({state(d - 1, true), state(d - 1, false)});
      case 2:
        return Formula::Or({state(d - 1, true), state(d - 1, false)});
      default:
        return Formula::Implies(state(d - 1, true), state(d - 1, false));
    }
  };
  // full: this operand must reach depth d.
  std::function<Formula(int, bool)> gen = [&](int d, bool full) -> Formula {
    if (d <= 0) return state(0, false);
    if (!full && pick(4) == 0) return state(std::min(d, 2), false);
    int op = pick(9);
    bool left_full = pick(2) == 0;
    switch (op) {
      case 0:
        return Formula::Not(state(d - 1, full));
      case 1:
        return Formula::And({gen(d - 1, full && left_full), gen(d - 1, full && !left_full)});
      case 2:
        return Formula::Or({gen(d - 1, full && left_full), gen(d - 1, full && !left_full)});
      case 3:
        return Formula::Implies(state(std::min(d - 1, 2), false), gen(d - 1, full));
      case 4:
        return Formula::Next(gen(d - 1, full));
      case 5:
        return Formula::Eventually(gen(d - 1, full));
      case 6:
        return Formula::Until(gen(d - 1, full && left_full), gen(d - 1, full && !left_full));
      default:
        return Formula::Then(gen(d - 1, full && left_full), gen(d - 1, full && !left_full));
    }
  };
  return gen(depth, true);
}

fsa::Trace RandomTrace(std::mt19937_64& rng, const RandomWorld& world, int steps) {
  std::uniform_real_distribution<double> mag(0.05, 1.0);
  Eigen::MatrixXd v(steps, static_cast<int>(world.features.size()));
  for (int t = 0; t < steps; ++t)
    for (int f = 0; f < v.cols(); ++f) v(t, f) = (rng() & 1 ? 1.0 : -1.0) * mag(rng);
  return fsa::Trace(world.features, v);
}

std::vector<uint64_t> Letters(const fsa::Trace& trace, const std::vector<Formula>& atoms,
                              const std::vector<std::string>& features) {
  fsa::AtomEvaluator eval(atoms, features);
  std::vector<uint64_t> letters(trace.num_steps());
  std::vector<double> row(trace.num_features()), rho(atoms.size() + 1);
  for (int t = 0; t < trace.num_steps(); ++t) {
    for (int f = 0; f < trace.num_features(); ++f) row[f] = trace.at(t, f);
    eval.Evaluate(row.data(), rho.data(), &letters[t]);
  }
  return letters;
}

}  // namespace agrl::testing
