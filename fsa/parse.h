#pragma once
// The task-formula parser (grammar of docs/task_language.md). It never prints: it
// returns the formula, or located errors that FormatDiagnostics() renders as
// "source:line:column: error: message", the source line and a caret line.

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fsa/formula.h"

namespace agrl::fsa {

/// A place in a source text. line and column are 1-based; column counts
/// Unicode code points. offset/length are in bytes.
struct SourceLocation {
  int line = 1;
  int column = 1;
  size_t offset = 0;
  size_t length = 1;
};

/// A text that diagnostics point into, and where it sits in its file: a
/// predicate written in a YAML file at line 4, column 8 has base_line 4 and
/// base_column 8, so its errors name the YAML file's line and column.
struct Source {
  std::string name = "formula";  ///< shown before ":line:column"
  std::string text;
  int base_line = 1;
  int base_column = 1;
};

/// One located error.
struct Diagnostic {
  SourceLocation location;
  std::string message;
  const Source* source = nullptr;  ///< null: the text given to Parse()
};

/// `text` with each control character (but tab) as \xNN: safe to print to
/// a terminal.
std::string EscapeControlCharacters(std::string_view text);

/// Renders diagnostics as a compiler would, one block per error:
///   formula:1:5: error: expected a formula after '&', found end of input
///   F a &
///         ^
/// `source` is used for diagnostics whose own source is null.
std::string FormatDiagnostics(const Source& source, const std::vector<Diagnostic>& diagnostics);

/// A use of a feature in a comparison: checked later against a trace.
struct FeatureUse {
  std::string name;
  SourceLocation location;
  const Source* source = nullptr;  ///< null: the formula text; else a predicate's
};

/// Named predicates (a task file's `predicates:` block): name -> state formula.
class PredicateTable {
 public:
  PredicateTable() = default;
  PredicateTable(const PredicateTable&) = delete;  // diagnostics point into it
  PredicateTable& operator=(const PredicateTable&) = delete;
  PredicateTable(PredicateTable&&) = default;
  PredicateTable& operator=(PredicateTable&&) = default;

  /// Defines `name` by a state formula over comparisons (e.g. "dist_red <
  /// 0.05"). Returns the errors (bad syntax, a temporal operator, a named
  /// predicate inside, a bad or duplicate name); nothing is defined on error.
  std::vector<Diagnostic> Define(std::string_view name, Source definition);

  struct Entry {
    Formula predicate;                 ///< kPredicate with its definition
    std::vector<FeatureUse> features;  ///< uses inside the definition
    std::unique_ptr<Source> source;
  };
  /// nullptr when undefined.
  const Entry* Find(std::string_view name) const;
  /// Names in definition order.
  const std::vector<std::string>& names() const { return order_; }
  bool empty() const { return order_.empty(); }

 private:
  std::map<std::string, Entry, std::less<>> entries_;
  std::vector<std::string> order_;
  std::vector<std::unique_ptr<Source>> graveyard_;  // sources of failed definitions
};

struct ParseOptions {
  /// Named predicates; a name not found here is an error unless free_atoms.
  const PredicateTable* predicates = nullptr;
  /// Names with no definition become free propositions (fine for automata,
  /// not for robustness on a trace).
  bool free_atoms = false;
  /// Reject what is outside the co-safe fragment (G, R, W, M, ! over a
  /// temporal operator). Always on for tasks; off only to parse state formulas.
  bool require_cosafe = true;
  /// Only a state formula (no X, F, U, T) is accepted, e.g. a predicate body.
  bool state_formula_only = false;
  /// Named predicates are not allowed (predicate bodies use comparisons only).
  bool allow_named = true;
};

struct ParseResult {
  Formula formula;                   ///< null when errors is not empty
  std::vector<Diagnostic> errors;    ///< in source order
  std::vector<FeatureUse> features;  ///< every feature use, in source order
  bool ok() const { return errors.empty(); }
};

/// Parses one formula. Syntax errors stop at the first; semantic errors
/// (unknown predicate, outside the co-safe fragment) are all reported.
ParseResult Parse(std::string_view text, const ParseOptions& options = {});

}  // namespace agrl::fsa
