#pragma once
// The robot in the terminal a person already has (over SSH, no display):
// frames encoded for the terminal by libchafa (kitty graphics, sixel,
// iTerm2 inline images, or Unicode symbols in 256 or true colours), and the
// terminal itself: raw mode restored on every exit path, its size, resizes
// and key presses by name. No chafa or termios type in this header.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/renderer.h"

namespace agrl::media {

/// How frames are drawn in the terminal.
enum class TermView {
  kNone,         ///< no frame (text lines only)
  kSymbols256,   ///< Unicode block and sextant symbols, 256 colours
  kSymbolsTrue,  ///< the same, 24-bit colours
  kSixel,
  kKitty,
  kIterm,  ///< iTerm2's inline images (also WezTerm, mintty)
};

/// "none", "symbols", "symbols-256", "sixel", "kitty" or "iterm".
std::string ViewName(TermView view);
/// What a terminal with this environment (NAME=value entries) supports
/// best: kitty (KITTY_WINDOW_ID, TERM=xterm-kitty, TERM_PROGRAM ghostty),
/// iTerm2 images (TERM_PROGRAM iTerm.app, WezTerm, mintty), sixel (TERM
/// mlterm, foot, yaft, contour; TERM_PROGRAM mlterm) inside no tmux or
/// screen (which pass none of them through), else symbols: true colours
/// when COLORTERM says truecolor or 24bit, 256 otherwise.
TermView DetectView(const std::vector<std::string>& environment);
/// The process's environment.
std::vector<std::string> ProcessEnvironment();
/// A --view value: kitty|sixel|iterm|symbols|none, or "auto" (DetectView);
/// "symbols" takes its colours from the environment. MediaError otherwise.
TermView ParseView(const std::string& name, const std::vector<std::string>& environment);

/// Encodes images for one view mode; keeps its canvas between frames of the
/// same geometry.
class TerminalImage {
 public:
  explicit TerminalImage(TermView view);
  ~TerminalImage();
  TerminalImage(const TerminalImage&) = delete;
  TerminalImage& operator=(const TerminalImage&) = delete;

  /// The escape sequences that draw `image` scaled into `cols` x `rows`
  /// cells at the cursor (its aspect kept); `cell_width` x `cell_height`
  /// pixels per cell for the pixel modes (0: 10 x 20). Empty for kNone.
  const std::string& Encode(const render::Image& image, int cols, int rows, int cell_width = 0,
                            int cell_height = 0);
  TermView view() const { return view_; }
  /// The cells the last image took (at most cols x rows).
  int last_cols() const { return last_cols_; }
  int last_rows() const { return last_rows_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  TermView view_;
  std::string out_;
  int last_cols_ = 0, last_rows_ = 0;
};

/// A key press by name: a printable character as itself ("w", "q", "["),
/// and "space", "enter", "backspace", "plus", "minus", "tab", "escape",
/// "up", "down", "left", "right", "ctrl-c", "ctrl-d", "ctrl-z". Empty: none.
using Key = std::string;

/// Splits bytes read from a terminal into key names; a lone ESC at the end
/// stays pending until more bytes come or Flush.
class KeyDecoder {
 public:
  void Feed(const char* bytes, size_t n, std::vector<Key>* keys);
  void Flush(std::vector<Key>* keys);

 private:
  std::string pending_;
};

/// The size of a terminal in cells and in pixels (0 when it does not say).
struct TermSize {
  int cols = 80, rows = 24, width_px = 0, height_px = 0;
};

/// The controlling terminal in raw mode, on the alternate screen, cursor
/// hidden. The destructor restores it, and so do SIGINT, SIGTERM and SIGHUP
/// (which also set Interrupted()) and the crash signals (SIGSEGV, SIGBUS,
/// SIGFPE, SIGILL, SIGABRT, which then go on to kill the process).
class Terminal {
 public:
  /// MediaError when stdin or stdout is not a terminal.
  Terminal();
  ~Terminal();
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;

  TermSize size() const;
  /// True once after each SIGWINCH.
  bool TakeResize();
  /// The keys pressed within `timeout_ms` (returns at the first bytes, or
  /// early on a signal).
  std::vector<Key> ReadKeys(int timeout_ms);
  /// Stops the process as Ctrl-Z does in a shell (the terminal restored
  /// meanwhile, raw again and TakeResize() true once continued). SIGTSTP
  /// from outside does the same.
  void Suspend();
  /// Writes all of `text` to the terminal.
  void Write(const std::string& text);
  /// Puts the terminal back as it was (the destructor calls it).
  void Restore();

 private:
  KeyDecoder decoder_;
  bool restored_ = false;
};

/// Sequences for a screen of frame + text lines.
std::string CursorHome();                ///< to row 1, column 1
std::string CursorTo(int row, int col);  ///< 1-based
std::string ClearScreen();
std::string ClearToEndOfLine();

/// A Unicode sparkline of `values` (▁▂▃▄▅▆▇█) in `width` characters, the
/// last values if there are more; NaN is a space.
std::string Sparkline(const std::vector<double>& values, int width);

}  // namespace agrl::media
