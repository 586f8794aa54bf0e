#include "fsa/formula.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <unordered_set>

#include "base/check.h"

namespace agrl::fsa {
namespace internal {

// One interned node; expressions and formulas share the table.
struct Node {
  uint8_t family = 0;  // 0: Expr, 1: Formula
  uint8_t kind = 0;
  uint8_t op = 0;
  bool state = true;  // formula: no temporal operator inside
  double number = 0;
  std::string name;
  std::vector<Formula> fchildren;  // kPredicate: [definition] when defined
  std::vector<Expr> echildren;     // kCompare: {lhs, rhs}
  uint32_t id = 0;
  size_t size = 1;
  size_t hash = 0;
};

namespace {

size_t Mix(size_t h, size_t v) { return h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)); }

uint64_t Bits(double d) {
  uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

struct NodeHash {
  size_t operator()(const Node* n) const { return n->hash; }
};
struct NodeEq {
  bool operator()(const Node* a, const Node* b) const {
    return a->family == b->family && a->kind == b->kind && a->op == b->op &&
           Bits(a->number) == Bits(b->number) && a->name == b->name &&
           a->fchildren == b->fchildren && a->echildren == b->echildren;
  }
};

class Table {
 public:
  const Node* Intern(Node&& probe) {
    size_t h = Mix(Mix(Mix(probe.family, probe.kind), probe.op), Bits(probe.number));
    h = Mix(h, std::hash<std::string>()(probe.name));
    for (Formula f : probe.fchildren) h = Mix(h, f.id());
    for (Expr e : probe.echildren) h = Mix(h, e.id() * 31 + 7);
    probe.hash = h;
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = set_.find(&probe); it != set_.end()) return *it;
    auto node = std::make_unique<Node>(std::move(probe));
    node->id = static_cast<uint32_t>(nodes_.size());
    const Node* raw = node.get();
    nodes_.push_back(std::move(node));
    set_.insert(raw);
    return raw;
  }

 private:
  std::mutex mu_;
  std::unordered_set<const Node*, NodeHash, NodeEq> set_;
  std::vector<std::unique_ptr<Node>> nodes_;
};

Table& TheTable() {
  static Table* table = new Table();  // never destroyed: handles outlive statics
  return *table;
}

}  // namespace
}  // namespace internal

using internal::Node;

// ---------------------------------------------------------------- Expr

namespace {

const Node* InternExpr(ExprKind kind, double number, std::string_view name,
                       std::vector<Expr> args) {
  Node n;
  n.family = 0;
  n.kind = static_cast<uint8_t>(kind);
  n.number = number;
  n.name = std::string(name);
  n.echildren = std::move(args);
  return internal::TheTable().Intern(std::move(n));
}

}  // namespace

Expr Expr::Number(double value) { return Expr(InternExpr(ExprKind::kNumber, value, {}, {})); }
Expr Expr::Feature(std::string_view name) {
  AGRL_CHECK(!name.empty(), "feature name must not be empty");
  return Expr(InternExpr(ExprKind::kFeature, 0, name, {}));
}
Expr Expr::Neg(Expr e) {
  AGRL_CHECK(!e.is_null(), "null operand");
  if (e.kind() == ExprKind::kNumber) return Number(-e.number());
  return Expr(InternExpr(ExprKind::kNeg, 0, {}, {e}));
}
Expr Expr::Binary(ExprKind kind, Expr lhs, Expr rhs) {
  AGRL_CHECK(kind == ExprKind::kAdd || kind == ExprKind::kSub || kind == ExprKind::kMul ||
                 kind == ExprKind::kDiv || kind == ExprKind::kMin || kind == ExprKind::kMax,
             "not a binary expression kind");
  AGRL_CHECK(!lhs.is_null() && !rhs.is_null(), "null operand");
  return Expr(InternExpr(kind, 0, {}, {lhs, rhs}));
}
Expr Expr::Unary(ExprKind kind, Expr e) {
  AGRL_CHECK(kind == ExprKind::kAbs || kind == ExprKind::kSqrt, "not a unary function kind");
  AGRL_CHECK(!e.is_null(), "null operand");
  return Expr(InternExpr(kind, 0, {}, {e}));
}
Expr Expr::Norm(std::vector<Expr> args) {
  AGRL_CHECK(!args.empty(), "norm needs at least one argument");
  return Expr(InternExpr(ExprKind::kNorm, 0, {}, std::move(args)));
}

ExprKind Expr::kind() const { return static_cast<ExprKind>(node_->kind); }
double Expr::number() const { return node_->number; }
const std::string& Expr::name() const { return node_->name; }
std::span<const Expr> Expr::args() const { return node_->echildren; }
uint32_t Expr::id() const { return node_->id; }

namespace {

std::string FormatNumber(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  AGRL_CHECK(ec == std::errc(), "number formatting failed");
  return std::string(buf, end);
}

// Expression precedence: 1 additive, 2 multiplicative, 3 unary minus, 4 primary.
int ExprLevel(Expr e) {
  switch (e.kind()) {
    case ExprKind::kAdd:
    case ExprKind::kSub:
      return 1;
    case ExprKind::kMul:
    case ExprKind::kDiv:
      return 2;
    case ExprKind::kNeg:
      return 3;
    case ExprKind::kNumber:
      return e.number() < 0 || std::signbit(e.number()) ? 3 : 4;
    default:
      return 4;
  }
}

void PrintExpr(Expr e, std::string* out) {
  auto operand = [&](Expr c, bool parens) {
    if (parens) *out += '(';
    PrintExpr(c, out);
    if (parens) *out += ')';
  };
  switch (e.kind()) {
    case ExprKind::kNumber:
      *out += FormatNumber(e.number());
      return;
    case ExprKind::kFeature:
      *out += e.name();
      return;
    case ExprKind::kNeg:
      *out += '-';
      operand(e.args()[0], ExprLevel(e.args()[0]) < 3);
      return;
    case ExprKind::kAdd:
    case ExprKind::kSub:
    case ExprKind::kMul:
    case ExprKind::kDiv: {
      int level = ExprLevel(e);
      const char* op = e.kind() == ExprKind::kAdd   ? " + "
                       : e.kind() == ExprKind::kSub ? " - "
                       : e.kind() == ExprKind::kMul ? " * "
                                                    : " / ";
      // Left-associative: the right operand needs parentheses at equal level.
      operand(e.args()[0], ExprLevel(e.args()[0]) < level);
      *out += op;
      operand(e.args()[1], ExprLevel(e.args()[1]) <= level);
      return;
    }
    case ExprKind::kAbs:
    case ExprKind::kSqrt:
    case ExprKind::kMin:
    case ExprKind::kMax:
    case ExprKind::kNorm: {
      *out += e.kind() == ExprKind::kAbs    ? "abs("
              : e.kind() == ExprKind::kSqrt ? "sqrt("
              : e.kind() == ExprKind::kMin  ? "min("
              : e.kind() == ExprKind::kMax  ? "max("
                                            : "norm(";
      bool first = true;
      for (Expr a : e.args()) {
        if (!first) *out += ", ";
        first = false;
        PrintExpr(a, out);
      }
      *out += ')';
      return;
    }
  }
}

}  // namespace

std::string Expr::ToString() const {
  std::string s;
  PrintExpr(*this, &s);
  return s;
}

void Expr::CollectFeatures(std::vector<std::string>* names) const {
  if (kind() == ExprKind::kFeature) {
    for (const auto& n : *names)
      if (n == name()) return;
    names->push_back(name());
    return;
  }
  for (Expr a : args()) a.CollectFeatures(names);
}

// ---------------------------------------------------------------- Formula

std::string_view CompareOpText(CompareOp op) {
  switch (op) {
    case CompareOp::kLt:
      return "<";
    case CompareOp::kLe:
      return "<=";
    case CompareOp::kGt:
      return ">";
    case CompareOp::kGe:
      return ">=";
  }
  return "?";
}

namespace {

const Node* InternFormula(Kind kind, std::vector<Formula> children, std::string_view name = {},
                          std::vector<Expr> exprs = {}, uint8_t op = 0) {
  Node n;
  n.family = 1;
  n.kind = static_cast<uint8_t>(kind);
  n.op = op;
  n.name = std::string(name);
  n.fchildren = std::move(children);
  n.echildren = std::move(exprs);
  bool temporal = kind == Kind::kNext || kind == Kind::kEventually || kind == Kind::kUntil ||
                  kind == Kind::kThen;
  n.state = !temporal;
  n.size = 1;
  if (kind != Kind::kPredicate) {
    for (Formula c : n.fchildren) {
      n.state = n.state && c.is_state_formula();
      n.size += c.size();
    }
  }
  return internal::TheTable().Intern(std::move(n));
}

void CheckOperand(Formula f) { AGRL_CHECK(!f.is_null(), "null formula operand"); }

}  // namespace

Formula Formula::True() { return Formula(InternFormula(Kind::kTrue, {})); }
Formula Formula::False() { return Formula(InternFormula(Kind::kFalse, {})); }
Formula Formula::Predicate(std::string_view name) { return Predicate(name, Formula()); }
Formula Formula::Predicate(std::string_view name, Formula definition) {
  AGRL_CHECK(!name.empty(), "predicate name must not be empty");
  if (!definition.is_null()) {
    AGRL_CHECK(definition.is_state_formula(), "a predicate's definition must be a state formula");
    return Formula(InternFormula(Kind::kPredicate, {definition}, name));
  }
  return Formula(InternFormula(Kind::kPredicate, {}, name));
}
Formula Formula::Compare(Expr lhs, CompareOp op, Expr rhs) {
  AGRL_CHECK(!lhs.is_null() && !rhs.is_null(), "null comparison operand");
  return Formula(InternFormula(Kind::kCompare, {}, {}, {lhs, rhs}, static_cast<uint8_t>(op)));
}
Formula Formula::Not(Formula p) {
  CheckOperand(p);
  return Formula(InternFormula(Kind::kNot, {p}));
}

Formula Formula::And(std::vector<Formula> ops) {
  AGRL_CHECK(!ops.empty(), "And needs at least one operand");
  std::vector<Formula> flat;
  for (Formula f : ops) {
    CheckOperand(f);
    if (f.kind() == Kind::kAnd) {
      for (Formula c : f.children()) flat.push_back(c);
    } else {
      flat.push_back(f);
    }
  }
  if (flat.size() == 1) return flat[0];
  return Formula(InternFormula(Kind::kAnd, std::move(flat)));
}
Formula Formula::Or(std::vector<Formula> ops) {
  AGRL_CHECK(!ops.empty(), "Or needs at least one operand");
  std::vector<Formula> flat;
  for (Formula f : ops) {
    CheckOperand(f);
    if (f.kind() == Kind::kOr) {
      for (Formula c : f.children()) flat.push_back(c);
    } else {
      flat.push_back(f);
    }
  }
  if (flat.size() == 1) return flat[0];
  return Formula(InternFormula(Kind::kOr, std::move(flat)));
}
Formula Formula::Implies(Formula p, Formula q) {
  CheckOperand(p);
  CheckOperand(q);
  return Formula(InternFormula(Kind::kImplies, {p, q}));
}
Formula Formula::Next(Formula p) {
  CheckOperand(p);
  return Formula(InternFormula(Kind::kNext, {p}));
}
Formula Formula::Eventually(Formula p) {
  CheckOperand(p);
  return Formula(InternFormula(Kind::kEventually, {p}));
}
Formula Formula::Until(Formula p, Formula q) {
  CheckOperand(p);
  CheckOperand(q);
  return Formula(InternFormula(Kind::kUntil, {p, q}));
}
Formula Formula::Then(Formula p, Formula q) {
  CheckOperand(p);
  CheckOperand(q);
  return Formula(InternFormula(Kind::kThen, {p, q}));
}

Kind Formula::kind() const { return static_cast<Kind>(node_->kind); }
std::span<const Formula> Formula::children() const {
  if (kind() == Kind::kPredicate) return {};
  return node_->fchildren;
}
const std::string& Formula::name() const { return node_->name; }
Formula Formula::definition() const {
  return node_->fchildren.empty() ? Formula() : node_->fchildren[0];
}
CompareOp Formula::op() const { return static_cast<CompareOp>(node_->op); }
Expr Formula::lhs() const { return node_->echildren[0]; }
Expr Formula::rhs() const { return node_->echildren[1]; }
uint32_t Formula::id() const { return node_->id; }
size_t Formula::size() const { return node_->size; }
bool Formula::is_state_formula() const { return node_->state; }

std::vector<Formula> Formula::Atoms() const {
  std::vector<Formula> atoms;
  std::unordered_set<Formula> seen;
  std::function<void(Formula)> walk = [&](Formula f) {
    if (f.is_atom()) {
      if (seen.insert(f).second) atoms.push_back(f);
      return;
    }
    for (Formula c : f.children()) walk(c);
  };
  walk(*this);
  return atoms;
}

namespace {

// Formula precedence: 1 ->, 2 |, 3 &, 4 U/T, 5 unary, 6 primary.
int Level(Formula f) {
  switch (f.kind()) {
    case Kind::kImplies:
      return 1;
    case Kind::kOr:
      return 2;
    case Kind::kAnd:
      return 3;
    case Kind::kUntil:
    case Kind::kThen:
      return 4;
    case Kind::kNot:
    case Kind::kNext:
    case Kind::kEventually:
      return 5;
    default:
      return 6;
  }
}

bool IsReservedWord(const std::string& s) {
  return s == "F" || s == "X" || s == "U" || s == "T" || s == "G" || s == "R" || s == "W" ||
         s == "M" || s == "true" || s == "false";
}

bool ExprUsesReserved(Expr e) {
  if (e.kind() == ExprKind::kFeature) return IsReservedWord(e.name());
  for (Expr a : e.args())
    if (ExprUsesReserved(a)) return true;
  return false;
}

void Print(Formula f, std::string* out) {
  auto operand = [&](Formula c, bool parens) {
    if (parens) *out += '(';
    Print(c, out);
    if (parens) *out += ')';
  };
  switch (f.kind()) {
    case Kind::kTrue:
      *out += "true";
      return;
    case Kind::kFalse:
      *out += "false";
      return;
    case Kind::kPredicate:
      if (IsReservedWord(f.name())) {
        *out += '"' + f.name() + '"';
      } else {
        *out += f.name();
      }
      return;
    case Kind::kCompare: {
      // Quoted (Spot style) only when a feature name would read as an operator.
      bool quote = ExprUsesReserved(f.lhs()) || ExprUsesReserved(f.rhs());
      if (quote) *out += '"';
      *out += f.lhs().ToString();
      *out += ' ';
      *out += CompareOpText(f.op());
      *out += ' ';
      *out += f.rhs().ToString();
      if (quote) *out += '"';
      return;
    }
    case Kind::kNot:
      // !(x > 1) reads better than !x > 1, though both parse the same.
      *out += '!';
      operand(f.child(0), Level(f.child(0)) < 5 || f.child(0).kind() == Kind::kCompare);
      return;
    case Kind::kNext:
    case Kind::kEventually:
      *out += f.kind() == Kind::kNext ? "X " : "F ";
      operand(f.child(0), Level(f.child(0)) < 5);
      return;
    case Kind::kAnd:
    case Kind::kOr: {
      int level = Level(f);
      bool first = true;
      for (Formula c : f.children()) {
        if (!first) *out += level == 3 ? " & " : " | ";
        first = false;
        operand(c, Level(c) <= level);
      }
      return;
    }
    case Kind::kImplies:
      // Right-associative.
      operand(f.child(0), Level(f.child(0)) <= 1);
      *out += " -> ";
      operand(f.child(1), Level(f.child(1)) < 1);
      return;
    case Kind::kUntil:
    case Kind::kThen:
      // Right-associative.
      operand(f.child(0), Level(f.child(0)) <= 4);
      *out += f.kind() == Kind::kUntil ? " U " : " T ";
      operand(f.child(1), Level(f.child(1)) < 4);
      return;
  }
}

}  // namespace

std::string Formula::ToString() const {
  std::string s;
  Print(*this, &s);
  return s;
}

}  // namespace agrl::fsa
