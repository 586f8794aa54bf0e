#pragma once
// The end of both binaries' main (app/front.cc, app/main.cc): parse, run
// the command's callback, and turn what it throws into a message and an
// exit code. Every agrl error is a base::Error that carries both (bad
// input: 2, with its message located; a failure: 1); a bad command line is
// 2; anything else is a failure. What the commands say reaches the user
// through the reporter installed here: results on stdout, notes and the
// status line on stderr.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "base/error.h"
#include "base/report.h"

namespace agrl::app {

/// The command line's reporter. Results are flushed as they come (a
/// dashboard's screen, a line before a child process starts); a note
/// written while the status line is up clears it and draws it again below.
class CliReporter final : public base::Reporter {
 public:
  explicit CliReporter(bool interactive = isatty(2) == 1) : interactive_(interactive) {}
  void Result(std::string_view text) override {
    if (!status_.empty()) std::fputs("\r\033[K", stderr);
    std::cout << text << std::flush;
    if (!status_.empty()) Draw();
  }
  void Note(std::string_view text) override {
    if (!status_.empty()) std::fputs("\r\033[K", stderr);
    std::fwrite(text.data(), 1, text.size(), stderr);
    if (!status_.empty()) Draw();
    std::fflush(stderr);
  }
  void Status(std::string_view line) override {
    if (!interactive_ || (line.empty() && status_.empty())) return;
    status_ = line;
    if (status_.empty())
      std::fputs("\r\033[K", stderr);
    else
      Draw();
    std::fflush(stderr);
  }
  bool interactive() const override { return interactive_; }

 private:
  // \r and clear to the end of the line: a shorter line leaves nothing behind.
  void Draw() { std::fprintf(stderr, "\r%s\033[K", status_.c_str()); }

  bool interactive_;
  std::string status_;
};

inline int ParseAndRun(CLI::App& app, int argc, char** argv) {
  CliReporter reporter;
  base::ScopedReporter installed(&reporter);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;  // bad command line is bad input
  } catch (const base::Error& e) {
    reporter.Status("");
    std::cerr << e.Report() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    reporter.Status("");
    std::cerr << "agrl: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace agrl::app
