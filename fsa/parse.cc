#include "fsa/parse.h"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <optional>

#include "base/check.h"

namespace agrl::fsa {
namespace {

// The deepest nesting a formula may have, counted as its author sees it: each
// '(' and each operator applied to a nested operand is one level.
constexpr int kMaxNesting = 100;

enum class Tok {
  kEnd,
  kName,
  kNumber,
  kQuoted,
  kLParen,
  kRParen,
  kComma,
  kNot,
  kAnd,
  kOr,
  kImplies,
  kLt,
  kLe,
  kGt,
  kGe,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kF,
  kX,
  kU,
  kT,
  kG,
  kR,
  kW,
  kM,
  kTrue,
  kFalse,
  kInvalid,
};

struct Token {
  Tok kind = Tok::kEnd;
  std::string_view text;  // source bytes (for kQuoted: the content, without quotes)
  SourceLocation loc;
  double number = 0;
  std::string problem;  // kInvalid: what is wrong
};

bool IsNameStart(unsigned char c) { return std::isalpha(c) || c == '_'; }
bool IsNameChar(unsigned char c) { return std::isalnum(c) || c == '_'; }

// Decodes one UTF-8 code point; returns its byte length, or 0 when invalid.
size_t Utf8Length(std::string_view s, size_t i, char32_t* cp) {
  auto b = static_cast<unsigned char>(s[i]);
  size_t n = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  char32_t v = n == 1 ? b : n == 2 ? (b & 0x1f) : n == 3 ? (b & 0x0f) : (b & 0x07);
  for (size_t k = 1; k < n; ++k) {
    auto c = static_cast<unsigned char>(s[i + k]);
    if ((c >> 6) != 2) return 0;
    v = (v << 6) | (c & 0x3f);
  }
  *cp = v;
  return n;
}

class Lexer {
 public:
  // Lexes text[begin, end); `quoted` lexes the inside of "..." where the
  // reserved letters are plain feature names.
  Lexer(std::string_view text, size_t begin, size_t end, int line, int column, bool quoted)
      : text_(text), pos_(begin), end_(end), line_(line), column_(column), quoted_(quoted) {}

  Token Next() {
    SkipSpace();
    Token t;
    t.loc = {line_, column_, pos_, 0};
    if (pos_ >= end_) {
      t.kind = Tok::kEnd;
      t.loc.length = 1;
      return t;
    }
    size_t start = pos_;
    auto c = static_cast<unsigned char>(text_[pos_]);
    auto two = [&](char a, char b) {
      return pos_ + 1 < end_ && text_[pos_] == a && text_[pos_ + 1] == b;
    };
    if (IsNameStart(c)) {
      while (pos_ < end_ && IsNameChar(static_cast<unsigned char>(text_[pos_]))) Advance(1);
      t.text = text_.substr(start, pos_ - start);
      t.kind = Keyword(t.text);
    } else if (std::isdigit(c) || (c == '.' && pos_ + 1 < end_ &&
                                   std::isdigit(static_cast<unsigned char>(text_[pos_ + 1])))) {
      LexNumber(&t);
    } else if (c == '"') {
      LexQuoted(&t);
    } else if (two('-', '>') || two('=', '>')) {
      Advance(2), t.kind = Tok::kImplies;
    } else if (two('&', '&')) {
      Advance(2), t.kind = Tok::kAnd;
    } else if (two('|', '|')) {
      Advance(2), t.kind = Tok::kOr;
    } else if (two('<', '=')) {
      Advance(2), t.kind = Tok::kLe;
    } else if (two('>', '=')) {
      Advance(2), t.kind = Tok::kGe;
    } else if (c < 0x80) {
      Advance(1);
      switch (c) {
        case '(':
          t.kind = Tok::kLParen;
          break;
        case ')':
          t.kind = Tok::kRParen;
          break;
        case ',':
          t.kind = Tok::kComma;
          break;
        case '!':
          t.kind = Tok::kNot;
          break;
        case '&':
          t.kind = Tok::kAnd;
          break;
        case '|':
          t.kind = Tok::kOr;
          break;
        case '<':
          t.kind = Tok::kLt;
          break;
        case '>':
          t.kind = Tok::kGt;
          break;
        case '+':
          t.kind = Tok::kPlus;
          break;
        case '-':
          t.kind = Tok::kMinus;
          break;
        case '*':
          t.kind = Tok::kStar;
          break;
        case '/':
          t.kind = Tok::kSlash;
          break;
        case '=':
          t.kind = Tok::kInvalid;
          t.problem = "'=' is not an operator; use '<=' or '>=' (comparisons are <, <=, >, >=)";
          break;
        default:
          t.kind = Tok::kInvalid;
          t.problem = std::string("unexpected character '") + static_cast<char>(c) + "'";
      }
    } else {
      char32_t cp = 0;
      size_t n = Utf8Length(text_, pos_, &cp);
      if (n == 0) {
        Advance(1);
        t.kind = Tok::kInvalid;
        t.problem = "invalid UTF-8 byte";
      } else {
        Advance(n);
        switch (cp) {
          case U'\u00AC':
            t.kind = Tok::kNot;
            break;  // ¬
          case U'\u2227':
            t.kind = Tok::kAnd;
            break;  // ∧
          case U'\u2228':
            t.kind = Tok::kOr;
            break;  // ∨
          case U'\u2192':
            t.kind = Tok::kImplies;
            break;  // →
          case U'\u21D2':
            t.kind = Tok::kImplies;
            break;  // ⇒
          case U'\u25C7':
            t.kind = Tok::kF;
            break;  // ◇
          case U'\u25CA':
            t.kind = Tok::kF;
            break;  // ◊
          case U'\u2662':
            t.kind = Tok::kF;
            break;  // ♢
          case U'\u25CB':
            t.kind = Tok::kX;
            break;  // ○
          case U'\u25EF':
            t.kind = Tok::kX;
            break;  // ◯
          case U'\u25A1':
            t.kind = Tok::kG;
            break;  // □
          case U'\u2264':
            t.kind = Tok::kLe;
            break;  // ≤
          case U'\u2265':
            t.kind = Tok::kGe;
            break;  // ≥
          default:
            t.kind = Tok::kInvalid;
            t.problem = "unexpected character '" + std::string(text_.substr(start, n)) + "'";
        }
      }
    }
    if (t.kind != Tok::kQuoted) t.text = text_.substr(start, pos_ - start);
    t.loc.length = pos_ - start;
    return t;
  }

  size_t pos() const { return pos_; }

 private:
  void Advance(size_t bytes) {
    for (size_t k = 0; k < bytes && pos_ < end_; ++k) {
      auto c = static_cast<unsigned char>(text_[pos_]);
      ++pos_;
      if (c == '\n') {
        ++line_;
        column_ = 1;
      } else if ((c & 0xc0) != 0x80) {
        ++column_;  // count code points, not continuation bytes
      }
    }
  }

  void SkipSpace() {
    while (pos_ < end_ && std::isspace(static_cast<unsigned char>(text_[pos_]))) Advance(1);
  }

  Tok Keyword(std::string_view w) const {
    if (w == "true") return Tok::kTrue;
    if (w == "false") return Tok::kFalse;
    if (quoted_ || w.size() != 1) return Tok::kName;
    switch (w[0]) {
      case 'F':
        return Tok::kF;
      case 'X':
        return Tok::kX;
      case 'U':
        return Tok::kU;
      case 'T':
        return Tok::kT;
      case 'G':
        return Tok::kG;
      case 'R':
        return Tok::kR;
      case 'W':
        return Tok::kW;
      case 'M':
        return Tok::kM;
      default:
        return Tok::kName;
    }
  }

  void LexNumber(Token* t) {
    size_t start = pos_;
    auto digit = [&] {
      return pos_ < end_ && std::isdigit(static_cast<unsigned char>(text_[pos_]));
    };
    while (digit()) Advance(1);
    if (pos_ < end_ && text_[pos_] == '.') {
      Advance(1);
      while (digit()) Advance(1);
    }
    if (pos_ < end_ && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      size_t save = pos_;
      int save_col = column_;
      Advance(1);
      if (pos_ < end_ && (text_[pos_] == '+' || text_[pos_] == '-')) Advance(1);
      if (!digit()) {
        pos_ = save;  // "2e" followed by a name: leave the 'e' alone
        column_ = save_col;
      }
      while (digit()) Advance(1);
    }
    // A number glued to more digits, dots or letters ("1.2.3", "3x") is malformed.
    if (pos_ < end_ &&
        (text_[pos_] == '.' || IsNameChar(static_cast<unsigned char>(text_[pos_])))) {
      while (pos_ < end_ &&
             (text_[pos_] == '.' || IsNameChar(static_cast<unsigned char>(text_[pos_]))))
        Advance(1);
      t->kind = Tok::kInvalid;
      t->problem = "malformed number '" + std::string(text_.substr(start, pos_ - start)) + "'";
      return;
    }
    std::string_view s = text_.substr(start, pos_ - start);
    double v = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size()) {
      t->kind = Tok::kInvalid;
      t->problem = "number '" + std::string(s) + "' is out of range";
      return;
    }
    t->kind = Tok::kNumber;
    t->number = v;
  }

  void LexQuoted(Token* t) {
    Advance(1);
    size_t content = pos_;
    while (pos_ < end_ && text_[pos_] != '"') Advance(1);
    if (pos_ >= end_) {
      t->kind = Tok::kInvalid;
      t->problem = "unterminated quoted predicate: expected a closing '\"'";
      pos_ = end_;
      return;
    }
    t->kind = Tok::kQuoted;
    t->text = text_.substr(content, pos_ - content);
    Advance(1);
  }

  std::string_view text_;
  size_t pos_, end_;
  int line_, column_;
  bool quoted_;
};

std::string Describe(const Token& t) {
  switch (t.kind) {
    case Tok::kEnd:
      return "end of input";
    case Tok::kQuoted:
      return "\"" + std::string(t.text) + "\"";
    default:
      return "'" + std::string(t.text) + "'";
  }
}

bool IsCompareOp(Tok k) { return k == Tok::kLt || k == Tok::kLe || k == Tok::kGt || k == Tok::kGe; }
bool IsArithOp(Tok k) {
  return k == Tok::kPlus || k == Tok::kMinus || k == Tok::kStar || k == Tok::kSlash;
}
bool IsFunction(std::string_view n) {
  return n == "abs" || n == "sqrt" || n == "min" || n == "max" || n == "norm";
}

struct SyntaxError {
  Diagnostic diagnostic;
};

class Parser {
 public:
  Parser(std::string_view text, const ParseOptions& options, ParseResult* result)
      : text_(text), options_(options), result_(result), lex_(text, 0, text.size(), 1, 1, false) {
    tok_ = lex_.Next();
  }

  Formula ParseAll() {
    if (tok_.kind == Tok::kInvalid) Fail(tok_.loc, tok_.problem);
    Formula f = ParseImplies();
    if (tok_.kind == Tok::kRParen) Fail(tok_.loc, "unexpected ')' with no matching '('");
    if (tok_.kind != Tok::kEnd)
      Fail(tok_.loc, "expected an operator (&, |, ->, U, T) or the end of the formula, found " +
                         Describe(tok_));
    return f;
  }

 private:
  [[noreturn]] void Fail(SourceLocation loc, std::string message) {
    throw SyntaxError{Diagnostic{loc, std::move(message), nullptr}};
  }
  void Error(SourceLocation loc, std::string message) {
    result_->errors.push_back(Diagnostic{loc, std::move(message), nullptr});
  }

  void Advance() {
    tok_ = lex_.Next();
    if (tok_.kind == Tok::kInvalid) Fail(tok_.loc, tok_.problem);
  }
  Token Peek() const {
    Lexer copy = lex_;
    return copy.Next();
  }

  // One level of the formula's nesting; all recursion of the parser passes
  // through one, so the limit also bounds the parser's stack.
  struct DepthGuard {
    DepthGuard(Parser* p, SourceLocation at) : p_(p) {
      if (++p_->depth_ <= kMaxNesting) return;
      --p_->depth_;  // a throwing constructor runs no destructor
      p_->Fail(at, "formula nested too deeply: more than " + std::to_string(kMaxNesting) +
                       " levels of parentheses and operators");
    }
    ~DepthGuard() { --p_->depth_; }
    Parser* p_;
  };

  Formula Operand(const Token& after, bool is_formula = true) {
    if (tok_.kind == Tok::kEnd || tok_.kind == Tok::kRParen || tok_.kind == Tok::kAnd ||
        tok_.kind == Tok::kOr || tok_.kind == Tok::kImplies || tok_.kind == Tok::kU ||
        tok_.kind == Tok::kT || tok_.kind == Tok::kComma) {
      Fail(tok_.loc, std::string("expected ") + (is_formula ? "a formula" : "an expression") +
                         " after " + Describe(after) + ", found " + Describe(tok_));
    }
    return Formula();
  }

  Formula ParseImplies() {
    Formula lhs = ParseOr();
    if (tok_.kind != Tok::kImplies) return lhs;
    Token op = tok_;
    Advance();
    Operand(op);
    std::optional<DepthGuard> guard;
    if (tok_.kind != Tok::kLParen) guard.emplace(this, op.loc);
    Formula rhs = ParseImplies();
    if (options_.require_cosafe && !lhs.is_state_formula()) {
      Error(op.loc,
            "the left side of '->' has a temporal operator: p -> q means !p | q, and '!' over a "
            "temporal operator is outside the co-safe fragment");
    }
    return Formula::Implies(lhs, rhs);
  }

  Formula ParseOr() {
    std::vector<Formula> ops{ParseAnd()};
    while (tok_.kind == Tok::kOr) {
      Token op = tok_;
      Advance();
      Operand(op);
      ops.push_back(ParseAnd());
    }
    return ops.size() == 1 ? ops[0] : Formula::Or(std::move(ops));
  }

  Formula ParseAnd() {
    std::vector<Formula> ops{ParseBinary()};
    while (tok_.kind == Tok::kAnd) {
      Token op = tok_;
      Advance();
      Operand(op);
      ops.push_back(ParseBinary());
    }
    return ops.size() == 1 ? ops[0] : Formula::And(std::move(ops));
  }

  Formula ParseBinary() {
    Formula lhs = ParseUnary();
    Tok k = tok_.kind;
    if (k != Tok::kU && k != Tok::kT && k != Tok::kR && k != Tok::kW && k != Tok::kM) return lhs;
    Token op = tok_;
    Advance();
    Operand(op);
    // A chain a U b U c nests to the right; a parenthesised right side
    // counts as its parenthesis.
    std::optional<DepthGuard> guard;
    if (tok_.kind != Tok::kLParen) guard.emplace(this, op.loc);
    Formula rhs = ParseBinary();
    CheckTemporal(op);
    if (k == Tok::kR)
      Error(op.loc,
            "'R' (release) is outside the co-safe fragment: a R b can hold by b holding forever, "
            "which no finite trajectory proves");
    if (k == Tok::kW)
      Error(op.loc,
            "'W' (weak until) is outside the co-safe fragment: a W b can hold by a holding "
            "forever, which no finite trajectory proves; use 'U'");
    if (k == Tok::kM)
      Error(op.loc,
            "'M' (strong release) is not in the task language: write b U (a & b) for a M b");
    return k == Tok::kT ? Formula::Then(lhs, rhs) : Formula::Until(lhs, rhs);
  }

  // Predicate bodies are state formulas: a temporal operator is an error there.
  void CheckTemporal(const Token& op) {
    if (options_.state_formula_only)
      Error(op.loc, "temporal operator " + Describe(op) +
                        " in a state formula: a predicate is made of comparisons joined by !, "
                        "&, |, ->");
  }

  Formula ParseUnary() {
    Token op = tok_;
    switch (tok_.kind) {
      case Tok::kNot: {
        Advance();
        Operand(op);
        DepthGuard guard(this, op.loc);
        Formula p = ParseUnary();
        if (options_.require_cosafe && !p.is_state_formula()) {
          Error(op.loc, "'!' over a temporal operator is outside the co-safe fragment: " +
                            NegationExample(p) + ", which no finite prefix can prove");
        }
        return Formula::Not(p);
      }
      case Tok::kF:
      case Tok::kX:
      case Tok::kG: {
        Advance();
        Operand(op);
        DepthGuard guard(this, op.loc);
        Formula p = ParseUnary();
        CheckTemporal(op);
        if (op.kind == Tok::kG) {
          Error(op.loc,
                "'G' (always) is outside the co-safe fragment: no finite trajectory can prove "
                "that something holds forever");
          return Formula::Eventually(p);
        }
        return op.kind == Tok::kF ? Formula::Eventually(p) : Formula::Next(p);
      }
      default:
        return ParsePrimary();
    }
  }

  static std::string NegationExample(Formula p) {
    switch (p.kind()) {
      case Kind::kEventually:
        return "!F p means \"never p\"";
      case Kind::kUntil:
        return "!(p U q) can hold by waiting forever";
      case Kind::kNext:
        return "!X p holds at the last state, so it is not closed under extension";
      default:
        return "a negated temporal property can require something forever";
    }
  }

  Formula ParsePrimary() {
    switch (tok_.kind) {
      case Tok::kTrue:
        Advance();
        return Formula::True();
      case Tok::kFalse:
        Advance();
        return Formula::False();
      case Tok::kLParen:
        return ParseParen();
      case Tok::kQuoted:
        return ParseQuoted();
      case Tok::kNumber:
      case Tok::kMinus:
        return ParseComparison(&lex_, &tok_, false);
      case Tok::kName: {
        Token next = Peek();
        if (IsCompareOp(next.kind) || IsArithOp(next.kind) ||
            (IsFunction(tok_.text) && next.kind == Tok::kLParen))
          return ParseComparison(&lex_, &tok_, false);
        Token name = tok_;
        Advance();
        return NamedPredicate(name.text, name.loc);
      }
      case Tok::kEnd:
        Fail(tok_.loc, "expected a formula, found end of input");
      default:
        Fail(tok_.loc, "expected a formula, found " + Describe(tok_));
    }
  }

  Formula ParseParen() {
    // "(" starts either a parenthesised formula or the left side of a
    // comparison, e.g. "(x + y) / 2 < 1": try the expression first.
    {
      Lexer save_lex = lex_;
      Token save_tok = tok_;
      size_t save_features = result_->features.size();
      bool is_comparison = false;
      try {
        Lexer l = lex_;
        Token t = tok_;
        ParseExpr(&l, &t, false);
        is_comparison = IsCompareOp(t.kind);
      } catch (const SyntaxError&) {
        is_comparison = false;
      }
      lex_ = save_lex;
      tok_ = save_tok;
      result_->features.resize(save_features);
      if (is_comparison) return ParseComparison(&lex_, &tok_, false);
    }
    Token open = tok_;
    DepthGuard guard(this, open.loc);
    Advance();
    Operand(open);
    Formula f = ParseImplies();
    if (tok_.kind != Tok::kRParen)
      Fail(tok_.loc, "expected ')' to close the '(' at " + std::to_string(open.loc.line) + ":" +
                         std::to_string(open.loc.column) + ", found " + Describe(tok_));
    Advance();
    return f;
  }

  Formula ParseQuoted() {
    Token q = tok_;
    // The content starts one column after the opening quote.
    size_t begin = q.loc.offset + 1;
    size_t end = begin + q.text.size();
    Lexer inner(text_, begin, end, q.loc.line, q.loc.column + 1, true);
    Token t = inner.Next();
    if (t.kind == Tok::kInvalid) Fail(t.loc, t.problem);
    if (t.kind == Tok::kEnd)
      Fail(q.loc, "empty quoted predicate: expected a comparison inside the quotes");
    Formula f;
    Lexer probe = inner;
    Token after = probe.Next();
    if (t.kind == Tok::kName && after.kind == Tok::kEnd) {
      f = NamedPredicate(t.text, t.loc);  // "G": a predicate whose name is reserved
    } else {
      f = ParseComparison(&inner, &t, true);
      if (t.kind != Tok::kEnd)
        Fail(t.loc, "expected the closing '\"' after the comparison, found " + Describe(t));
    }
    Advance();
    return f;
  }

  Formula NamedPredicate(std::string_view name, SourceLocation loc) {
    if (!options_.allow_named) {
      Error(loc, "'" + std::string(name) +
                     "' is not a comparison: a predicate is defined by comparisons over features, "
                     "e.g. \"dist_red < 0.05\"");
      return Formula::Predicate(name);
    }
    if (options_.predicates != nullptr) {
      if (const PredicateTable::Entry* e = options_.predicates->Find(name)) {
        for (const FeatureUse& u : e->features) result_->features.push_back(u);
        return e->predicate;
      }
    }
    if (options_.free_atoms) return Formula::Predicate(name);
    std::string msg = "unknown predicate '" + std::string(name) + "'";
    if (options_.predicates != nullptr && !options_.predicates->empty()) {
      msg += " (defined:";
      for (const auto& n : options_.predicates->names()) msg += " " + n;
      msg += ")";
    } else {
      msg +=
          ": no predicates are defined; give a predicates file or write a comparison such "
          "as \"" +
          std::string(name) + " > 0\"";
    }
    Error(loc, msg);
    return Formula::Predicate(name);
  }

  // comparison := expr op expr, on the given token stream.
  Formula ParseComparison(Lexer* lex, Token* tok, bool quoted) {
    Expr lhs = ParseExpr(lex, tok, quoted);
    if (!IsCompareOp(tok->kind))
      Fail(tok->loc, "expected a comparison operator (<, <=, >, >=) after '" + lhs.ToString() +
                         "', found " + Describe(*tok));
    Token op = *tok;
    NextOn(lex, tok);
    if (tok->kind == Tok::kEnd || tok->kind == Tok::kRParen || tok->kind == Tok::kAnd ||
        tok->kind == Tok::kOr)
      Fail(tok->loc, "expected an expression after " + Describe(op) + ", found " + Describe(*tok));
    Expr rhs = ParseExpr(lex, tok, quoted);
    if (IsCompareOp(tok->kind))
      Fail(tok->loc, "comparisons cannot be chained: write a < b & b < c");
    CompareOp cop = op.kind == Tok::kLt   ? CompareOp::kLt
                    : op.kind == Tok::kLe ? CompareOp::kLe
                    : op.kind == Tok::kGt ? CompareOp::kGt
                                          : CompareOp::kGe;
    return Formula::Compare(lhs, cop, rhs);
  }

  void NextOn(Lexer* lex, Token* tok) {
    *tok = lex->Next();
    if (tok->kind == Tok::kInvalid) Fail(tok->loc, tok->problem);
  }

  Expr ParseExpr(Lexer* lex, Token* tok, bool quoted) {
    Expr e = ParseTerm(lex, tok, quoted);
    while (tok->kind == Tok::kPlus || tok->kind == Tok::kMinus) {
      Token op = *tok;
      NextOn(lex, tok);
      Expr r = ParseTerm(lex, tok, quoted);
      e = Expr::Binary(op.kind == Tok::kPlus ? ExprKind::kAdd : ExprKind::kSub, e, r);
    }
    return e;
  }

  Expr ParseTerm(Lexer* lex, Token* tok, bool quoted) {
    Expr e = ParseFactor(lex, tok, quoted);
    while (tok->kind == Tok::kStar || tok->kind == Tok::kSlash) {
      Token op = *tok;
      NextOn(lex, tok);
      Expr r = ParseFactor(lex, tok, quoted);
      e = Expr::Binary(op.kind == Tok::kStar ? ExprKind::kMul : ExprKind::kDiv, e, r);
    }
    return e;
  }

  Expr ParseFactor(Lexer* lex, Token* tok, bool quoted) {
    if (tok->kind == Tok::kMinus) {
      DepthGuard guard(this, tok->loc);
      NextOn(lex, tok);
      return Expr::Neg(ParseFactor(lex, tok, quoted));
    }
    Token t = *tok;
    switch (t.kind) {
      case Tok::kNumber:
        NextOn(lex, tok);
        return Expr::Number(t.number);
      case Tok::kLParen: {
        DepthGuard guard(this, t.loc);
        NextOn(lex, tok);
        Expr e = ParseExpr(lex, tok, quoted);
        if (tok->kind != Tok::kRParen)
          Fail(tok->loc, "expected ')' to close the '(' at " + std::to_string(t.loc.line) + ":" +
                             std::to_string(t.loc.column) + ", found " + Describe(*tok));
        NextOn(lex, tok);
        return e;
      }
      case Tok::kName: {
        NextOn(lex, tok);
        if (IsFunction(t.text)) return ParseCall(t, lex, tok, quoted);
        result_->features.push_back(FeatureUse{std::string(t.text), t.loc, nullptr});
        return Expr::Feature(t.text);
      }
      case Tok::kF:
      case Tok::kX:
      case Tok::kU:
      case Tok::kT:
      case Tok::kG:
      case Tok::kR:
      case Tok::kW:
      case Tok::kM:
        Fail(t.loc, "expected an expression, found the operator " + Describe(t) +
                        "; to use a feature with that name, quote the comparison: \"" +
                        std::string(t.text) + " < 1\"");
      case Tok::kEnd:
        Fail(t.loc, "expected an expression, found end of input");
      default:
        Fail(t.loc, "expected an expression, found " + Describe(t));
    }
  }

  Expr ParseCall(const Token& fn, Lexer* lex, Token* tok, bool quoted) {
    if (tok->kind != Tok::kLParen)
      Fail(tok->loc, "expected '(' after the function '" + std::string(fn.text) + "', found " +
                         Describe(*tok));
    Token open = *tok;
    DepthGuard guard(this, open.loc);
    NextOn(lex, tok);
    std::vector<Expr> args;
    if (tok->kind != Tok::kRParen) {
      args.push_back(ParseExpr(lex, tok, quoted));
      while (tok->kind == Tok::kComma) {
        NextOn(lex, tok);
        args.push_back(ParseExpr(lex, tok, quoted));
      }
    }
    if (tok->kind != Tok::kRParen)
      Fail(tok->loc, "expected ',' or ')' in the call to '" + std::string(fn.text) +
                         "' opened at " + std::to_string(open.loc.line) + ":" +
                         std::to_string(open.loc.column) + ", found " + Describe(*tok));
    NextOn(lex, tok);
    std::string_view n = fn.text;
    size_t want = (n == "min" || n == "max") ? 2 : (n == "norm") ? 0 : 1;
    if (want != 0 && args.size() != want)
      Fail(fn.loc, "'" + std::string(n) + "' takes " + std::to_string(want) + " argument" +
                       (want == 1 ? "" : "s") + ", got " + std::to_string(args.size()));
    if (n == "norm" && args.empty()) Fail(fn.loc, "'norm' takes at least 1 argument, got 0");
    if (n == "abs") return Expr::Unary(ExprKind::kAbs, args[0]);
    if (n == "sqrt") return Expr::Unary(ExprKind::kSqrt, args[0]);
    if (n == "min") return Expr::Binary(ExprKind::kMin, args[0], args[1]);
    if (n == "max") return Expr::Binary(ExprKind::kMax, args[0], args[1]);
    return Expr::Norm(std::move(args));
  }

  std::string_view text_;
  const ParseOptions& options_;
  ParseResult* result_;
  Lexer lex_;
  Token tok_;
  int depth_ = 0;
};

// Line `line` (1-based) of text, without its newline.
std::string_view LineOf(std::string_view text, int line) {
  size_t start = 0;
  for (int l = 1; l < line; ++l) {
    size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) return {};
    start = nl + 1;
  }
  size_t end = text.find('\n', start);
  return text.substr(start, end == std::string_view::npos ? text.size() - start : end - start);
}

int CodePoints(std::string_view s) {
  int n = 0;
  for (char c : s)
    if ((static_cast<unsigned char>(c) & 0xc0) != 0x80) ++n;
  return n;
}

}  // namespace

ParseResult Parse(std::string_view text, const ParseOptions& options) {
  ParseResult result;
  Parser parser(text, options, &result);
  try {
    Formula f = parser.ParseAll();
    if (result.errors.empty()) result.formula = f;
  } catch (const SyntaxError& e) {
    result.errors.push_back(e.diagnostic);
  }
  std::stable_sort(result.errors.begin(), result.errors.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     return a.location.offset < b.location.offset;
                   });
  if (!result.ok()) result.formula = Formula();
  return result;
}

namespace {
// Control characters and escape sequences are never echoed raw to a
// terminal: in the source line each becomes one '?' (the caret stays
// aligned); in a message, \xNN.
std::string Printable(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f) c = '?';
  return out;
}
}  // namespace

std::string EscapeControlCharacters(std::string_view text) {
  std::string out;
  for (char c : text) {
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", static_cast<unsigned char>(c));
      out += b;
    } else {
      out += c;
    }
  }
  return out;
}

namespace {
std::string Escaped(std::string_view text) { return EscapeControlCharacters(text); }
}  // namespace

std::string FormatDiagnostics(const Source& source, const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) {
    const Source& s = d.source != nullptr ? *d.source : source;
    int line = s.base_line + d.location.line - 1;
    int column = d.location.line == 1 ? s.base_column + d.location.column - 1 : d.location.column;
    out += Escaped(s.name) + ":" + std::to_string(line) + ":" + std::to_string(column) +
           ": error: " + Escaped(d.message) + "\n";
    std::string_view text_line = LineOf(s.text, d.location.line);
    out += Printable(text_line) + "\n";
    // The caret sits under the token and '~' runs along the rest of it.
    std::string_view rest =
        std::string_view(s.text).substr(std::min(d.location.offset, s.text.size()));
    size_t len = std::min(d.location.length, rest.size());
    size_t nl = rest.substr(0, len).find('\n');
    if (nl != std::string_view::npos) len = nl;
    int width = std::max(1, CodePoints(rest.substr(0, len)));
    out += std::string(static_cast<size_t>(d.location.column - 1), ' ') + "^" +
           std::string(static_cast<size_t>(width - 1), '~') + "\n";
  }
  return out;
}

std::vector<Diagnostic> PredicateTable::Define(std::string_view name, Source definition) {
  auto src = std::make_unique<Source>(std::move(definition));
  std::vector<Diagnostic> errors;
  auto fail = [&](std::string msg) {
    errors.push_back(Diagnostic{{1, 1, 0, src->text.size()}, std::move(msg), src.get()});
  };
  bool valid_name = !name.empty() && IsNameStart(static_cast<unsigned char>(name[0]));
  for (char c : name) valid_name = valid_name && IsNameChar(static_cast<unsigned char>(c));
  if (!valid_name) {
    fail("'" + std::string(name) +
         "' is not a valid predicate name (letters, digits and '_', "
         "starting with a letter)");
  } else if (Find(name) != nullptr) {
    fail("predicate '" + std::string(name) + "' is defined twice");
  }
  ParseOptions opts;
  opts.require_cosafe = false;
  opts.state_formula_only = true;
  opts.allow_named = false;
  ParseResult r = Parse(src->text, opts);
  for (Diagnostic d : r.errors) {
    d.source = src.get();
    errors.push_back(std::move(d));
  }
  if (!errors.empty()) {
    // Diagnostics must outlive this call: keep the source alive in a graveyard entry.
    graveyard_.push_back(std::move(src));
    return errors;
  }
  Entry e;
  e.predicate = Formula::Predicate(name, r.formula);
  for (FeatureUse u : r.features) {
    u.source = src.get();
    e.features.push_back(std::move(u));
  }
  e.source = std::move(src);
  order_.emplace_back(name);
  entries_.emplace(std::string(name), std::move(e));
  return {};
}

const PredicateTable::Entry* PredicateTable::Find(std::string_view name) const {
  auto it = entries_.find(name);
  return it == entries_.end() ? nullptr : &it->second;
}

}  // namespace agrl::fsa
