#include "app/live/terminal_view.h"

#include <algorithm>
#include <cstdlib>

#include "app/task/io.h"
#include "base/report.h"

namespace agrl::live {

using task::InputError;

media::TermSize ScreenSize(const media::Terminal* terminal) {
  if (terminal != nullptr) return terminal->size();
  media::TermSize s;
  s.cols = 120;
  s.rows = 40;
  if (const char* c = std::getenv("COLUMNS")) s.cols = std::max(20, std::atoi(c));
  if (const char* l = std::getenv("LINES")) s.rows = std::max(8, std::atoi(l));
  return s;
}

std::unique_ptr<media::Terminal> OpenTerminal(const std::string& what, const std::string& hint) {
  try {
    return std::make_unique<media::Terminal>();
  } catch (const media::MediaError& e) {
    throw InputError("error: " + what + ": " + e.what() + (hint.empty() ? "" : "; " + hint));
  }
}

std::string FitColumns(const std::string& text, int cols) {
  std::string out;
  int used = 0;
  for (size_t i = 0; i < text.size();) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : 4;
    if (used >= cols) break;
    out.append(text, i, n);
    i += n;
    ++used;
  }
  return out;
}

TerminalView::TerminalView(media::TermView view, media::Terminal* terminal, const sim::World& world,
                           const fsa::Automaton& automaton, int text_lines)
    : view_(view),
      terminal_(terminal),
      automaton_(automaton),
      text_lines_(text_lines),
      encoder_(view) {
  Layout(world);
}

TerminalView::~TerminalView() = default;

void TerminalView::Layout(const sim::World& world) {
  size_ = ScreenSize(terminal_);
  laid_out_ = true;
  image_cols_ = size_.cols;
  image_rows_ = std::max(1, size_.rows - text_lines_ - 1);
  if (view_ == media::TermView::kNone) {
    recorder_.reset();
    return;
  }
  const bool pixels = view_ == media::TermView::kSixel || view_ == media::TermView::kKitty ||
                      view_ == media::TermView::kIterm;
  cell_w_ = 10, cell_h_ = 20;
  if (size_.width_px > 0 && size_.height_px > 0) {
    cell_w_ = std::max(1, size_.width_px / size_.cols);
    cell_h_ = std::max(1, size_.height_px / size_.rows);
  }
  // The frame is 2:1 (the world view's 4:3 and the automaton panel). Pixel
  // modes get the pixels of the cells (at most 1280 x 640); symbols need
  // no more than 4 pixels per column.
  int w = pixels ? std::min(image_cols_ * cell_w_, 2 * image_rows_ * cell_h_)
                 : std::min(image_cols_ * 4, image_rows_ * 4 * cell_h_ / cell_w_ * 2);
  w = std::clamp(w, 160, pixels ? 1280 : 960) & ~3;
  media::RecorderOptions o;
  o.width = w;
  o.height = w / 2 & ~1;
  o.samples = 1;
  o.shadow_map = 1024;
  recorder_ = std::make_unique<media::Recorder>(world, automaton_, o);
}

bool TerminalView::ShouldCatchUp() const {
  return std::chrono::steady_clock::now() - last_ > std::chrono::milliseconds(250);
}

void TerminalView::Draw(const sim::World& world, const media::StepInfo& info,
                        const std::vector<std::string>& lines) {
  const auto start = std::chrono::steady_clock::now();
  media::TermSize now = ScreenSize(terminal_);
  std::string out;
  if (!laid_out_ || now.cols != size_.cols || now.rows != size_.rows ||
      now.width_px != size_.width_px || now.height_px != size_.height_px) {
    Layout(world);
    out += media::ClearScreen();
  }
  out += media::CursorHome();
  int text_row = 1;
  if (recorder_) {
    if (view_ == media::TermView::kKitty)
      out += "\x1b_Ga=d,d=A\x1b\\";  // drop the last frame's image
    render::Image frame = recorder_->Compose(world, info);
    out += encoder_.Encode(frame, image_cols_, image_rows_, cell_w_, cell_h_);
    text_row = encoder_.last_rows() + 1;
  }
  for (size_t i = 0; i < lines.size(); ++i)
    out += media::CursorTo(text_row + static_cast<int>(i), 1) + FitColumns(lines[i], size_.cols) +
           media::ClearToEndOfLine();
  if (terminal_ != nullptr) {
    terminal_->Write(out);
  } else {
    base::Out() << out;
  }
  ++frames_;
  last_ = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(last_ - start).count();
  draw_ms_ = frames_ == 1 ? ms : 0.8 * draw_ms_ + 0.2 * ms;
}

}  // namespace agrl::live
