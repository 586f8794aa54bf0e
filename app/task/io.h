#pragma once
// File input and output for the CLI: atomic writes, predicate files (YAML)
// and trace files (CSV), with errors that name the file and the place.

#include <stdexcept>
#include <string>

#include "fsa/parse.h"
#include "fsa/trace.h"

namespace agrl::app {

/// Bad user input: the message is complete (file, place, what was expected);
/// the command prints it and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole file; InputError when it cannot be read.
std::string ReadFile(const std::string& path);

/// Writes `content` to a temporary file beside `path` and renames it over
/// `path`, so `path` is never half-written. InputError when the directory
/// cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Fails early (before any work) when `path` could not be created.
void CheckWritable(const std::string& path);

/// Reads `predicates: {name: "comparison", ...}` from a YAML file into
/// `table`. Errors name the file, line and column.
void LoadPredicates(const std::string& path, fsa::PredicateTable* table);

/// A CSV trace: a header of feature names, then one row of numbers per step.
fsa::Trace LoadTraceCsv(const std::string& path);

}  // namespace agrl::app
