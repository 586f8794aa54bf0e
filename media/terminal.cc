#include "media/terminal.h"

#include <chafa.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "media/internal/codecs.h"
#include "media/media.h"

extern char** environ;

namespace agrl::media {
namespace {

std::string EnvValue(const std::vector<std::string>& env, const std::string& name) {
  for (const std::string& e : env)
    if (e.size() > name.size() && e.compare(0, name.size(), name) == 0 && e[name.size()] == '=')
      return e.substr(name.size() + 1);
  return "";
}

bool Has(const std::vector<std::string>& env, const std::string& name) {
  for (const std::string& e : env)
    if (e.compare(0, name.size() + 1, name + "=") == 0) return true;
  return false;
}

TermView Symbols(const std::vector<std::string>& env) {
  std::string c = EnvValue(env, "COLORTERM");
  return c == "truecolor" || c == "24bit" ? TermView::kSymbolsTrue : TermView::kSymbols256;
}

}  // namespace

std::string ViewName(TermView view) {
  switch (view) {
    case TermView::kNone:
      return "none";
    case TermView::kSymbols256:
      return "symbols-256";
    case TermView::kSymbolsTrue:
      return "symbols";
    case TermView::kSixel:
      return "sixel";
    case TermView::kKitty:
      return "kitty";
    case TermView::kIterm:
      return "iterm";
  }
  return "none";
}

std::vector<std::string> ProcessEnvironment() {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) env.emplace_back(*e);
  return env;
}

TermView DetectView(const std::vector<std::string>& env) {
  const std::string term = EnvValue(env, "TERM"), program = EnvValue(env, "TERM_PROGRAM");
  // tmux and screen pass no image protocol through by default.
  if (Has(env, "TMUX") || term.rfind("screen", 0) == 0 || term.rfind("tmux", 0) == 0)
    return Symbols(env);
  if (Has(env, "KITTY_WINDOW_ID") || term == "xterm-kitty" || program == "ghostty")
    return TermView::kKitty;
  if (program == "iTerm.app" || program == "WezTerm" || program == "mintty")
    return TermView::kIterm;
  if (term.rfind("mlterm", 0) == 0 || term.rfind("foot", 0) == 0 || term.rfind("yaft", 0) == 0 ||
      term.rfind("contour", 0) == 0 || program == "mlterm")
    return TermView::kSixel;
  return Symbols(env);
}

TermView ParseView(const std::string& name, const std::vector<std::string>& env) {
  if (name == "auto") return DetectView(env);
  if (name == "none") return TermView::kNone;
  if (name == "symbols") return Symbols(env);
  if (name == "symbols-256") return TermView::kSymbols256;
  if (name == "sixel") return TermView::kSixel;
  if (name == "kitty") return TermView::kKitty;
  if (name == "iterm") return TermView::kIterm;
  throw MediaError(
      "--view '" + name +
      "' is not a view; expected auto, kitty, sixel, iterm, symbols, symbols-256 or none");
}

// ---------------------------------------------------------------------------
// Frames

namespace {

std::string Base64(const std::vector<uchar>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i < in.size()) {
    const uint32_t v = (in[i] << 16) | (i + 1 < in.size() ? in[i + 1] << 8 : 0);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// The frame as a compressed file: PNG for kitty (which reads no JPEG),
// JPEG for iTerm2. Raw pixels, as chafa sends them, are 2.4 MB a frame at
// 960 x 480 in base64: too much for an SSH link at 20 frames/s.
std::vector<uchar> Compressed(const render::Image& image, bool png) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> out;
  internal::LoadCodecs().encode(png ? ".png" : ".jpg", bgr.data, bgr.cols, bgr.rows, png ? 1 : 85,
                                &out);
  return out;
}

}  // namespace

struct TerminalImage::Impl {
  ChafaTermInfo* info = nullptr;
  ChafaSymbolMap* symbols = nullptr;
  ChafaCanvasConfig* config = nullptr;
  ChafaCanvas* canvas = nullptr;
  int cols = -1, rows = -1, cell_w = -1, cell_h = -1;
  ~Impl() {
    if (canvas) chafa_canvas_unref(canvas);
    if (config) chafa_canvas_config_unref(config);
    if (symbols) chafa_symbol_map_unref(symbols);
    if (info) chafa_term_info_unref(info);
  }
};

TerminalImage::TerminalImage(TermView view) : impl_(std::make_unique<Impl>()), view_(view) {
  if (view == TermView::kNone) return;
  chafa_set_n_threads(1);  // one core: the physics and the renderer have the other
  // The sequences of a terminal that speaks this view's protocol (the
  // caller chose it; chafa's database supplies the escape codes).
  const char* term = "xterm-256color";
  const char* program = nullptr;
  switch (view) {
    case TermView::kKitty:
      term = "xterm-kitty";
      break;
    case TermView::kSixel:
      term = "mlterm";
      break;
    case TermView::kIterm:
      program = "TERM_PROGRAM=iTerm.app";
      break;
    default:
      break;
  }
  std::string term_env = std::string("TERM=") + term;
  std::vector<char*> envp = {term_env.data()};
  std::string program_env = program ? program : "";
  if (program) envp.push_back(program_env.data());
  envp.push_back(nullptr);
  ChafaTermDb* db = chafa_term_db_get_default();
  impl_->info = chafa_term_db_detect(db, envp.data());
  ChafaTermInfo* fallback = chafa_term_db_get_fallback_info(db);
  chafa_term_info_supplement(impl_->info, fallback);
  chafa_term_info_unref(fallback);
  impl_->symbols = chafa_symbol_map_new();
  chafa_symbol_map_add_by_tags(
      impl_->symbols,
      static_cast<ChafaSymbolTags>(CHAFA_SYMBOL_TAG_BLOCK | CHAFA_SYMBOL_TAG_BORDER |
                                   CHAFA_SYMBOL_TAG_SPACE));
}

TerminalImage::~TerminalImage() = default;

const std::string& TerminalImage::Encode(const render::Image& image, int cols, int rows,
                                         int cell_width, int cell_height) {
  out_.clear();
  if (view_ == TermView::kNone || image.width <= 0 || image.height <= 0 || cols <= 0 || rows <= 0)
    return out_;
  if (cell_width <= 0 || cell_height <= 0) cell_width = 10, cell_height = 20;
  // The cells that hold the image with its aspect (a cell is
  // cell_width x cell_height pixels).
  int w = cols, h = rows;
  chafa_calc_canvas_geometry(image.width, image.height, &w, &h,
                             static_cast<float>(cell_width) / static_cast<float>(cell_height), TRUE,
                             FALSE);
  w = std::max(1, std::min(w, cols));
  h = std::max(1, std::min(h, rows));
  last_cols_ = w;
  last_rows_ = h;
  if (view_ == TermView::kKitty) {
    // Transmit and display a PNG scaled into w x h cells, in chunks of
    // 4096 base64 bytes (the protocol's limit).
    const std::string data = Base64(Compressed(image, true));
    for (size_t at = 0; at < data.size() || at == 0; at += 4096) {
      const bool more = at + 4096 < data.size();
      out_ += "\x1b_G";
      if (at == 0) out_ += "a=T,f=100,q=2,c=" + std::to_string(w) + ",r=" + std::to_string(h) + ",";
      out_ += std::string("m=") + (more ? "1" : "0") + ";" + data.substr(at, 4096) + "\x1b\\";
    }
    return out_;
  }
  if (view_ == TermView::kIterm) {
    const std::vector<uchar> jpeg = Compressed(image, false);
    out_ = "\x1b]1337;File=inline=1;size=" + std::to_string(jpeg.size()) +
           ";width=" + std::to_string(w) + ";height=" + std::to_string(h) +
           ";preserveAspectRatio=1:" + Base64(jpeg) + "\a";
    return out_;
  }
  Impl& m = *impl_;
  if (m.canvas == nullptr || w != m.cols || h != m.rows || cell_width != m.cell_w ||
      cell_height != m.cell_h) {
    if (m.canvas) chafa_canvas_unref(m.canvas);
    if (m.config) chafa_canvas_config_unref(m.config);
    m.config = chafa_canvas_config_new();
    ChafaPixelMode pixel = CHAFA_PIXEL_MODE_SYMBOLS;
    if (view_ == TermView::kSixel) pixel = CHAFA_PIXEL_MODE_SIXELS;
    if (view_ == TermView::kKitty) pixel = CHAFA_PIXEL_MODE_KITTY;
    if (view_ == TermView::kIterm) pixel = CHAFA_PIXEL_MODE_ITERM2;
    chafa_canvas_config_set_pixel_mode(m.config, pixel);
    chafa_canvas_config_set_canvas_mode(m.config, view_ == TermView::kSymbols256
                                                      ? CHAFA_CANVAS_MODE_INDEXED_240
                                                      : CHAFA_CANVAS_MODE_TRUECOLOR);
    chafa_canvas_config_set_geometry(m.config, w, h);
    chafa_canvas_config_set_cell_geometry(m.config, cell_width, cell_height);
    chafa_canvas_config_set_symbol_map(m.config, m.symbols);
    chafa_canvas_config_set_work_factor(m.config, 0.2f);
    m.canvas = chafa_canvas_new(m.config);
    m.cols = w, m.rows = h, m.cell_w = cell_width, m.cell_h = cell_height;
  }
  chafa_canvas_draw_all_pixels(m.canvas, CHAFA_PIXEL_RGB8, image.rgb.data(), image.width,
                               image.height, image.width * 3);
  GString* s = chafa_canvas_print(m.canvas, m.info);
  out_.assign(s->str, s->len);
  g_string_free(s, TRUE);
  return out_;
}

// ---------------------------------------------------------------------------
// Keys

void KeyDecoder::Feed(const char* bytes, size_t n, std::vector<Key>* keys) {
  pending_.append(bytes, n);
  size_t i = 0;
  while (i < pending_.size()) {
    const unsigned char c = static_cast<unsigned char>(pending_[i]);
    if (c == 0x1b) {
      if (i + 1 >= pending_.size()) break;  // wait: a sequence may follow
      const char next = pending_[i + 1];
      if (next != '[' && next != 'O') {
        keys->push_back("escape");
        ++i;
        continue;
      }
      size_t j = i + 2;
      while (j < pending_.size() && !(pending_[j] >= 0x40 && pending_[j] <= 0x7e)) ++j;
      if (j >= pending_.size()) break;  // incomplete
      switch (pending_[j]) {
        case 'A':
          keys->push_back("up");
          break;
        case 'B':
          keys->push_back("down");
          break;
        case 'C':
          keys->push_back("right");
          break;
        case 'D':
          keys->push_back("left");
          break;
        default:
          break;  // other sequences (function keys, reports) are ignored
      }
      i = j + 1;
      continue;
    }
    if (c == '\r' || c == '\n')
      keys->push_back("enter");
    else if (c == 0x7f || c == 0x08)
      keys->push_back("backspace");
    else if (c == ' ')
      keys->push_back("space");
    else if (c == '+')
      keys->push_back("plus");
    else if (c == '-')
      keys->push_back("minus");
    else if (c == '\t')
      keys->push_back("tab");
    else if (c == 0x03)
      keys->push_back("ctrl-c");
    else if (c == 0x04)
      keys->push_back("ctrl-d");
    else if (c == 0x1a)
      keys->push_back("ctrl-z");
    else if (c > 0x20 && c < 0x7f)
      keys->push_back(std::string(1, static_cast<char>(c)));
    ++i;  // other control bytes and UTF-8 are no keys of ours
  }
  pending_.erase(0, i);
}

void KeyDecoder::Flush(std::vector<Key>* keys) {
  if (pending_ == "\x1b") keys->push_back("escape");
  pending_.clear();
}

// ---------------------------------------------------------------------------
// The terminal

namespace {

struct termios g_saved, g_raw_settings;
std::atomic<bool> g_raw{false};
std::atomic<bool> g_resized{false};
const char kLeave[] = "\x1b[0m\x1b[?25h\x1b[?1049l";
const char kEnter[] = "\x1b[?1049h\x1b[?25l\x1b[2J";

void RestoreNow() {
  if (g_raw.exchange(false)) {
    tcsetattr(STDIN_FILENO, TCSAFLUSH, &g_saved);
    ssize_t ignored = write(STDOUT_FILENO, kLeave, sizeof kLeave - 1);
    (void)ignored;
  }
}

void OnCrash(int sig) {
  RestoreNow();  // async-signal-safe: tcsetattr and write
  signal(sig, SIG_DFL);
  raise(sig);
}

void OnResize(int) { g_resized = true; }

// Ctrl-Z or SIGTSTP: the terminal as it was while stopped; raw again, and
// the screen redrawn (as after a resize), once continued.
void OnStop(int) {
  const int saved_errno = errno;
  const bool was_raw = g_raw.load();
  RestoreNow();
  signal(SIGTSTP, SIG_DFL);
  sigset_t tstp;  // blocked while its handler runs: unblocked, it stops us now
  sigemptyset(&tstp);
  sigaddset(&tstp, SIGTSTP);
  sigprocmask(SIG_UNBLOCK, &tstp, nullptr);
  raise(SIGTSTP);  // stops here until SIGCONT
  struct sigaction again;
  std::memset(&again, 0, sizeof again);
  again.sa_handler = OnStop;
  sigaction(SIGTSTP, &again, nullptr);
  if (was_raw) {
    tcsetattr(STDIN_FILENO, TCSAFLUSH, &g_raw_settings);
    ssize_t ignored = write(STDOUT_FILENO, kEnter, sizeof kEnter - 1);
    (void)ignored;
    g_raw = true;
  }
  g_resized = true;
  errno = saved_errno;
}

}  // namespace

Terminal::Terminal() {
  if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO))
    throw MediaError("the terminal view needs a terminal on stdin and stdout");
  if (tcgetattr(STDIN_FILENO, &g_saved) != 0)
    throw MediaError(std::string("cannot read the terminal's settings: ") + std::strerror(errno));
  InstallInterruptHandler();  // SIGINT, SIGTERM, SIGHUP: the loops stop, the destructor restores
  struct sigaction crash;
  std::memset(&crash, 0, sizeof crash);
  crash.sa_handler = OnCrash;
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(sig, &crash, nullptr);
  struct sigaction winch;
  std::memset(&winch, 0, sizeof winch);
  winch.sa_handler = OnResize;
  sigaction(SIGWINCH, &winch, nullptr);
  struct sigaction stop;
  std::memset(&stop, 0, sizeof stop);
  stop.sa_handler = OnStop;
  sigaction(SIGTSTP, &stop, nullptr);
  struct termios raw = g_saved;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO | ISIG | IEXTEN);
  raw.c_iflag &= ~static_cast<tcflag_t>(IXON | ICRNL | INLCR | ISTRIP | BRKINT);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  g_raw_settings = raw;
  if (tcsetattr(STDIN_FILENO, TCSAFLUSH, &raw) != 0)
    throw MediaError(std::string("cannot put the terminal in raw mode: ") + std::strerror(errno));
  g_raw = true;
  Write(kEnter);  // the alternate screen, no cursor
}

Terminal::~Terminal() { Restore(); }

void Terminal::Restore() {
  if (restored_) return;
  restored_ = true;
  RestoreNow();
  signal(SIGWINCH, SIG_DFL);
  signal(SIGTSTP, SIG_DFL);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) signal(sig, SIG_DFL);
}

TermSize Terminal::size() const {
  TermSize s;
  struct winsize w;
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0 && w.ws_row > 0) {
    s.cols = w.ws_col;
    s.rows = w.ws_row;
    s.width_px = w.ws_xpixel;
    s.height_px = w.ws_ypixel;
  }
  return s;
}

bool Terminal::TakeResize() { return g_resized.exchange(false); }

std::vector<Key> Terminal::ReadKeys(int timeout_ms) {
  std::vector<Key> keys;
  struct pollfd p = {STDIN_FILENO, POLLIN, 0};
  int r = poll(&p, 1, std::max(0, timeout_ms));
  if (r > 0 && (p.revents & POLLIN)) {
    char buf[256];
    ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
    if (n > 0) decoder_.Feed(buf, static_cast<size_t>(n), &keys);
    // A lone ESC with nothing behind it within 30 ms is the Escape key.
    if (n > 0 && buf[n - 1] == '\x1b') {
      struct pollfd q = {STDIN_FILENO, POLLIN, 0};
      if (poll(&q, 1, 30) > 0) {
        n = read(STDIN_FILENO, buf, sizeof buf);
        if (n > 0) decoder_.Feed(buf, static_cast<size_t>(n), &keys);
      } else {
        decoder_.Flush(&keys);
      }
    }
  } else if (r > 0 && (p.revents & (POLLHUP | POLLERR))) {
    keys.push_back("ctrl-d");  // the terminal went away
  }
  return keys;
}

void Terminal::Suspend() { raise(SIGTSTP); }

void Terminal::Write(const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = write(STDOUT_FILENO, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        struct pollfd p = {STDOUT_FILENO, POLLOUT, 0};
        poll(&p, 1, 100);
        continue;
      }
      return;  // the terminal is gone; nothing to draw on
    }
    done += static_cast<size_t>(n);
  }
}

std::string CursorHome() { return "\x1b[H"; }
std::string CursorTo(int row, int col) {
  return "\x1b[" + std::to_string(row) + ";" + std::to_string(col) + "H";
}
std::string ClearScreen() { return "\x1b[2J"; }
std::string ClearToEndOfLine() { return "\x1b[K"; }

std::string Sparkline(const std::vector<double>& values, int width) {
  static const char* kBars[] = {"▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
  std::string out;
  if (width <= 0 || values.empty()) return out;
  size_t first = values.size() > static_cast<size_t>(width) ? values.size() - width : 0;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = first; i < values.size(); ++i)
    if (std::isfinite(values[i])) lo = std::min(lo, values[i]), hi = std::max(hi, values[i]);
  for (size_t i = first; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      out += " ";
      continue;
    }
    int k = hi > lo ? static_cast<int>(std::lround((values[i] - lo) / (hi - lo) * 7.0)) : 0;
    out += kBars[std::clamp(k, 0, 7)];
  }
  return out;
}

}  // namespace agrl::media
