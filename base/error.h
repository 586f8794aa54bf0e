#pragma once
// The one base of agrl's error types: a message, complete in itself (file,
// place, what was expected); when a file could not be opened, the errno
// that says why (the Python module raises OSError for those); and what a
// command that stops on it prints and exits with (app/cli_main.h catches
// this base once).

#include <stdexcept>
#include <string>

namespace agrl::base {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, int os_error = 0)
      : std::runtime_error(message), os_error_(os_error) {}
  /// The errno of a file that could not be opened (ENOENT, EACCES, ELOOP,
  /// EISDIR, ...); 0 for every other error.
  int os_error() const { return os_error_; }
  /// A command's exit status when it stops on this error: 2 for bad input
  /// (a file, a formula, a value the user gave), 1 for a failure.
  int exit_code() const { return exit_code_; }
  /// The line a command prints: the message after the kind's prefix
  /// ("agrl: error: " for a failure, "error: " or none for bad input whose
  /// message is located already).
  std::string Report() const { return std::string(prefix_) + what(); }

 protected:
  /// For the kinds that are bad input: their exit status and prefix.
  Error(const std::string& message, int os_error, int exit_code, const char* prefix)
      : std::runtime_error(message), os_error_(os_error), exit_code_(exit_code), prefix_(prefix) {}

 private:
  int os_error_;
  int exit_code_ = 1;
  const char* prefix_ = "agrl: error: ";
};

}  // namespace agrl::base
