#pragma once
// The one base of agrl's error types: a message, complete in itself (file,
// place, what was expected), and, when a file could not be opened, the
// errno that says why (the Python module raises OSError for those).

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

 private:
  int os_error_;
};

}  // namespace agrl::base
