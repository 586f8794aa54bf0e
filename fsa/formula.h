#pragma once
// Task formulas (scTLTL) and the feature expressions inside their comparisons:
// immutable, hash-consed value handles in the style of Spot's `formula`.
//
// Two handles are equal exactly when they denote the same syntax tree (after
// flattening of nested & and |), so equality and hashing are pointer-cheap.
// Nodes live for the life of the process.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace agrl::fsa {

namespace internal {
struct Node;
}  // namespace internal

/// Kinds of arithmetic expression over the features of one state.
enum class ExprKind : uint8_t {
  kNumber,   ///< a constant
  kFeature,  ///< the value of a named feature at the state
  kNeg,      ///< -e
  kAdd,      ///< e1 + e2
  kSub,      ///< e1 - e2
  kMul,      ///< e1 * e2
  kDiv,      ///< e1 / e2
  kAbs,      ///< abs(e)
  kSqrt,     ///< sqrt(e)
  kMin,      ///< min(e1, e2)
  kMax,      ///< max(e1, e2)
  kNorm,     ///< norm(e1, ..., ek) = sqrt(e1^2 + ... + ek^2)
};

/// An arithmetic expression over named features (hash-consed).
class Expr {
 public:
  Expr() = default;  ///< a null handle; only valid to test with is_null()

  static Expr Number(double value);
  static Expr Feature(std::string_view name);
  /// Unary minus; folds constants, so Neg(Number(1)) == Number(-1).
  static Expr Neg(Expr e);
  /// kAdd, kSub, kMul, kDiv, kMin or kMax.
  static Expr Binary(ExprKind kind, Expr lhs, Expr rhs);
  /// kAbs or kSqrt.
  static Expr Unary(ExprKind kind, Expr e);
  /// kNorm with one or more arguments.
  static Expr Norm(std::vector<Expr> args);

  bool is_null() const { return node_ == nullptr; }
  ExprKind kind() const;
  double number() const;               ///< kNumber only
  const std::string& name() const;     ///< kFeature only
  std::span<const Expr> args() const;  ///< operands, left to right
  uint32_t id() const;                 ///< unique per distinct expression

  /// Text that re-parses to this expression (shortest round-trip numbers).
  std::string ToString() const;
  /// Appends the names of the features used, in first-use order, no repeats.
  void CollectFeatures(std::vector<std::string>* names) const;

  friend bool operator==(Expr a, Expr b) { return a.node_ == b.node_; }
  friend bool operator!=(Expr a, Expr b) { return a.node_ != b.node_; }

 private:
  friend class Formula;
  explicit Expr(const internal::Node* n) : node_(n) {}
  const internal::Node* node_ = nullptr;
};

/// Kinds of formula node.
enum class Kind : uint8_t {
  kTrue,
  kFalse,
  kPredicate,   ///< a named predicate; definition() is its state formula, or null for a free atom
  kCompare,     ///< lhs op rhs over features (an inline predicate)
  kNot,         ///< !p
  kAnd,         ///< p1 & ... & pk (k >= 2, no nested kAnd)
  kOr,          ///< p1 | ... | pk (k >= 2, no nested kOr)
  kImplies,     ///< p -> q
  kNext,        ///< X p (strong)
  kEventually,  ///< F p
  kUntil,       ///< p U q
  kThen,        ///< p T q
};

/// Comparison operators of kCompare.
enum class CompareOp : uint8_t { kLt, kLe, kGt, kGe };

/// "<", "<=", ">", ">=".
std::string_view CompareOpText(CompareOp op);

/// An scTLTL formula (hash-consed). See docs/task_language.md.
class Formula {
 public:
  Formula() = default;  ///< a null handle; only valid to test with is_null()

  static Formula True();
  static Formula False();
  /// A named predicate. `definition` is a state formula (no temporal
  /// operator) giving its meaning, or null for a free proposition that can
  /// be used in automata but not evaluated on a trace.
  static Formula Predicate(std::string_view name, Formula definition);
  static Formula Predicate(std::string_view name);
  static Formula Compare(Expr lhs, CompareOp op, Expr rhs);
  static Formula Not(Formula p);
  /// n-ary; flattens nested conjunctions; one operand returns it unchanged.
  static Formula And(std::vector<Formula> ops);
  static Formula Or(std::vector<Formula> ops);
  static Formula Implies(Formula p, Formula q);
  static Formula Next(Formula p);
  static Formula Eventually(Formula p);
  static Formula Until(Formula p, Formula q);
  static Formula Then(Formula p, Formula q);

  bool is_null() const { return node_ == nullptr; }
  Kind kind() const;
  /// Operands in order (empty for leaves; for kPredicate, none: see definition()).
  std::span<const Formula> children() const;
  Formula child(size_t i) const { return children()[i]; }
  const std::string& name() const;  ///< kPredicate only
  Formula definition() const;       ///< kPredicate only; may be null
  CompareOp op() const;             ///< kCompare only
  Expr lhs() const;                 ///< kCompare only
  Expr rhs() const;                 ///< kCompare only
  uint32_t id() const;              ///< unique per distinct formula
  size_t size() const;              ///< number of nodes in the tree (|phi|)

  /// True when no temporal operator (X, F, U, T) occurs in the formula.
  bool is_state_formula() const;
  /// True for kPredicate and kCompare: the atoms of the automaton alphabet.
  bool is_atom() const { return kind() == Kind::kPredicate || kind() == Kind::kCompare; }

  /// The atoms (predicates and inline comparisons) in order of first
  /// appearance, left to right; the automaton's alphabet is 2^Atoms().
  std::vector<Formula> Atoms() const;

  /// Text in the input syntax that re-parses (with the same predicate
  /// definitions) to this very formula; minimal parentheses.
  std::string ToString() const;

  friend bool operator==(Formula a, Formula b) { return a.node_ == b.node_; }
  friend bool operator!=(Formula a, Formula b) { return a.node_ != b.node_; }
  friend bool operator<(Formula a, Formula b) { return a.id() < b.id(); }

 private:
  explicit Formula(const internal::Node* n) : node_(n) {}
  const internal::Node* node_ = nullptr;
};

}  // namespace agrl::fsa

template <>
struct std::hash<agrl::fsa::Formula> {
  size_t operator()(agrl::fsa::Formula f) const noexcept { return f.id(); }
};
template <>
struct std::hash<agrl::fsa::Expr> {
  size_t operator()(agrl::fsa::Expr e) const noexcept { return e.id(); }
};
