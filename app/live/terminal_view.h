#pragma once
// A world drawn live in the terminal: the recorder's annotated frame
// (the robot, the automaton with the current state lit, q, D_q, reward,
// robustness) encoded for the terminal's view mode, with text lines below
// it. Used by `agrl teleop`, `agrl replay --view terminal` and
// `agrl eval --view terminal`.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "media/media.h"
#include "media/terminal.h"
#include "sim/world.h"

namespace agrl::live {

class TerminalView {
 public:
  /// `terminal` nullptr: frames go to stdout (a key-log replay with a
  /// view), sized by $COLUMNS and $LINES (default 120 x 40).
  TerminalView(media::TermView view, media::Terminal* terminal, const sim::World& world,
               const fsa::Automaton& automaton, int text_lines = 3);
  ~TerminalView();

  /// One screen: the frame, then `lines` (cut to the width).
  void Draw(const sim::World& world, const media::StepInfo& info,
            const std::vector<std::string>& lines);
  /// A frame left out to keep to the control rate.
  void Skip() { ++skipped_; }
  /// True when no frame was drawn for 250 ms (draw even if late).
  bool ShouldCatchUp() const;
  long frames() const { return frames_; }
  /// How long a Draw takes (ms, a running mean; 0 before the first).
  double draw_ms() const { return draw_ms_; }
  long skipped() const { return skipped_; }

 private:
  void Layout(const sim::World& world);

  media::TermView view_;
  media::Terminal* terminal_;
  const fsa::Automaton& automaton_;
  int text_lines_;
  media::TermSize size_;
  bool laid_out_ = false;
  int image_cols_ = 0, image_rows_ = 0, cell_w_ = 10, cell_h_ = 20;
  std::unique_ptr<media::Recorder> recorder_;
  media::TerminalImage encoder_;
  long frames_ = 0, skipped_ = 0;
  double draw_ms_ = 0;
  std::chrono::steady_clock::time_point last_;
};

/// The controlling terminal in raw mode; InputError "error: <what>: the
/// terminal view needs a terminal ...; <hint>" without one.
std::unique_ptr<media::Terminal> OpenTerminal(const std::string& what, const std::string& hint);

/// The terminal's size: the terminal's, else $COLUMNS x $LINES, else 120 x 40.
media::TermSize ScreenSize(const media::Terminal* terminal);

/// Cuts `text` to `cols` columns (UTF-8 aware: one column per code point).
std::string FitColumns(const std::string& text, int cols);

}  // namespace agrl::live
