#include "fsa/robustness.h"

#include <cmath>
#include <deque>
#include <unordered_map>

#include "base/check.h"

namespace agrl::fsa {

std::vector<Diagnostic> CheckFeatures(const std::vector<FeatureUse>& uses,
                                      const std::vector<std::string>& available) {
  std::vector<Diagnostic> errors;
  for (const FeatureUse& u : uses) {
    bool found = false;
    for (const auto& a : available) found = found || a == u.name;
    if (found) continue;
    std::string msg = "unknown feature '" + u.name + "' (available:";
    for (const auto& a : available) msg += " " + a;
    msg += ")";
    errors.push_back(Diagnostic{u.location, std::move(msg), u.source});
  }
  return errors;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The formula flattened to a DAG in postorder: children before parents.
// Named predicates are replaced by their definitions.
struct FNode {
  Kind kind;
  std::vector<int> kids;
  bool state = true;
  CompareOp op = CompareOp::kLt;
  Expr lhs, rhs;
};

struct Flat {
  std::vector<FNode> nodes;
  int root = -1;
  std::unordered_map<uint32_t, int> index;  // formula id -> node

  int Add(Formula f) {
    if (f.kind() == Kind::kPredicate) {
      AGRL_CHECK(
          !f.definition().is_null(),
          "robustness needs every predicate defined (a free atom has no meaning on a trace)");
      return Add(f.definition());
    }
    if (auto it = index.find(f.id()); it != index.end()) return it->second;
    FNode n;
    n.kind = f.kind();
    n.state = f.is_state_formula();
    for (Formula c : f.children()) n.kids.push_back(Add(c));
    if (f.kind() == Kind::kCompare) {
      n.op = f.op();
      n.lhs = f.lhs();
      n.rhs = f.rhs();
    }
    nodes.push_back(std::move(n));
    int i = static_cast<int>(nodes.size()) - 1;
    index.emplace(f.id(), i);
    return i;
  }
};

// A growable pool of equal-length buffers, reset per evaluation.
template <class V>
class Pool {
 public:
  void Reset(size_t len) {
    used_ = 0;
    len_ = len;
  }
  V* Take() {
    if (used_ == bufs_.size()) bufs_.emplace_back();
    std::vector<V>& b = bufs_[used_++];
    if (b.size() < len_) b.resize(len_);
    return b.data();
  }

 private:
  std::deque<std::vector<V>> bufs_;
  size_t used_ = 0, len_ = 0;
};

struct RealSem {
  using V = double;
  double top, bot;
  static constexpr double kMaxId = -kInf;  // identity of max
  static constexpr double kMinId = kInf;   // identity of min
  static double Max(double a, double b) { return a < b ? b : a; }
  static double Min(double a, double b) { return b < a ? b : a; }
  static double Not(double a) { return -a; }
  static double Leaf(double rho, CompareOp) { return rho; }
};

struct BoolSem {
  using V = uint8_t;
  uint8_t top = 1, bot = 0;
  static constexpr uint8_t kMaxId = 0;
  static constexpr uint8_t kMinId = 1;
  static uint8_t Max(uint8_t a, uint8_t b) { return a | b; }
  static uint8_t Min(uint8_t a, uint8_t b) { return a & b; }
  static uint8_t Not(uint8_t a) { return a ^ 1; }
  static uint8_t Leaf(double rho, CompareOp op) {
    bool strict = op == CompareOp::kLt || op == CompareOp::kGt;
    return strict ? rho > 0 : rho >= 0;
  }
};

// Vectorised feature expressions over a range of a trace. No allocation
// once the pool and the argument stack have grown to size.
class ExprEval {
 public:
  struct Ref {
    const double* p = nullptr;
    double c = 0;
    bool is_const = false;
    double at(size_t i) const { return is_const ? c : p[i]; }
  };

  // Evaluations read rows [offset, offset + len) of `trace`.
  void Reset(const Trace* trace, size_t offset, size_t len) {
    trace_ = trace;
    offset_ = offset;
    n_ = len;
    pool_.Reset(len);
    stack_.clear();
  }
  double* Scratch() { return pool_.Take(); }

  Ref Eval(Expr e, const std::unordered_map<std::string, int>& columns) {
    switch (e.kind()) {
      case ExprKind::kNumber:
        return {nullptr, e.number(), true};
      case ExprKind::kFeature: {
        auto it = columns.find(e.name());
        AGRL_CHECK(it != columns.end(), "feature not bound (caller must CheckFeatures first)");
        const double* col = trace_->column(it->second);
        const Eigen::Index stride = trace_->row_stride();
        if (stride == 1) return {col + offset_, 0, false};
        // A strided view (a row-major array): the chunk's rows of this
        // feature, gathered (the chunk is cache-sized, so the next feature's
        // gather reads the same rows from cache).
        double* buf = Scratch();
        for (size_t i = 0; i < n_; ++i)
          buf[i] = col[static_cast<Eigen::Index>(offset_ + i) * stride];
        return {buf, 0, false};
      }
      default:
        break;
    }
    size_t base = stack_.size();
    bool all_const = true;
    for (Expr a : e.args()) {
      Ref r = Eval(a, columns);
      stack_.push_back(r);
      all_const = all_const && r.is_const;
    }
    const Ref* args = stack_.data() + base;
    size_t k = stack_.size() - base;
    Ref out;
    if (all_const) {
      out = {nullptr, Apply(e.kind(), args, k, 0), true};
    } else {
      double* buf = Scratch();
      for (size_t i = 0; i < n_; ++i) buf[i] = Apply(e.kind(), args, k, i);
      out = {buf, 0, false};
    }
    stack_.resize(base);
    return out;
  }

  static double Apply(ExprKind kind, const Ref* a, size_t k, size_t i) {
    switch (kind) {
      case ExprKind::kNeg:
        return -a[0].at(i);
      case ExprKind::kAdd:
        return a[0].at(i) + a[1].at(i);
      case ExprKind::kSub:
        return a[0].at(i) - a[1].at(i);
      case ExprKind::kMul:
        return a[0].at(i) * a[1].at(i);
      case ExprKind::kDiv:
        return a[0].at(i) / a[1].at(i);
      case ExprKind::kAbs:
        return std::fabs(a[0].at(i));
      case ExprKind::kSqrt:
        return std::sqrt(a[0].at(i));
      case ExprKind::kMin:
        return std::fmin(a[0].at(i), a[1].at(i));
      case ExprKind::kMax:
        return std::fmax(a[0].at(i), a[1].at(i));
      case ExprKind::kNorm: {
        double s = 0;
        for (size_t j = 0; j < k; ++j) s += a[j].at(i) * a[j].at(i);
        return std::sqrt(s);
      }
      default:
        return 0;
    }
  }

  // rho of a comparison over the range, into `out`.
  void Compare(const FNode& n, const std::unordered_map<std::string, int>& columns, double* out) {
    if (trace_->row_stride() != 1 && StridedCompare(n, columns, out)) return;
    Ref l = Eval(n.lhs, columns);
    Ref r = Eval(n.rhs, columns);
    bool less = n.op == CompareOp::kLt || n.op == CompareOp::kLe;
    const size_t len = n_;
    // e1 < e2: rho = e2 - e1; e1 > e2: rho = e1 - e2.
    if (l.is_const && !r.is_const) {
      if (less)
        for (size_t i = 0; i < len; ++i) out[i] = r.p[i] - l.c;
      else
        for (size_t i = 0; i < len; ++i) out[i] = l.c - r.p[i];
    } else if (!l.is_const && r.is_const) {
      if (less)
        for (size_t i = 0; i < len; ++i) out[i] = r.c - l.p[i];
      else
        for (size_t i = 0; i < len; ++i) out[i] = l.p[i] - r.c;
    } else {
      for (size_t i = 0; i < len; ++i) out[i] = less ? r.at(i) - l.at(i) : l.at(i) - r.at(i);
    }
  }

 private:
  // A feature against a number on a strided view (a row-major array): rho
  // read straight from the rows, without gathering the feature first.
  bool StridedCompare(const FNode& n, const std::unordered_map<std::string, int>& columns,
                      double* out) {
    const bool feature_left =
        n.lhs.kind() == ExprKind::kFeature && n.rhs.kind() == ExprKind::kNumber;
    const bool feature_right =
        n.rhs.kind() == ExprKind::kFeature && n.lhs.kind() == ExprKind::kNumber;
    if (!feature_left && !feature_right) return false;
    auto it = columns.find(feature_left ? n.lhs.name() : n.rhs.name());
    AGRL_CHECK(it != columns.end(), "feature not bound (caller must CheckFeatures first)");
    const Eigen::Index stride = trace_->row_stride();
    const double* p = trace_->column(it->second) + static_cast<Eigen::Index>(offset_) * stride;
    const double c = feature_left ? n.rhs.number() : n.lhs.number();
    const bool less = n.op == CompareOp::kLt || n.op == CompareOp::kLe;
    // e1 < e2: rho = e2 - e1; e1 > e2: rho = e1 - e2 (as Compare's own paths).
    // A small constant stride (a row-major array of a few features): with
    // it a C-order trace of 3 features went from about 0.86 to 0.93-0.98
    // of a Fortran-order trace's speed (task 1, 10^6 steps).
    const bool flip = feature_left == less;
    switch (stride) {
      case 2:
        StridedRho<2>(p, c, flip, 2, out);
        break;
      case 3:
        StridedRho<3>(p, c, flip, 3, out);
        break;
      case 4:
        StridedRho<4>(p, c, flip, 4, out);
        break;
      default:
        StridedRho<0>(p, c, flip, stride, out);
        break;
    }
    return true;
  }

  // out[i] = c - p[i * stride] (flip) or p[i * stride] - c; S > 0: stride is S.
  template <int S>
  void StridedRho(const double* p, double c, bool flip, Eigen::Index stride, double* out) const {
    const Eigen::Index s = S > 0 ? S : stride;
    if (flip)
      for (size_t i = 0; i < n_; ++i) out[i] = c - p[static_cast<Eigen::Index>(i) * s];
    else
      for (size_t i = 0; i < n_; ++i) out[i] = p[static_cast<Eigen::Index>(i) * s] - c;
  }

  const Trace* trace_ = nullptr;
  size_t offset_ = 0, n_ = 0;
  Pool<double> pool_;
  std::vector<Ref> stack_;
};

// The streaming evaluator for formulas whose U/T left operands are state
// formulas: windows all end at n, so one backward pass per operator, done
// chunk by chunk (cache-sized) with each operator's running state carried
// from the later chunk to the earlier one.
template <class S>
class Stream {
 public:
  using V = typename S::V;
  static constexpr size_t kChunk = 8192;

  Stream(const Flat* flat, S sem) : flat_(flat), sem_(sem) {
    size_t k = flat->nodes.size();
    bufs_.assign(k, std::vector<V>(kChunk));
    rho_.assign(k, std::vector<double>());
    for (size_t i = 0; i < k; ++i)
      if (flat->nodes[i].kind == Kind::kCompare) rho_[i].resize(kChunk);
    carry_.assign(k, Carry{});
    next_first_.assign(k, V{});
  }

  // Evaluates over the whole trace; returns the value at step 0 and, when
  // `signal` is not null, writes the value at every step into it.
  V Run(const Trace& trace, const std::unordered_map<std::string, int>& columns, ExprEval* expr,
        V* signal) {
    const size_t n = static_cast<size_t>(trace.num_steps());
    for (Carry& c : carry_) c = Carry{S::kMaxId, S::kMaxId};
    size_t hi = n;
    while (hi > 0) {
      size_t lo = hi > kChunk ? hi - kChunk : 0;
      size_t len = hi - lo;
      expr->Reset(&trace, lo, len);
      for (size_t k = 0; k < flat_->nodes.size(); ++k) Node(k, len, hi == n, columns, expr);
      for (size_t k = 0; k < flat_->nodes.size(); ++k) next_first_[k] = bufs_[k][0];
      if (signal != nullptr) {
        const V* root = bufs_[flat_->root].data();
        for (size_t i = 0; i < len; ++i) signal[lo + i] = root[i];
      }
      hi = lo;
    }
    return bufs_[flat_->root][0];
  }

 private:
  struct Carry {
    V a, b;  // F: a = running max. U: a = t. T: a = u, b = max of q so far.
  };

  void Node(size_t k, size_t len, bool last_chunk, const std::unordered_map<std::string, int>& cols,
            ExprEval* expr) {
    const FNode& n = flat_->nodes[k];
    V* out = bufs_[k].data();
    auto kid = [&](size_t i) { return bufs_[n.kids[i]].data(); };
    switch (n.kind) {
      case Kind::kTrue:
        for (size_t i = 0; i < len; ++i) out[i] = sem_.top;
        break;
      case Kind::kFalse:
        for (size_t i = 0; i < len; ++i) out[i] = sem_.bot;
        break;
      case Kind::kCompare: {
        double* rho = rho_[k].data();
        expr->Compare(n, cols, rho);
        for (size_t i = 0; i < len; ++i) out[i] = S::Leaf(rho[i], n.op);
        break;
      }
      case Kind::kNot: {
        const V* a = kid(0);
        for (size_t i = 0; i < len; ++i) out[i] = S::Not(a[i]);
        break;
      }
      case Kind::kAnd:
      case Kind::kOr: {
        const V* a = kid(0);
        const V* b = kid(1);
        if (n.kind == Kind::kAnd) {
          for (size_t i = 0; i < len; ++i) out[i] = S::Min(a[i], b[i]);
          for (size_t c = 2; c < n.kids.size(); ++c) {
            const V* d = kid(c);
            for (size_t i = 0; i < len; ++i) out[i] = S::Min(out[i], d[i]);
          }
        } else {
          for (size_t i = 0; i < len; ++i) out[i] = S::Max(a[i], b[i]);
          for (size_t c = 2; c < n.kids.size(); ++c) {
            const V* d = kid(c);
            for (size_t i = 0; i < len; ++i) out[i] = S::Max(out[i], d[i]);
          }
        }
        break;
      }
      case Kind::kImplies: {
        const V* a = kid(0);
        const V* b = kid(1);
        for (size_t i = 0; i < len; ++i) out[i] = S::Max(S::Not(a[i]), b[i]);
        break;
      }
      case Kind::kNext: {
        const V* a = kid(0);
        for (size_t i = 0; i + 1 < len; ++i) out[i] = a[i + 1];
        out[len - 1] = last_chunk ? sem_.bot : next_first_[n.kids[0]];
        break;
      }
      case Kind::kEventually: {
        const V* a = kid(0);
        V acc = carry_[k].a;
        for (size_t i = len; i-- > 0;) out[i] = acc = S::Max(a[i], acc);
        carry_[k].a = acc;
        break;
      }
      case Kind::kUntil: {
        // t: the until value with the empty min at +inf (see UntilPass).
        const V* p = kid(0);
        const V* q = kid(1);
        V t = carry_[k].a;
        for (size_t i = len; i-- > 0;) {
          V c = S::Min(p[i], t);
          out[i] = S::Max(S::Min(q[i], sem_.top), c);
          t = S::Max(q[i], c);
        }
        carry_[k].a = t;
        break;
      }
      case Kind::kThen: {
        const V* p = kid(0);
        const V* q = kid(1);
        V u = carry_[k].a, qmax = carry_[k].b;
        for (size_t i = len; i-- > 0;) {
          u = S::Max(S::Min(p[i], qmax), u);
          out[i] = S::Max(S::Min(q[i], sem_.bot), u);
          qmax = S::Max(qmax, q[i]);
        }
        carry_[k].a = u;
        carry_[k].b = qmax;
        break;
      }
      case Kind::kPredicate:
        AGRL_CHECK(false, "predicates are replaced by their definitions");
    }
  }

  const Flat* flat_;
  S sem_;
  std::vector<std::vector<V>> bufs_;
  std::vector<std::vector<double>> rho_;
  std::vector<Carry> carry_;
  std::vector<V> next_first_;
};

// The window evaluator for one semantics: At(node, j) is rho(node, i, j)
// (or the Boolean verdict) for i = 0..j.
template <class S>
class Engine {
 public:
  using V = typename S::V;
  Engine(const Flat* flat, S sem) : flat_(flat), sem_(sem) {}

  void Reset(size_t len, const std::vector<const double*>* compare_rho) {
    len_ = len;
    pool_.Reset(len);
    memo_.clear();
    state_.assign(flat_->nodes.size(), nullptr);
    compare_rho_ = compare_rho;
  }

  const V* At(int node, int end) {
    const FNode& n = flat_->nodes[node];
    if (n.state) {
      if (state_[node] == nullptr) state_[node] = State(node);
      return state_[node];
    }
    uint64_t key = (static_cast<uint64_t>(node) << 32) | static_cast<uint32_t>(end);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    V* out = Temporal(node, end);
    memo_.emplace(key, out);
    return out;
  }

 private:
  // !, &, |, -> pointwise over [0, len) of the children's windows ending at `end`.
  void Connective(const FNode& n, int end, size_t len, V* out) {
    const V* a = At(n.kids[0], end);
    switch (n.kind) {
      case Kind::kNot:
        for (size_t i = 0; i < len; ++i) out[i] = S::Not(a[i]);
        return;
      case Kind::kImplies: {
        const V* b = At(n.kids[1], end);
        for (size_t i = 0; i < len; ++i) out[i] = S::Max(S::Not(a[i]), b[i]);
        return;
      }
      default: {
        for (size_t i = 0; i < len; ++i) out[i] = a[i];
        for (size_t k = 1; k < n.kids.size(); ++k) {
          const V* b = At(n.kids[k], end);
          if (n.kind == Kind::kAnd) {
            for (size_t i = 0; i < len; ++i) out[i] = S::Min(out[i], b[i]);
          } else {
            for (size_t i = 0; i < len; ++i) out[i] = S::Max(out[i], b[i]);
          }
        }
      }
    }
  }

  // A state formula over the whole trace (its value ignores the window end).
  V* State(int node) {
    const FNode& n = flat_->nodes[node];
    V* out = pool_.Take();
    const size_t len = len_;
    switch (n.kind) {
      case Kind::kTrue:
        for (size_t i = 0; i < len; ++i) out[i] = sem_.top;
        break;
      case Kind::kFalse:
        for (size_t i = 0; i < len; ++i) out[i] = sem_.bot;
        break;
      case Kind::kCompare: {
        const double* rho = (*compare_rho_)[node];
        for (size_t i = 0; i < len; ++i) out[i] = S::Leaf(rho[i], n.op);
        break;
      }
      case Kind::kNot:
      case Kind::kAnd:
      case Kind::kOr:
      case Kind::kImplies:
        Connective(n, 0, len, out);
        break;
      default:
        AGRL_CHECK(false, "not a state formula node");
    }
    return out;
  }

  // A formula with temporal operators, on windows ending at `end`.
  V* Temporal(int node, int end) {
    const FNode& n = flat_->nodes[node];
    V* out = pool_.Take();
    const int j = end;
    switch (n.kind) {
      case Kind::kNot:
      case Kind::kAnd:
      case Kind::kOr:
      case Kind::kImplies:
        Connective(n, j, static_cast<size_t>(j) + 1, out);
        break;
      case Kind::kNext: {
        const V* a = At(n.kids[0], j);
        for (int i = 0; i < j; ++i) out[i] = a[i + 1];
        out[j] = sem_.bot;
        break;
      }
      case Kind::kEventually: {
        const V* a = At(n.kids[0], j);
        V acc = a[j];
        out[j] = acc;
        for (int i = j - 1; i >= 0; --i) out[i] = acc = S::Max(a[i], acc);
        break;
      }
      case Kind::kUntil:
        if (flat_->nodes[n.kids[0]].state) {
          UntilPass(At(n.kids[0], j), At(n.kids[1], j), j, out);
        } else {
          UntilGeneral(n.kids[0], At(n.kids[1], j), j, out);
        }
        break;
      case Kind::kThen:
        if (flat_->nodes[n.kids[0]].state) {
          ThenPass(At(n.kids[0], j), At(n.kids[1], j), j, out);
        } else {
          ThenGeneral(n.kids[0], At(n.kids[1], j), j, out);
        }
        break;
      default:
        AGRL_CHECK(false, "unexpected node in a temporal formula");
    }
    return out;
  }

  // p U q, p a state formula: out[i] = max_k min(q_k, min_{m in [i,k)} p_m),
  // with the empty min (k = i) equal to top. t is the same with the empty
  // min left at +inf, which the recursion needs.
  void UntilPass(const V* p, const V* q, int j, V* out) {
    V t = q[j];
    out[j] = S::Min(q[j], sem_.top);
    for (int i = j - 1; i >= 0; --i) {
      V carry = S::Min(p[i], t);
      out[i] = S::Max(S::Min(q[i], sem_.top), carry);
      t = S::Max(q[i], carry);
    }
  }

  // p T q, p a state formula: out[i] = max_k min(q_k, max_{m in [i,k)} p_m),
  // with the empty max (k = i) equal to bot.
  void ThenPass(const V* p, const V* q, int j, V* out) {
    V u = S::kMaxId;     // max over k in (i, j] of min(q_k, max_{m in [i,k)} p_m)
    V qmax = S::kMaxId;  // max over k in (i, j] of q_k
    out[j] = S::Min(q[j], sem_.bot);
    qmax = q[j];
    for (int i = j - 1; i >= 0; --i) {
      u = S::Max(S::Min(p[i], qmax), u);
      out[i] = S::Max(S::Min(q[i], sem_.bot), u);
      qmax = S::Max(qmax, q[i]);
    }
  }

  // p U q with a temporal p: p is judged on the windows (m, k) that end where
  // q starts; one signal of p per k, O(n^2).
  void UntilGeneral(int p_node, const V* q, int j, V* out) {
    for (int i = 0; i <= j; ++i) out[i] = S::kMaxId;
    for (int k = 0; k <= j; ++k) {
      out[k] = S::Max(out[k], S::Min(q[k], sem_.top));
      if (k == 0) continue;
      const V* p = At(p_node, k);
      V a = S::kMinId;
      for (int i = k - 1; i >= 0; --i) {
        a = S::Min(a, p[i]);
        out[i] = S::Max(out[i], S::Min(q[k], a));
      }
    }
  }

  void ThenGeneral(int p_node, const V* q, int j, V* out) {
    for (int i = 0; i <= j; ++i) out[i] = S::kMaxId;
    for (int k = 0; k <= j; ++k) {
      out[k] = S::Max(out[k], S::Min(q[k], sem_.bot));
      if (k == 0) continue;
      const V* p = At(p_node, k);
      V b = S::kMaxId;
      for (int i = k - 1; i >= 0; --i) {
        b = S::Max(b, p[i]);
        out[i] = S::Max(out[i], S::Min(q[k], b));
      }
    }
  }

  const Flat* flat_;
  S sem_;
  size_t len_ = 0;
  Pool<V> pool_;
  std::unordered_map<uint64_t, V*> memo_;
  std::vector<V*> state_;
  const std::vector<const double*>* compare_rho_ = nullptr;
};

}  // namespace

struct RobustnessEvaluator::Impl {
  Flat flat;
  std::unordered_map<std::string, int> columns;
  size_t num_features = 0;
  ExprEval expr;
  std::vector<const double*> compare_rho;
  Engine<RealSem> real;
  Engine<BoolSem> boolean;
  // When every U/T left operand is a state formula: the O(|phi| n) streaming path.
  std::unique_ptr<Stream<RealSem>> stream_real;
  std::unique_ptr<Stream<BoolSem>> stream_bool;
  std::vector<double> signal;

  Impl(Formula phi, const std::vector<std::string>& names, RobustnessOptions o)
      : real(&flat, RealSem{o.rho_max, -o.rho_max}), boolean(&flat, BoolSem{}) {
    AGRL_CHECK(!phi.is_null(), "null formula");
    AGRL_CHECK(o.rho_max > 0, "rho_max must be positive");
    flat.root = flat.Add(phi);
    bool simple = true;
    for (const FNode& n : flat.nodes)
      if ((n.kind == Kind::kUntil || n.kind == Kind::kThen) && !flat.nodes[n.kids[0]].state)
        simple = false;
    if (simple) {
      stream_real = std::make_unique<Stream<RealSem>>(&flat, RealSem{o.rho_max, -o.rho_max});
      stream_bool = std::make_unique<Stream<BoolSem>>(&flat, BoolSem{});
    }
    for (size_t i = 0; i < names.size(); ++i) columns.emplace(names[i], static_cast<int>(i));
    num_features = names.size();
    for (const FNode& n : flat.nodes) {
      if (n.kind != Kind::kCompare) continue;
      std::vector<std::string> used;
      n.lhs.CollectFeatures(&used);
      n.rhs.CollectFeatures(&used);
      for (const auto& u : used)
        AGRL_CHECK(columns.count(u) == 1, "formula uses a feature the trace lacks");
    }
  }

  void Check(const Trace& trace) const {
    AGRL_CHECK(trace.num_steps() >= 1, "a trace has at least one state");
    AGRL_CHECK(static_cast<size_t>(trace.num_features()) == num_features,
               "trace columns differ from the evaluator's feature names");
  }

  // Binds a trace: computes the robustness of every comparison over it.
  void Bind(const Trace& trace) {
    Check(trace);
    size_t len = static_cast<size_t>(trace.num_steps());
    expr.Reset(&trace, 0, len);
    compare_rho.assign(flat.nodes.size(), nullptr);
    for (size_t k = 0; k < flat.nodes.size(); ++k) {
      const FNode& n = flat.nodes[k];
      if (n.kind != Kind::kCompare) continue;
      double* out = expr.Scratch();
      expr.Compare(n, columns, out);
      compare_rho[k] = out;
    }
    real.Reset(len, &compare_rho);
    boolean.Reset(len, &compare_rho);
  }
};

RobustnessEvaluator::RobustnessEvaluator(Formula phi, const std::vector<std::string>& names,
                                         RobustnessOptions options)
    : impl_(std::make_unique<Impl>(phi, names, options)) {}
RobustnessEvaluator::~RobustnessEvaluator() = default;
RobustnessEvaluator::RobustnessEvaluator(RobustnessEvaluator&&) noexcept = default;
RobustnessEvaluator& RobustnessEvaluator::operator=(RobustnessEvaluator&&) noexcept = default;

double RobustnessEvaluator::Robustness(const Trace& trace) {
  if (impl_->stream_real) {
    impl_->Check(trace);
    return impl_->stream_real->Run(trace, impl_->columns, &impl_->expr, nullptr);
  }
  return Signal(trace)[0];
}

std::span<const double> RobustnessEvaluator::Signal(const Trace& trace) {
  if (impl_->stream_real) {
    impl_->Check(trace);
    impl_->signal.resize(static_cast<size_t>(trace.num_steps()));
    impl_->stream_real->Run(trace, impl_->columns, &impl_->expr, impl_->signal.data());
    return impl_->signal;
  }
  impl_->Bind(trace);
  int n = trace.num_steps() - 1;
  return {impl_->real.At(impl_->flat.root, n), static_cast<size_t>(n) + 1};
}

bool RobustnessEvaluator::Satisfied(const Trace& trace) {
  if (impl_->stream_bool) {
    impl_->Check(trace);
    return impl_->stream_bool->Run(trace, impl_->columns, &impl_->expr, nullptr) != 0;
  }
  impl_->Bind(trace);
  return impl_->boolean.At(impl_->flat.root, trace.num_steps() - 1)[0] != 0;
}

std::vector<double> RobustnessEvaluator::PrefixRobustness(const Trace& trace) {
  std::vector<double> out(static_cast<size_t>(trace.num_steps()));
  if (impl_->stream_real) {
    // Each prefix through the streaming evaluator, whose buffers are a
    // fixed chunk per node: memory O(|phi|) beyond the trace whatever its
    // length (the window table below would hold O(|phi| n^2) values).
    impl_->Check(trace);
    for (int t = 0; t < trace.num_steps(); ++t)
      out[static_cast<size_t>(t)] =
          impl_->stream_real->Run(trace.Prefix(t + 1), impl_->columns, &impl_->expr, nullptr);
    return out;
  }
  impl_->Bind(trace);
  for (int t = 0; t < trace.num_steps(); ++t) out[t] = impl_->real.At(impl_->flat.root, t)[0];
  return out;
}

// ---------------------------------------------------------------- atoms

namespace {

// A state formula or expression compiled to a flat stack program.
enum class Op : uint8_t {
  kConst,
  kFeature,
  kNeg,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kAbs,
  kSqrt,
  kMin,
  kMax,
  kNorm,
  kCmpLess,
  kCmpGreater,  // rho of a comparison from its two operands
  kBoolConst,
  kBoolCmp,  // Boolean channel: see below
  kNot,
  kAnd,
  kOr,
  kImplies,
};

struct Instr {
  Op op;
  int arg = 0;       // feature index, operand count, or comparison strictness
  double value = 0;  // kConst
};

}  // namespace

struct AtomEvaluator::Impl {
  // Each atom: a program computing (rho, holds) pairs on two parallel stacks.
  std::vector<std::vector<Instr>> programs;
  size_t max_stack = 1;
  mutable std::vector<double> rho_stack;
  mutable std::vector<uint8_t> bool_stack;

  void CompileExpr(Expr e, const std::unordered_map<std::string, int>& cols,
                   std::vector<Instr>* prog, size_t* depth, size_t* max_depth) {
    auto push = [&](Instr in, size_t pops) {
      prog->push_back(in);
      *depth = *depth - pops + 1;
      *max_depth = std::max(*max_depth, *depth);
    };
    switch (e.kind()) {
      case ExprKind::kNumber:
        push({Op::kConst, 0, e.number()}, 0);
        return;
      case ExprKind::kFeature: {
        auto it = cols.find(e.name());
        AGRL_CHECK(it != cols.end(), "atom uses a feature that is not available");
        push({Op::kFeature, it->second, 0}, 0);
        return;
      }
      default:
        break;
    }
    for (Expr a : e.args()) CompileExpr(a, cols, prog, depth, max_depth);
    size_t k = e.args().size();
    Op op = e.kind() == ExprKind::kNeg    ? Op::kNeg
            : e.kind() == ExprKind::kAdd  ? Op::kAdd
            : e.kind() == ExprKind::kSub  ? Op::kSub
            : e.kind() == ExprKind::kMul  ? Op::kMul
            : e.kind() == ExprKind::kDiv  ? Op::kDiv
            : e.kind() == ExprKind::kAbs  ? Op::kAbs
            : e.kind() == ExprKind::kSqrt ? Op::kSqrt
            : e.kind() == ExprKind::kMin  ? Op::kMin
            : e.kind() == ExprKind::kMax  ? Op::kMax
                                          : Op::kNorm;
    push({op, static_cast<int>(k), 0}, k);
  }

  void CompileState(Formula f, const std::unordered_map<std::string, int>& cols,
                    std::vector<Instr>* prog, size_t* depth, size_t* max_depth) {
    auto push = [&](Instr in, size_t pops) {
      prog->push_back(in);
      *depth = *depth - pops + 1;
      *max_depth = std::max(*max_depth, *depth);
    };
    switch (f.kind()) {
      case Kind::kTrue:
      case Kind::kFalse:
        // rho_max does not apply to atoms: their bodies have no constants in
        // practice; true/false inside a body count as +-inf.
        push({Op::kBoolConst, f.kind() == Kind::kTrue ? 1 : 0, 0}, 0);
        return;
      case Kind::kPredicate:
        AGRL_CHECK(!f.definition().is_null(), "an atom without definition cannot be evaluated");
        CompileState(f.definition(), cols, prog, depth, max_depth);
        return;
      case Kind::kCompare: {
        CompileExpr(f.lhs(), cols, prog, depth, max_depth);
        CompileExpr(f.rhs(), cols, prog, depth, max_depth);
        bool less = f.op() == CompareOp::kLt || f.op() == CompareOp::kLe;
        bool strict = f.op() == CompareOp::kLt || f.op() == CompareOp::kGt;
        push({less ? Op::kCmpLess : Op::kCmpGreater, strict ? 1 : 0, 0}, 2);
        return;
      }
      case Kind::kNot:
        CompileState(f.child(0), cols, prog, depth, max_depth);
        push({Op::kNot, 1, 0}, 1);
        return;
      case Kind::kAnd:
      case Kind::kOr:
      case Kind::kImplies: {
        for (Formula c : f.children()) CompileState(c, cols, prog, depth, max_depth);
        size_t k = f.children().size();
        Op op = f.kind() == Kind::kAnd ? Op::kAnd : f.kind() == Kind::kOr ? Op::kOr : Op::kImplies;
        push({op, static_cast<int>(k), 0}, k);
        return;
      }
      default:
        AGRL_CHECK(false, "an atom must be a state formula");
    }
  }

  void Run(const std::vector<Instr>& prog, const double* x, double* rho, bool* holds) const {
    double* s = rho_stack.data();
    uint8_t* b = bool_stack.data();
    size_t sp = 0;
    for (const Instr& in : prog) {
      switch (in.op) {
        case Op::kConst:
          s[sp++] = in.value;
          break;
        case Op::kFeature:
          s[sp++] = x[in.arg];
          break;
        case Op::kNeg:
          s[sp - 1] = -s[sp - 1];
          break;
        case Op::kAdd:
          s[sp - 2] += s[sp - 1];
          --sp;
          break;
        case Op::kSub:
          s[sp - 2] -= s[sp - 1];
          --sp;
          break;
        case Op::kMul:
          s[sp - 2] *= s[sp - 1];
          --sp;
          break;
        case Op::kDiv:
          s[sp - 2] /= s[sp - 1];
          --sp;
          break;
        case Op::kAbs:
          s[sp - 1] = std::fabs(s[sp - 1]);
          break;
        case Op::kSqrt:
          s[sp - 1] = std::sqrt(s[sp - 1]);
          break;
        case Op::kMin:
          s[sp - 2] = std::fmin(s[sp - 2], s[sp - 1]);
          --sp;
          break;
        case Op::kMax:
          s[sp - 2] = std::fmax(s[sp - 2], s[sp - 1]);
          --sp;
          break;
        case Op::kNorm: {
          double acc = 0;
          for (int k = 0; k < in.arg; ++k) acc += s[sp - 1 - k] * s[sp - 1 - k];
          sp -= static_cast<size_t>(in.arg);
          s[sp++] = std::sqrt(acc);
          break;
        }
        case Op::kCmpLess:
        case Op::kCmpGreater: {
          double r = in.op == Op::kCmpLess ? s[sp - 1] - s[sp - 2] : s[sp - 2] - s[sp - 1];
          --sp;
          s[sp - 1] = r;
          b[sp - 1] = in.arg ? r > 0 : r >= 0;
          break;
        }
        case Op::kBoolConst:
          s[sp] = in.arg ? kInf : -kInf;
          b[sp++] = static_cast<uint8_t>(in.arg);
          break;
        case Op::kBoolCmp:
          break;
        case Op::kNot:
          s[sp - 1] = -s[sp - 1];
          b[sp - 1] ^= 1;
          break;
        case Op::kAnd:
        case Op::kOr: {
          size_t k = static_cast<size_t>(in.arg);
          double r = s[sp - k];
          uint8_t v = b[sp - k];
          for (size_t i = sp - k + 1; i < sp; ++i) {
            r = in.op == Op::kAnd ? (s[i] < r ? s[i] : r) : (r < s[i] ? s[i] : r);
            v = in.op == Op::kAnd ? (v & b[i]) : (v | b[i]);
          }
          sp -= k;
          s[sp] = r;
          b[sp++] = v;
          break;
        }
        case Op::kImplies: {
          double na = -s[sp - 2];
          s[sp - 2] = na < s[sp - 1] ? s[sp - 1] : na;
          b[sp - 2] = static_cast<uint8_t>((b[sp - 2] ^ 1) | b[sp - 1]);
          --sp;
          break;
        }
      }
    }
    *rho = s[0];
    *holds = b[0] != 0;
  }
};

AtomEvaluator::AtomEvaluator(const std::vector<Formula>& atoms,
                             const std::vector<std::string>& names)
    : impl_(std::make_unique<Impl>()) {
  AGRL_CHECK(atoms.size() <= 64, "at most 64 atoms");
  std::unordered_map<std::string, int> cols;
  for (size_t i = 0; i < names.size(); ++i) cols.emplace(names[i], static_cast<int>(i));
  for (Formula a : atoms) {
    AGRL_CHECK(a.is_atom(), "AtomEvaluator takes predicates and comparisons");
    std::vector<Instr> prog;
    size_t depth = 0, max_depth = 1;
    impl_->CompileState(a, cols, &prog, &depth, &max_depth);
    impl_->max_stack = std::max(impl_->max_stack, max_depth);
    impl_->programs.push_back(std::move(prog));
  }
  impl_->rho_stack.resize(impl_->max_stack + 1);
  impl_->bool_stack.resize(impl_->max_stack + 1);
}
AtomEvaluator::~AtomEvaluator() = default;
AtomEvaluator::AtomEvaluator(AtomEvaluator&&) noexcept = default;
AtomEvaluator& AtomEvaluator::operator=(AtomEvaluator&&) noexcept = default;

size_t AtomEvaluator::num_atoms() const { return impl_->programs.size(); }

void AtomEvaluator::Evaluate(const double* features, double* rho, uint64_t* letter) const {
  uint64_t l = 0;
  for (size_t i = 0; i < impl_->programs.size(); ++i) {
    bool holds = false;
    impl_->Run(impl_->programs[i], features, &rho[i], &holds);
    if (holds) l |= uint64_t{1} << i;
  }
  *letter = l;
}

}  // namespace agrl::fsa
