#include "app/live/eval_view.h"

#include <algorithm>

#include "app/live/terminal_view.h"
#include "app/task/io.h"
#include "app/task/recording.h"
#include "app/task/setup.h"
#include "app/task/worlds.h"
#include "media/media.h"

namespace agrl::live {

using Clock = std::chrono::steady_clock;

EvalView::EvalView(std::string view) : view_name_(std::move(view)) {}

EvalView::~EvalView() = default;

void EvalView::Begin(const task::TaskSetup& s, const std::string& run_name, int episodes) {
  media::TermView mode;
  try {
    mode = media::ParseView(view_name_ == "terminal" ? "auto" : view_name_,
                            media::ProcessEnvironment());
  } catch (const media::MediaError& e) {
    throw task::InputError(std::string("error: ") + e.what());
  }
  terminal_ = OpenTerminal("eval --view", "without --view it prints the results only");
  screen_ = std::make_unique<TerminalView>(mode, terminal_.get(), *s.world, *s.automaton);
  setup_ = &s;
  run_name_ = run_name;
  episodes_ = episodes;
  period_ = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(s.world->control_period()));
  deadline_ = Clock::now();
  features_.assign(s.world->feature_names().size(), 0.0);
}

void EvalView::StopWatching() {
  screen_.reset();
  terminal_.reset();  // restored; the evaluation finishes unwatched
}

void EvalView::Step(int episode, int step) {
  if (!terminal_) return;  // q: the rest without the view
  const task::TaskSetup& s = *setup_;
  const int cols = static_cast<int>(features_.size());
  if (episode != shown_episode_) {
    if (shown_episode_ >= 0 && !rows_.empty())
      successes_ += task::Satisfies(s.task.formula(), s.world->feature_names(),
                                    task::RowsMatrix(rows_, cols));
    rows_.clear();
    shown_episode_ = episode;
    skip_ = false;
  }
  s.world->Features(features_.data());
  rows_.push_back(features_);
  if (skip_) return;
  media::StepInfo info = task::AnnotateLastStep(
      *s.automaton, s.task.formula(), s.world->feature_names(), task::RowsMatrix(rows_, cols));
  const std::string of = std::to_string(episode + 1) + " of " + std::to_string(episodes_);
  info.caption = "evaluation of " + run_name_ + "   episode " + of;
  const auto& st = s.automaton->states()[static_cast<size_t>(info.q)];
  auto draw = [&] {
    screen_->Draw(*s.world, info,
                  {"episode " + of + "   step " + std::to_string(step) + "   " + st.name +
                       "   satisfied so far " + std::to_string(successes_) + " of " +
                       std::to_string(episode) + (paused_ ? "   paused" : ""),
                   "D_q: " + s.automaton->GuardText(st.reward_guard),
                   "space pause  n next episode  q stop watching (the evaluation goes on)"});
  };
  draw();
  deadline_ = std::max(deadline_ + period_, Clock::now() - period_);
  for (;;) {
    const int wait = paused_
                         ? 200
                         : static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                deadline_ - Clock::now())
                                                .count());
    for (const auto& k : terminal_->ReadKeys(std::max(0, wait))) {
      if (k == "q" || k == "ctrl-c" || k == "escape") return StopWatching();
      if (k == "space") {
        paused_ = !paused_;
        draw();  // says paused (or not) at once
      }
      if (k == "n") skip_ = true, paused_ = false;
    }
    if (media::Interrupted()) return StopWatching();
    if (skip_ || (!paused_ && Clock::now() >= deadline_)) break;
  }
}

void EvalView::End() { StopWatching(); }

}  // namespace agrl::live
