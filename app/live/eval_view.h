#pragma once
// `agrl eval --view`: an evaluation's episodes drawn live in the terminal at
// the control rate, with the automaton's state, D_q and the episodes
// satisfied so far; space pauses, n skips to the next episode, q stops
// watching (the evaluation goes on unwatched).

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "app/experiment/training.h"
#include "media/terminal.h"

namespace agrl::live {

class TerminalView;

class EvalView final : public experiment::EvalWatcher {
 public:
  /// `view`: a --view value (terminal: the terminal's own kind, kitty,
  /// sixel, iterm, symbols, symbols-256). Checked, and the terminal opened,
  /// in Begin: InputError then.
  explicit EvalView(std::string view);
  ~EvalView() override;

  void Begin(const task::TaskSetup& s, const std::string& run_name, int episodes) override;
  void Step(int episode, int step) override;
  void End() override;

 private:
  void StopWatching();

  std::string view_name_, run_name_;
  const task::TaskSetup* setup_ = nullptr;
  int episodes_ = 0;
  std::unique_ptr<media::Terminal> terminal_;
  std::unique_ptr<TerminalView> screen_;
  std::chrono::steady_clock::duration period_{};
  std::chrono::steady_clock::time_point deadline_;
  std::vector<std::vector<double>> rows_;  // this episode's features so far
  std::vector<double> features_;
  int shown_episode_ = -1, successes_ = 0;
  bool paused_ = false, skip_ = false;
};

}  // namespace agrl::live
