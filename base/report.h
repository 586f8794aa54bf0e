#pragma once
// Where a command's words go. The libraries never write to stdout or
// stderr themselves: they hand a command's result, its notes and its
// progress line to the process's reporter. The command line installs one
// that writes them there (app/cli_main.h); a host that installs none (a
// test, the Python module before it installs its own) hears nothing.
//
//   base::Out() << "wrote " << path << "\n";     // the result: stdout
//   base::Note() << "note: " << what << "\n";    // for a person: stderr
//
// Text is passed on as written: a reporter adds no newline.

#include <sstream>
#include <string>
#include <string_view>

namespace agrl::base {

class Reporter {
 public:
  virtual ~Reporter() = default;
  /// The command's result, what a script reads (the CLI: stdout).
  virtual void Result(std::string_view text) = 0;
  /// What the command is doing, notes and warnings (the CLI: stderr).
  virtual void Note(std::string_view text) = 0;
  /// The one status line, drawn over the one before; "" clears it. Shown
  /// only when interactive().
  virtual void Status(std::string_view line) = 0;
  /// Whether a status line can be redrawn in place (the CLI: stderr is a
  /// terminal). Where it cannot, a long step says less, in Notes.
  virtual bool interactive() const = 0;
};

/// A reporter that drops everything: the default.
class SilentReporter final : public Reporter {
 public:
  void Result(std::string_view) override {}
  void Note(std::string_view) override {}
  void Status(std::string_view) override {}
  bool interactive() const override { return false; }
};

namespace internal {
inline Reporter*& InstalledReporter() {
  static SilentReporter silent;
  static Reporter* installed = &silent;
  return installed;
}
}  // namespace internal

/// The process's reporter (a SilentReporter until one is installed).
inline Reporter& Report() { return *internal::InstalledReporter(); }

/// Installs `r` (not owned; it must outlive its use) until the scope ends,
/// then puts back the one before.
class ScopedReporter {
 public:
  explicit ScopedReporter(Reporter* r) : previous_(internal::InstalledReporter()) {
    internal::InstalledReporter() = r;
  }
  ~ScopedReporter() { internal::InstalledReporter() = previous_; }
  ScopedReporter(const ScopedReporter&) = delete;
  ScopedReporter& operator=(const ScopedReporter&) = delete;

 private:
  Reporter* previous_;
};

/// Text collected with << and handed to the reporter at the end of the
/// statement, formatted as std::ostream formats it.
class ReportText {
 public:
  using Sink = void (Reporter::*)(std::string_view);
  explicit ReportText(Sink sink) : sink_(sink) {}
  ~ReportText() { (Report().*sink_)(text_.str()); }
  ReportText(const ReportText&) = delete;
  ReportText& operator=(const ReportText&) = delete;
  template <typename T>
  ReportText& operator<<(const T& value) {
    text_ << value;
    return *this;
  }

 private:
  Sink sink_;
  std::ostringstream text_;
};

/// The command's result (Reporter::Result).
inline ReportText Out() { return ReportText(&Reporter::Result); }
/// A note for the person (Reporter::Note).
inline ReportText Note() { return ReportText(&Reporter::Note); }

}  // namespace agrl::base
