#include "fsa/automaton.h"

#include <algorithm>
#include <deque>
#include <map>
#include <unordered_map>

#include "base/check.h"

namespace agrl::fsa {

std::string CoSafeProblem(Formula phi) {
  if (phi.is_null()) return "no formula";
  std::string problem;
  std::function<void(Formula)> walk = [&](Formula f) {
    if (!problem.empty()) return;
    if (f.kind() == Kind::kNot && !f.child(0).is_state_formula())
      problem = "'!' over a temporal operator in " + f.ToString();
    if (f.kind() == Kind::kImplies && !f.child(0).is_state_formula())
      problem = "a temporal operator on the left of '->' in " + f.ToString();
    for (Formula c : f.children()) walk(c);
  };
  walk(phi);
  if (problem.empty() && phi.Atoms().size() > static_cast<size_t>(Automaton::kMaxAtoms))
    problem = "more than " + std::to_string(Automaton::kMaxAtoms) + " atoms (" +
              std::to_string(phi.Atoms().size()) + ")";
  return problem;
}

namespace {

struct VecHash {
  size_t operator()(const std::vector<int>& v) const {
    size_t h = v.size();
    for (int x : v) h ^= static_cast<size_t>(x) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
  }
};

struct Key3 {
  int a, b, c;
  friend bool operator==(const Key3&, const Key3&) = default;
};
struct Key3Hash {
  size_t operator()(const Key3& k) const {
    uint64_t h = static_cast<uint32_t>(k.a);
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<uint32_t>(k.b);
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<uint32_t>(k.c);
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

// An open-addressing hash map from Key3 to int: the unique and memo tables
// of the diagrams, which see millions of inserts for large automata.
class Key3Map {
 public:
  Key3Map() { Rehash(64); }
  // Returns the value for k, inserting `value` first when k is absent.
  std::pair<int, bool> Emplace(const Key3& k, int value) {
    if ((size_ + 1) * 2 > slots_.size()) Rehash(slots_.size() * 2);
    size_t i = Key3Hash()(k) & (slots_.size() - 1);
    while (true) {
      Slot& s = slots_[i];
      if (s.gen != gen_) {
        s = Slot{k, value, gen_};
        ++size_;
        return {value, true};
      }
      if (s.key == k) return {s.value, false};
      i = (i + 1) & (slots_.size() - 1);
    }
  }
  const int* Find(const Key3& k) const {
    size_t i = Key3Hash()(k) & (slots_.size() - 1);
    while (true) {
      const Slot& s = slots_[i];
      if (s.gen != gen_) return nullptr;
      if (s.key == k) return &s.value;
      i = (i + 1) & (slots_.size() - 1);
    }
  }
  // O(1): slots of older generations count as empty.
  void Clear() {
    ++gen_;
    size_ = 0;
  }

 private:
  struct Slot {
    Key3 key{0, 0, 0};
    int value = 0;
    uint32_t gen = 0;
  };
  void Rehash(size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    uint32_t old_gen = gen_;
    slots_.assign(capacity, Slot{});
    gen_ = 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.gen == old_gen) Emplace(s.key, s.value);
  }
  std::vector<Slot> slots_;
  size_t size_ = 0;
  uint32_t gen_ = 1;
};

// Residual obligations, ACI-normalised as DNFs: a residual is an antichain
// of clauses, a clause a set of obligations that must all hold on the rest
// of the word. The empty DNF is false (bot); the DNF with the empty clause
// is true even on an empty rest (top: accepted).
class Residuals {
 public:
  // kN: f must hold on a nonempty rest. kUP/kTP: pending left operands of
  // f = p U q / p T q (the clause), see ObligationBdd.
  enum Kind : uint8_t { kN, kUP, kTP };
  struct Obl {
    Kind kind;
    Formula f;
    int clause;
  };

  Residuals() {
    bot_ = Res({});
    int empty = Clause({});
    top_ = Res({empty});
  }
  int top() const { return top_; }
  int bot() const { return bot_; }
  const Obl& obl(int o) const { return obls_[o]; }
  const std::vector<int>& clauses(int r) const { return res_[r]; }
  const std::vector<int>& clause(int c) const { return clauses_[c]; }
  size_t num_residuals() const { return res_.size(); }

  int Obligation(Kind kind, Formula f, int clause = -1) {
    Key3 k{static_cast<int>(kind), static_cast<int>(f.id()), clause};
    auto [it, fresh] = obl_index_.emplace(k, static_cast<int>(obls_.size()));
    if (fresh) obls_.push_back(Obl{kind, f, clause});
    return it->second;
  }
  int Clause(std::vector<int> obls) {
    std::sort(obls.begin(), obls.end());
    obls.erase(std::unique(obls.begin(), obls.end()), obls.end());
    auto [it, fresh] = clause_index_.emplace(obls, static_cast<int>(clauses_.size()));
    if (fresh) clauses_.push_back(std::move(obls));
    return it->second;
  }
  // Normalises: sorted, no duplicates, no clause that contains another.
  int Res(std::vector<int> cls) {
    std::sort(cls.begin(), cls.end());
    cls.erase(std::unique(cls.begin(), cls.end()), cls.end());
    if (cls.size() > 1) {
      std::vector<int> kept;
      for (int c : cls) {
        bool absorbed = false;
        for (int d : cls) {
          if (d == c || clauses_[d].size() > clauses_[c].size()) continue;
          if (clauses_[d].size() == clauses_[c].size()) continue;  // distinct sets of equal size
          if (std::includes(clauses_[c].begin(), clauses_[c].end(), clauses_[d].begin(),
                            clauses_[d].end())) {
            absorbed = true;
            break;
          }
        }
        if (!absorbed) kept.push_back(c);
      }
      cls = std::move(kept);
    }
    auto [it, fresh] = res_index_.emplace(cls, static_cast<int>(res_.size()));
    if (fresh) res_.push_back(std::move(cls));
    return it->second;
  }
  int Single(int obl) { return Res({Clause({obl})}); }

  int And(int a, int b) {
    if (a == bot_ || b == bot_) return bot_;
    if (a == top_) return b;
    if (b == top_ || a == b) return a;
    if (a > b) std::swap(a, b);
    Key3 k{a, b, 0};
    if (auto it = ops_.find(k); it != ops_.end()) return it->second;
    std::vector<int> out;
    for (int ca : res_[a]) {
      for (int cb : res_[b]) {
        std::vector<int> merged;
        std::set_union(clauses_[ca].begin(), clauses_[ca].end(), clauses_[cb].begin(),
                       clauses_[cb].end(), std::back_inserter(merged));
        out.push_back(Clause(std::move(merged)));
      }
    }
    int r = Res(std::move(out));
    ops_.emplace(k, r);
    return r;
  }
  int Or(int a, int b) {
    if (a == top_ || b == top_) return top_;
    if (a == bot_) return b;
    if (b == bot_ || a == b) return a;
    if (a > b) std::swap(a, b);
    Key3 k{a, b, 1};
    if (auto it = ops_.find(k); it != ops_.end()) return it->second;
    std::vector<int> out = res_[a];
    out.insert(out.end(), res_[b].begin(), res_[b].end());
    int r = Res(std::move(out));
    ops_.emplace(k, r);
    return r;
  }

 private:
  std::vector<Obl> obls_;
  std::unordered_map<Key3, int, Key3Hash> obl_index_;
  std::vector<std::vector<int>> clauses_;
  std::unordered_map<std::vector<int>, int, VecHash> clause_index_;
  std::vector<std::vector<int>> res_;
  std::unordered_map<std::vector<int>, int, VecHash> res_index_;
  std::unordered_map<Key3, int, Key3Hash> ops_;
  int top_ = 0, bot_ = 0;
};

// A multi-terminal BDD over the atoms whose terminals are residuals: the
// symbolic progression of a residual by the next letter. code >= 0 is an
// internal node, code < 0 the terminal residual ~code.
class Progression {
 public:
  Progression(const std::vector<Formula>& atoms) {
    for (size_t i = 0; i < atoms.size(); ++i)
      atom_index_.emplace(atoms[i].id(), static_cast<int>(i));
  }

  Residuals& residuals() { return R_; }
  static bool IsTerm(int c) { return c < 0; }
  static int Term(int r) { return ~r; }
  static int ResOf(int c) { return ~c; }
  struct Node {
    int var, lo, hi;
  };
  const Node& node(int c) const { return nodes_[c]; }
  size_t num_nodes() const { return nodes_.size(); }

  // The residual "phi must hold on a nonempty rest", N distributed over the
  // temporal & and |.
  int MakeN(Formula f) {
    if (auto it = make_n_.find(f.id()); it != make_n_.end()) return it->second;
    int r;
    if (f.kind() == Kind::kFalse) {
      r = R_.bot();
    } else if (f.kind() == Kind::kAnd && !f.is_state_formula()) {
      r = R_.top();
      for (Formula c : f.children()) r = R_.And(r, MakeN(c));
    } else if (f.kind() == Kind::kOr && !f.is_state_formula()) {
      r = R_.bot();
      for (Formula c : f.children()) r = R_.Or(r, MakeN(c));
    } else {
      r = R_.Single(R_.Obligation(Residuals::kN, f));
    }
    make_n_.emplace(f.id(), r);
    return r;
  }

  // Progression of a residual by one letter, as a BDD over the letter's atoms.
  int ProgRes(int r) {
    if (r == R_.bot()) return Term(R_.bot());
    if (r == R_.top()) return Term(R_.top());
    if (auto it = prog_res_.find(r); it != prog_res_.end()) return it->second;
    int out = Term(R_.bot());
    // Copy: the clause lists may move while we progress.
    std::vector<int> cls = R_.clauses(r);
    for (int c : cls) {
      int conj = Term(R_.top());
      std::vector<int> obls = R_.clause(c);
      for (int o : obls) conj = Apply(true, conj, ObligationBdd(o));
      out = Apply(false, out, conj);
    }
    prog_res_.emplace(r, out);
    return out;
  }

 private:
  enum MapFn : int { kIsTop = 0, kNot = 1, kUPDist = 2, kTPDist = 3 };

  int ProgN(Formula f) { return ProgRes(MakeN(f)); }

  int ObligationBdd(int o) {
    if (auto it = obl_bdd_.find(o); it != obl_bdd_.end()) return it->second;
    Residuals::Obl ob = R_.obl(o);
    Formula f = ob.f;
    int out = 0;
    if (ob.kind == Residuals::kN) {
      switch (f.kind()) {
        case Kind::kTrue:
          out = Term(R_.top());
          break;
        case Kind::kFalse:
          out = Term(R_.bot());
          break;
        case Kind::kPredicate:
        case Kind::kCompare: {
          int var = atom_index_.at(f.id());
          out = Make(var, Term(R_.bot()), Term(R_.top()));
          break;
        }
        case Kind::kNot:
          out = Map(kNot, f, ProgN(f.child(0)));
          break;
        case Kind::kAnd:
        case Kind::kOr: {
          bool is_and = f.kind() == Kind::kAnd;
          out = Term(is_and ? R_.top() : R_.bot());
          for (Formula c : f.children()) out = Apply(is_and, out, ProgN(c));
          break;
        }
        case Kind::kImplies:
          out = Apply(false, Map(kNot, f, ProgN(f.child(0))), ProgN(f.child(1)));
          break;
        case Kind::kNext:
          out = Term(MakeN(f.child(0)));
          break;
        case Kind::kEventually:
          out = Apply(false, ProgN(f.child(0)), Term(R_.Single(o)));
          break;
        case Kind::kUntil:
          // q now, or p starts a pending window and q comes later.
          out = Apply(false, ProgN(f.child(1)), Map(kUPDist, f, ProgN(f.child(0))));
          break;
        case Kind::kThen:
          // some p window must start strictly before q does.
          out = Map(kTPDist, f, ProgN(f.child(0)));
          break;
      }
    } else {
      // Pending windows of the left operand p (the clause); q may start at
      // this letter only if every (U) / some (T) pending window ends here.
      int pending = ProgRes(R_.Res({ob.clause}));
      int q_now = Apply(true, Map(kIsTop, f, pending), ProgN(f.child(1)));
      int rest;
      if (ob.kind == Residuals::kUP) {
        rest = Map(kUPDist, f, Apply(true, pending, ProgN(f.child(0))));
      } else {
        rest = Map(kTPDist, f, Apply(false, pending, ProgN(f.child(0))));
      }
      out = Apply(false, q_now, rest);
    }
    obl_bdd_.emplace(o, out);
    return out;
  }

  int MapTerminal(MapFn fn, Formula f, int r) {
    switch (fn) {
      case kIsTop:
        return r == R_.top() ? R_.top() : R_.bot();
      case kNot:
        AGRL_CHECK(r == R_.top() || r == R_.bot(), "negation of a temporal residual");
        return r == R_.top() ? R_.bot() : R_.top();
      case kUPDist: {
        if (r == R_.bot()) return R_.bot();
        if (r == R_.top()) return MakeN(f);  // nothing pending: p U q afresh
        int out = R_.bot();
        std::vector<int> cls = R_.clauses(r);
        for (int c : cls) out = R_.Or(out, R_.Single(R_.Obligation(Residuals::kUP, f, c)));
        return out;
      }
      case kTPDist: {
        if (r == R_.bot()) return MakeN(f);  // no pending window: p T q afresh
        int out = R_.bot();
        std::vector<int> cls = R_.clauses(r);
        for (int c : cls) out = R_.Or(out, R_.Single(R_.Obligation(Residuals::kTP, f, c)));
        return out;
      }
    }
    return R_.bot();
  }

  int Map(MapFn fn, Formula f, int u) {
    if (IsTerm(u)) return Term(MapTerminal(fn, f, ResOf(u)));
    Key3 k{static_cast<int>(fn), static_cast<int>(f.id()), u};
    if (const int* hit = map_memo_.Find(k)) return *hit;
    Node n = nodes_[u];
    int lo = Map(fn, f, n.lo);
    int hi = Map(fn, f, n.hi);
    int out = Make(n.var, lo, hi);
    map_memo_.Emplace(k, out);
    return out;
  }

  int Make(int var, int lo, int hi) {
    if (lo == hi) return lo;
    auto [id, fresh] = unique_.Emplace(Key3{var, lo, hi}, static_cast<int>(nodes_.size()));
    if (fresh) nodes_.push_back(Node{var, lo, hi});
    return id;
  }

  int VarOf(int c) const { return IsTerm(c) ? (1 << 30) : nodes_[c].var; }

  int Apply(bool is_and, int u, int v) {
    int bot = Term(R_.bot()), top = Term(R_.top());
    if (is_and) {
      if (u == bot || v == bot) return bot;
      if (u == top) return v;
      if (v == top) return u;
    } else {
      if (u == top || v == top) return top;
      if (u == bot) return v;
      if (v == bot) return u;
    }
    if (u == v) return u;
    if (IsTerm(u) && IsTerm(v))
      return Term(is_and ? R_.And(ResOf(u), ResOf(v)) : R_.Or(ResOf(u), ResOf(v)));
    if (u > v) std::swap(u, v);
    Key3 k{u, v, is_and ? 1 : 0};
    if (const int* hit = apply_memo_.Find(k)) return *hit;
    int var = std::min(VarOf(u), VarOf(v));
    int u0 = VarOf(u) == var ? nodes_[u].lo : u, u1 = VarOf(u) == var ? nodes_[u].hi : u;
    int v0 = VarOf(v) == var ? nodes_[v].lo : v, v1 = VarOf(v) == var ? nodes_[v].hi : v;
    int lo = Apply(is_and, u0, v0);
    int hi = Apply(is_and, u1, v1);
    int out = Make(var, lo, hi);
    apply_memo_.Emplace(k, out);
    return out;
  }

  Residuals R_;
  std::unordered_map<uint32_t, int> atom_index_;
  std::vector<Node> nodes_;
  Key3Map unique_, apply_memo_, map_memo_;
  std::unordered_map<uint32_t, int> make_n_;
  std::unordered_map<int, int> prog_res_, obl_bdd_;
};

// A reduced ordered decision diagram whose terminals are small integers
// (blocks of states, or 0/1); used per Moore round and for guards.
class Rbdd {
 public:
  struct Node {
    int var, lo, hi;  // children: >= 0 node, < 0 terminal ~t
  };
  int Make(int var, int lo, int hi) {
    if (lo == hi) return lo;
    auto [id, fresh] = unique_.Emplace(Key3{var, lo, hi}, static_cast<int>(nodes_.size()));
    if (fresh) nodes_.push_back(Node{var, lo, hi});
    return id;
  }
  const Node& node(int c) const { return nodes_[c]; }
  size_t size() const { return nodes_.size(); }
  void Clear() {
    nodes_.clear();
    unique_.Clear();
  }

  // The disjoint cubes of the paths from `root`, with their terminals.
  void Paths(int root, std::vector<std::pair<Cube, int>>* out) const {
    std::vector<std::pair<int, Cube>> stack{{root, Cube{}}};
    while (!stack.empty()) {
      auto [c, cube] = stack.back();
      stack.pop_back();
      if (c < 0) {
        out->push_back({cube, ~c});
        continue;
      }
      const Node& n = nodes_[c];
      uint64_t bit = uint64_t{1} << n.var;
      stack.push_back({n.hi, Cube{cube.care | bit, cube.value | bit}});
      stack.push_back({n.lo, Cube{cube.care | bit, cube.value}});
    }
  }

 private:
  std::vector<Node> nodes_;
  Key3Map unique_;
};

}  // namespace

Automaton Automaton::Build(Formula phi, int max_states) {
  std::string problem = CoSafeProblem(phi);
  if (!problem.empty())
    throw AutomatonError("cannot build the automaton of " + phi.ToString() + ": " + problem);
  Automaton a;
  a.formula_ = phi;
  a.atoms_ = phi.Atoms();
  for (Formula f : a.atoms_) a.atom_names_.push_back(f.ToString());

  // 1. Explore residuals from N(phi).
  Progression prog(a.atoms_);
  Residuals& R = prog.residuals();
  std::vector<int> res_of_state;
  std::vector<int> trans;  // per state: its progression BDD
  std::vector<int> state_of_res;
  auto state_for = [&](int r) {
    if (static_cast<size_t>(r) >= state_of_res.size()) state_of_res.resize(r + 1, -1);
    if (state_of_res[r] < 0) {
      state_of_res[r] = static_cast<int>(res_of_state.size());
      res_of_state.push_back(r);
    }
    return state_of_res[r];
  };
  state_for(prog.MakeN(phi));
  std::vector<uint32_t> seen_stamp;
  for (size_t s = 0; s < res_of_state.size(); ++s) {
    if (static_cast<int>(res_of_state.size()) > max_states)
      throw AutomatonError(
          "the automaton of " + phi.ToString() + " has more than " + std::to_string(max_states) +
          " states (" + std::to_string(res_of_state.size()) + " found after exploring " +
          std::to_string(s) + "): simplify the formula or raise the limit (--max-states)");
    int t = prog.ProgRes(res_of_state[s]);
    trans.push_back(t);
    // Visit the terminals of t.
    seen_stamp.resize(prog.num_nodes(), 0);
    std::vector<int> stack{t};
    while (!stack.empty()) {
      int c = stack.back();
      stack.pop_back();
      if (Progression::IsTerm(c)) {
        state_for(Progression::ResOf(c));
        continue;
      }
      if (seen_stamp[c] == s + 1) continue;
      seen_stamp[c] = static_cast<uint32_t>(s + 1);
      stack.push_back(prog.node(c).lo);
      stack.push_back(prog.node(c).hi);
    }
  }
  const int n = static_cast<int>(res_of_state.size());

  // 2. Moore minimisation: refine {accepting, rejecting} by the reduced
  //    transition diagram over blocks until stable.
  std::vector<int> block(n);
  for (int s = 0; s < n; ++s) block[s] = res_of_state[s] == R.top() ? 1 : 0;
  int num_blocks = 0;
  {
    std::map<int, int> renumber;
    for (int s = 0; s < n; ++s) {
      auto [it, fresh] = renumber.emplace(block[s], num_blocks);
      if (fresh) ++num_blocks;
      block[s] = it->second;
    }
  }
  Rbdd round;
  std::vector<int> root(n);
  while (true) {
    round.Clear();
    std::vector<int> memo(prog.num_nodes(), 0);
    std::vector<uint8_t> done(prog.num_nodes(), 0);
    std::function<int(int)> relabel = [&](int c) -> int {
      if (Progression::IsTerm(c)) return ~block[state_of_res[Progression::ResOf(c)]];
      if (done[c]) return memo[c];
      const auto& nd = prog.node(c);
      int lo = relabel(nd.lo), hi = relabel(nd.hi);
      int out = round.Make(nd.var, lo, hi);
      done[c] = 1;
      memo[c] = out;
      return out;
    };
    std::map<std::pair<int, int>, int> sig_block;
    std::vector<int> next(n);
    for (int s = 0; s < n; ++s) {
      root[s] = relabel(trans[s]);
      auto [it, fresh] =
          sig_block.emplace(std::make_pair(block[s], root[s]), static_cast<int>(sig_block.size()));
      next[s] = it->second;
    }
    int count = static_cast<int>(sig_block.size());
    bool stable = count == num_blocks;
    block = std::move(next);
    num_blocks = count;
    if (stable) break;
  }
  // (The last round relabelled with the final partition and numbering.)

  // 3. Blocks -> states: accepting, trap (qf unreachable), BFS numbering.
  std::vector<int> rep(num_blocks, -1);
  for (int s = 0; s < n; ++s)
    if (rep[block[s]] < 0) rep[block[s]] = s;
  int acc_block = -1;
  for (int b = 0; b < num_blocks; ++b)
    if (res_of_state[rep[b]] == R.top()) acc_block = b;

  // Paths of each block's diagram: disjoint cubes to successor blocks.
  std::vector<std::vector<std::pair<Cube, int>>> paths(num_blocks);
  for (int b = 0; b < num_blocks; ++b) round.Paths(root[rep[b]], &paths[b]);

  std::vector<uint8_t> reaches_acc(num_blocks, 0);
  if (acc_block >= 0) {
    reaches_acc[acc_block] = 1;
    for (bool changed = true; changed;) {
      changed = false;
      for (int b = 0; b < num_blocks; ++b) {
        if (reaches_acc[b]) continue;
        for (const auto& [cube, t] : paths[b])
          if (reaches_acc[t]) {
            reaches_acc[b] = 1;
            changed = true;
            break;
          }
      }
    }
  }
  int trap_block = -1;
  for (int b = 0; b < num_blocks; ++b)
    if (!reaches_acc[b]) trap_block = b;  // at most one in a minimal DFA

  // Paths grouped by target; targets in order of the smallest letter that
  // reaches them (the fixed edge order of the BFS numbering).
  struct Group {
    uint64_t min_letter;
    int target;
    size_t begin, end;  // range in paths[b] after sorting by target
  };
  std::vector<std::vector<Group>> groups(num_blocks);
  std::vector<std::pair<int, int>> group_of(num_blocks, {-1, -1});  // (stamp, group)
  for (int b = 0; b < num_blocks; ++b) {
    auto& ps = paths[b];
    // By letter value: a target's first path carries its smallest letter.
    std::sort(ps.begin(), ps.end(), [](const auto& x, const auto& y) {
      return x.first.value != y.first.value ? x.first.value < y.first.value : x.second < y.second;
    });
    std::vector<Group>& gs = groups[b];
    std::vector<size_t> count;
    for (const auto& [cube, t] : ps) {
      if (group_of[t].first != b) {
        group_of[t] = {b, static_cast<int>(gs.size())};
        gs.push_back(Group{cube.value, t, 0, 0});
        count.push_back(0);
      }
      ++count[group_of[t].second];
    }
    // Lay the paths out group after group (stable within a group).
    size_t at = 0;
    for (size_t g = 0; g < gs.size(); ++g) {
      gs[g].begin = gs[g].end = at;
      at += count[g];
    }
    std::vector<std::pair<Cube, int>> laid(ps.size());
    for (const auto& p : ps) laid[gs[group_of[p.second].second].end++] = p;
    ps = std::move(laid);
  }
  int init_block = block[0];
  std::vector<int> bfs;
  std::vector<uint8_t> visited(num_blocks, 0);
  bfs.push_back(init_block);
  visited[init_block] = 1;
  for (size_t k = 0; k < bfs.size(); ++k)
    for (const Group& g : groups[bfs[k]])
      if (!visited[g.target]) visited[g.target] = 1, bfs.push_back(g.target);
  std::vector<int> id_of(num_blocks, -1);
  int next_id = 0;
  for (int b : bfs)
    if ((b != acc_block && b != trap_block) || b == init_block) id_of[b] = next_id++;
  if (acc_block >= 0) id_of[acc_block] = next_id++;
  if (trap_block >= 0 && id_of[trap_block] < 0) id_of[trap_block] = next_id++;
  std::vector<int> block_of(next_id);
  for (int b = 0; b < num_blocks; ++b) block_of[id_of[b]] = b;

  a.final_ = acc_block >= 0 ? id_of[acc_block] : -1;
  a.trap_ = trap_block >= 0 ? id_of[trap_block] : -1;
  a.states_.resize(next_id);
  for (int q = 0; q < next_id; ++q) {
    AutomatonState& st = a.states_[q];
    int b = block_of[q];
    st.id = q;
    st.initial = b == init_block;
    st.accepting = b == acc_block;
    st.trap = b == trap_block;
    st.name = st.accepting ? "qf"
              : st.initial ? "q0"
              : st.trap    ? "trap"
                           : std::string(1, 'q').append(std::to_string(q));
  }

  // 4. Guards and reward guards.
  size_t num_edges = 0;
  for (int b = 0; b < num_blocks; ++b) num_edges += groups[b].size();
  a.edges_.reserve(num_edges);
  std::vector<Cube> cubes;
  Rbdd boolean;
  std::vector<std::pair<int, int>> reduce_memo;  // (stamp, value) per round node
  int reduce_stamp = 0;
  for (int q = 0; q < next_id; ++q) {
    int b = block_of[q];
    for (const Group& g : groups[b]) {
      AutomatonEdge& e = a.edges_.emplace_back();
      e.from = q;
      e.to = id_of[g.target];
      if (g.end - g.begin == 1) {  // one path: a single product, minimal as it is
        e.guard.assign(1, paths[b][g.begin].first);
        continue;
      }
      cubes.clear();
      for (size_t i = g.begin; i < g.end; ++i) cubes.push_back(paths[b][i].first);
      MinimizeResult m = MinimizeCubes(cubes);
      a.guards_minimal_ = a.guards_minimal_ && m.exact;
      e.guard = std::move(m.sop);
    }
    // D_q: the letters that leave q for a non-trap state, as a reduced
    // Boolean diagram so that its paths are few.
    boolean.Clear();
    if (reduce_memo.size() < round.size()) reduce_memo.resize(round.size(), {0, 0});
    ++reduce_stamp;
    std::function<int(int)> reduce = [&](int c) -> int {
      if (c < 0) return (~c == b || ~c == trap_block) ? ~0 : ~1;
      auto& [stamp, value] = reduce_memo[c];
      if (stamp == reduce_stamp) return value;
      const auto& nd = round.node(c);
      int out = boolean.Make(nd.var, reduce(nd.lo), reduce(nd.hi));
      reduce_memo[c] = {reduce_stamp, out};
      return out;
    };
    int droot = reduce(root[rep[b]]);
    std::vector<std::pair<Cube, int>> dpaths;
    boolean.Paths(droot, &dpaths);
    std::vector<Cube> on;
    for (const auto& [cube, t] : dpaths)
      if (t == 1) on.push_back(cube);
    MinimizeResult m = MinimizeCubes(on);
    a.guards_minimal_ = a.guards_minimal_ && m.exact;
    a.states_[q].reward_guard = std::move(m.sop);
  }

  // 5. Step diagrams with terminals = state ids.
  std::unordered_map<int, int> copied;
  std::function<int(int)> copy = [&](int c) -> int {
    if (c < 0) return ~id_of[~c];
    if (auto it = copied.find(c); it != copied.end()) return it->second;
    const auto& nd = round.node(c);
    int lo = copy(nd.lo), hi = copy(nd.hi);
    a.step_nodes_.push_back(StepNode{static_cast<uint8_t>(nd.var), lo, hi});
    int idx = static_cast<int>(a.step_nodes_.size()) - 1;
    copied.emplace(c, idx);
    return idx;
  };
  a.step_root_.resize(next_id);
  for (int q = 0; q < next_id; ++q) a.step_root_[q] = copy(root[rep[block_of[q]]]);
  return a;
}

int Automaton::Step(int q, uint64_t letter) const {
  int c = step_root_[q];
  while (c >= 0) {
    const StepNode& n = step_nodes_[c];
    c = (letter >> n.var & 1) ? n.hi : n.lo;
  }
  return ~c;
}

std::vector<int> Automaton::Run(std::span<const uint64_t> letters) const {
  std::vector<int> qs;
  qs.reserve(letters.size());
  int q = initial();
  for (uint64_t l : letters) qs.push_back(q = Step(q, l));
  return qs;
}

int Automaton::FirstAccept(std::span<const uint64_t> letters) const {
  int q = initial();
  for (size_t t = 0; t < letters.size(); ++t) {
    q = Step(q, letters[t]);
    if (q == final_) return static_cast<int>(t);
  }
  return -1;
}

Sop Automaton::Guard(int from, int to) const {
  for (const AutomatonEdge& e : edges_)
    if (e.from == from && e.to == to) return e.guard;
  return {};
}

}  // namespace agrl::fsa
