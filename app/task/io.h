#pragma once
// File input and output for the CLI: atomic writes, predicate files (YAML)
// and trace files (CSV), with errors that name the file and the place.

#include <stdexcept>
#include <string>

#include "base/error.h"
#include "fsa/parse.h"
#include "fsa/trace.h"

namespace agrl::task {

/// Bad user input: the message is complete (file, place, what was expected);
/// the command prints it and exits with status 2.
class InputError : public base::Error {
 public:
  /// A NUL byte in the message (from a file's text) is shown as \0: the
  /// message is printed through what(), which a NUL would cut. `os_error`:
  /// the errno of a file that could not be opened (base::Error).
  explicit InputError(const std::string& message, int os_error = 0)
      : base::Error(WithoutNul(message), os_error, 2, "") {}
  explicit InputError(const char* message) : base::Error(message, 0, 2, "") {}
  /// The same error, its message and errno, from a module's own type.
  explicit InputError(const base::Error& e)
      : base::Error(WithoutNul(e.what()), e.os_error(), 2, "") {}

 private:
  static std::string WithoutNul(const std::string& m) {
    if (m.find('\0') == std::string::npos) return m;
    std::string o;
    for (char c : m) o += c == '\0' ? std::string("\\0") : std::string(1, c);
    return o;
  }
};

/// The whole file; InputError when it cannot be read. Only a regular file
/// of at most `max_bytes` is read (base::ReadRegularFile): a FIFO or a
/// device is refused, and the message names the real reason.
std::string ReadFile(const std::string& path, size_t max_bytes = size_t{64} << 20);

/// Takes the one-writer lock of an output (a run directory's .lock, a demo
/// file's DEMO.lock): an flock on a regular file agrl made, held until the
/// process exits. InputError naming `what` and the holder's pid when
/// another process holds it, or when the lock is a planted link.
void TakeOutputLock(const std::string& lock_path, const std::string& what);

/// The pid (as text; "?" when unknown) of the live process that holds the
/// lock at `lock_path`, or "" when nobody holds it (or there is none).
std::string LockHolder(const std::string& lock_path);

/// InputError when `path` is a symbolic link: agrl writes into directories
/// and files it made, never through a link someone planted.
void RefuseLink(const std::string& path);

/// InputError when the name `path` given as `what` (an option such as
/// "--out") holds a control character (newline, CR, tab, ESC, ...): such a
/// name cannot be written into the scripts and line-based files agrl makes.
void RefuseControlCharacters(const std::string& path, const std::string& what);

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

}  // namespace agrl::task
