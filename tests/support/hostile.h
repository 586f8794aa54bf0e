#pragma once
// Hostile names and a canary, for the security tests of every module.

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/run.h"

namespace agrl::testing {

// Names with every character that means something to a shell, gnuplot,
// YAML, a terminal or a line-based file.
inline const std::vector<std::string>& HostileNames() {
  static const std::vector<std::string> names = {"a b",
                                                 "q'uote",
                                                 "d\"q",
                                                 "$(touch PWNED)",
                                                 "`touch PWNED`",
                                                 "x;touch PWNED",
                                                 "hash #1",
                                                 "new\nline",
                                                 "tab\tx",
                                                 "esc\x1b[31mred",
                                                 "n\xc3\xa9-\xe2\x9c\x93",
                                                 "-leading",
                                                 "q'.system('touch PWNED').'",
                                                 "|touch PWNED",
                                                 "<touch PWNED"};
  return names;
}

// A file outside every output, and its bytes: Untouched() checks them.
class Canary {
 public:
  explicit Canary(const std::filesystem::path& dir) : path_(dir / "canary.txt") {
    std::filesystem::create_directories(dir);
    WriteText(path_.string(), kText);
  }
  bool Untouched() const {
    return std::filesystem::is_regular_file(std::filesystem::symlink_status(path_)) &&
           Slurp(path_.string()) == kText;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  static constexpr const char* kText = "canary: agrl must never write here\n";
  std::filesystem::path path_;
};

}  // namespace agrl::testing
