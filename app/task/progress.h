#pragma once
// One style of progress for every long step (demonstrations, frames of a
// video, evaluations), as training's own line: a bar, k of n, what else
// counts, the rate's ETA. On stderr, redrawn in place, and only when stderr
// is a terminal: a pipe or a log file gets nothing from it.

#include <chrono>
#include <string>

namespace agrl::task {

class ProgressLine {
 public:
  /// `what`: the unit counted, plural ("demonstrations", "frames").
  /// `enabled`: default, whether stderr is a terminal.
  ProgressLine(std::string what, long total);
  ProgressLine(std::string what, long total, bool enabled);
  ~ProgressLine();  ///< Done() if it was not called
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `done` of the total so far, and what else to show ("12 satisfied").
  /// Redrawn at most 10 times a second (always for the last).
  void Update(long done, const std::string& extra = "");
  /// Clears the line: what follows starts at the left edge.
  void Done();
  bool enabled() const { return enabled_; }

  /// The line Update draws (no carriage return), for tests.
  static std::string Format(const std::string& what, long done, long total, double seconds,
                            const std::string& extra);

 private:
  std::string what_;
  long total_;
  bool enabled_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace agrl::task
