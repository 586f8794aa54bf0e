#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "base/atomic_file.h"
#include "base/printable.h"
#include "media/internal/codecs.h"
#include "media/internal/parts.h"
#include "media/media.h"

namespace agrl::media {

const std::vector<std::string>& CameraNames() {
  static const std::vector<std::string> names = {"iso", "front", "side", "top"};
  return names;
}

render::Camera NamedCamera(const std::string& name) {
  render::Camera c;
  if (name == "iso") return c;
  if (name == "front") {
    c.eye = {2.2f, 0.12f, 0.75f};
    c.target = {0.55f, 0.12f, 0.12f};  // 0.1 cut the top of Baxter's shoulder by a pixel
    return c;
  }
  if (name == "side") {
    c.eye = {0.65f, -1.9f, 0.7f};
    c.target = {0.6f, 0.12f, 0.1f};
    return c;
  }
  if (name == "top") {
    c.eye = {0.62f, 0.12f, 2.3f};
    c.target = {0.62f, 0.12f, 0.0f};
    c.up = {1, 0, 0};
    return c;
  }
  std::string list;
  for (const auto& n : CameraNames()) list += (list.empty() ? "" : ", ") + n;
  throw MediaError("unknown camera '" + name + "' (expected one of: " + list + ")");
}

void ParseSize(const std::string& text, int* w, int* h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X'))
    throw MediaError("size '" + text + "' is not WIDTHxHEIGHT, e.g. 960x480");
  if (a <= 0 || b <= 0 || a > 4096 || b > 4096 || a % 2 || b % 2)
    throw MediaError("size '" + text + "': width and height must be even and in 2..4096 (H.264)");
  *w = a;
  *h = b;
}

namespace {

cv::Mat AsMat(render::Image& img) {
  return cv::Mat(img.height, img.width, CV_8UC3, img.rgb.data());
}

std::string Fixed(double v, int digits = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

struct Recorder::Impl {
  RecorderOptions o;
  const fsa::Automaton& automaton;
  int view_w = 0;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<internal::WorldScene> world_scene;
  internal::AutomatonPanel panel;
  internal::Text text;
  render::Camera camera;
  render::Scene scene;
  render::Image view;
  const internal::Codecs* codecs = nullptr;
  void* writer = nullptr;  // the codecs' H.264 writer, while a video is open
  std::string path, tmp;
  int frames = 0;
  std::vector<double> rewards;
  std::vector<std::pair<render::Image, StepInfo>> strip;
  std::string formula;

  Impl(const sim::World& world, const fsa::Automaton& a, const RecorderOptions& opt)
      : o(opt), automaton(a), panel(a) {
    if (o.width <= 0 || o.height <= 0 || o.width % 2 || o.height % 2)
      throw MediaError("frame size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                       " is invalid: width and height must be even and positive");
    camera = SceneCamera(o.camera, world);
    view_w = std::min(o.width, static_cast<int>(std::lround(o.height * 4.0 / 3.0)) / 2 * 2);
    render::RendererOptions ro;
    ro.width = view_w;
    ro.height = o.height;
    ro.samples = o.samples;
    ro.shadow_map = o.shadow_map;
    renderer = std::make_unique<render::Renderer>(ro);
    world_scene = std::make_unique<internal::WorldScene>(renderer.get(), world);
    formula = internal::PrettyFormula(a.formula().ToString());
  }

  void RenderView(const sim::World& world) {
    world_scene->Fill(world.Snapshot(), &scene);
    renderer->Render(scene, camera, &view);
  }

  // The side panel: formula, automaton, numbers, reward chart, predicate bars.
  void DrawPanel(cv::Mat& img, cv::Rect area, const StepInfo& info) {
    cv::rectangle(img, area, cv::Scalar(250, 248, 246), cv::FILLED);
    const cv::Scalar ink(40, 40, 40), soft(120, 120, 120);
    int x = area.x + 12, y = area.y + 10, w = area.width - 24;
    int h = area.height;
    int small = std::max(11, h / 36), big = std::max(13, h / 28);
    // The caption, a line each; a line that says why an episode failed in red.
    for (size_t from = 0; from < info.caption.size();) {
      size_t to = info.caption.find('\n', from);
      if (to == std::string::npos) to = info.caption.size();
      const std::string part = info.caption.substr(from, to - from);
      text.Put(img, part, cv::Point(x, y), small,
               part.rfind("failed:", 0) == 0 ? cv::Scalar(30, 30, 190) : soft);
      y += small + 6;
      from = to + 1;
    }
    // The formula, wrapped at spaces.
    std::string line, word;
    std::istringstream words(formula);
    std::vector<std::string> lines;
    while (words >> word) {
      std::string next = line.empty() ? word : line + " " + word;
      if (text.Measure(next, big).width > w && !line.empty()) {
        lines.push_back(line);
        line = word;
      } else {
        line = next;
      }
    }
    if (!line.empty()) lines.push_back(line);
    for (const auto& l : lines) {
      text.Put(img, l, cv::Point(x, y), big, ink);
      y += big + 4;
    }
    int graph_h = static_cast<int>(h * 0.38);
    panel.Draw(img, cv::Rect(area.x + 4, y, area.width - 8, graph_h), info.q, info.from, info.to,
               text);
    y += graph_h + 4;
    const auto& st = automaton.states()[info.q];
    std::string dq = automaton.GuardText(st.reward_guard);
    text.Put(img, "step " + std::to_string(info.step) + "    q = " + st.name, cv::Point(x, y), big,
             ink);
    y += big + 6;
    text.Put(img, "D_q = " + internal::PrettyFormula(dq), cv::Point(x, y), small, ink);
    y += small + 5;
    text.Put(img, "reward \u03C1(s, D_q) = " + Fixed(info.reward), cv::Point(x, y), small, ink);
    y += small + 5;
    text.Put(img, "robustness so far = " + Fixed(info.robustness), cv::Point(x, y), small, ink);
    y += small + 10;
    // Strip chart of the reward over the episode.
    int chart_h = static_cast<int>(h * 0.12);
    cv::Rect chart(x, y, w, chart_h);
    cv::rectangle(img, chart, cv::Scalar(235, 232, 228), cv::FILLED);
    double lo = -0.5, hi = 0.1;
    for (double r : rewards) lo = std::min(lo, r), hi = std::max(hi, r);
    auto cy = [&](double r) {
      return chart.y + static_cast<int>((hi - r) / (hi - lo) * (chart_h - 1));
    };
    cv::line(img, cv::Point(chart.x, cy(0)), cv::Point(chart.x + w - 1, cy(0)), soft, 1,
             cv::LINE_AA);
    size_t n = rewards.size();
    size_t span = std::max<size_t>(100, n);
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < n; ++i)
      pts.push_back(cv::Point(chart.x + static_cast<int>(i * (w - 1) / span), cy(rewards[i])));
    if (pts.size() >= 2) cv::polylines(img, pts, false, cv::Scalar(180, 100, 30), 2, cv::LINE_AA);
    text.Put(img, "reward", cv::Point(chart.x + 4, chart.y + 2), small - 2, soft);
    y += chart_h + 10;
    // Per-predicate bars: robustness of each atom (>= 0: inside its region).
    for (size_t i = 0; i < automaton.atom_names().size() && i < info.atom_rho.size(); ++i) {
      if (y + small > area.y + h - 4) break;
      double r = info.atom_rho[i];
      int label_w = w / 3;
      text.Put(img, automaton.atom_names()[i], cv::Point(x, y), small, ink);
      int bx = x + label_w, bw = w - label_w;
      int zero = bx + static_cast<int>(bw * 0.8);  // scale: -0.4 .. +0.1
      int end = bx + static_cast<int>(bw * std::clamp((r + 0.4) / 0.5, 0.0, 1.0));
      cv::rectangle(img, cv::Rect(bx, y + 2, bw, small - 2), cv::Scalar(235, 232, 228), cv::FILLED);
      cv::Scalar col = r >= 0 ? cv::Scalar(60, 170, 60) : cv::Scalar(70, 110, 220);
      cv::rectangle(img, cv::Rect(std::min(zero, end), y + 2, std::abs(end - zero) + 1, small - 2),
                    col, cv::FILLED);
      cv::line(img, cv::Point(zero, y), cv::Point(zero, y + small), ink, 1);
      y += small + 6;
    }
  }

  void Compose(const sim::World& world, const StepInfo& info, render::Image* out) {
    RenderView(world);
    out->width = o.width;
    out->height = o.height;
    out->rgb.assign(static_cast<size_t>(o.width) * o.height * 3, 0);
    cv::Mat frame = AsMat(*out);
    cv::Mat v = AsMat(view);
    cv::cvtColor(v, frame(cv::Rect(0, 0, view_w, o.height)), cv::COLOR_RGB2BGR);
    if (o.width > view_w) DrawPanel(frame, cv::Rect(view_w, 0, o.width - view_w, o.height), info);
    cv::cvtColor(frame, frame, cv::COLOR_BGR2RGB);
  }
};

Recorder::Recorder(const sim::World& world, const fsa::Automaton& a, const RecorderOptions& o)
    : impl_(std::make_unique<Impl>(world, a, o)) {}

Recorder::~Recorder() { Abort(); }

void Recorder::Begin(const std::string& path) {
  Impl& m = *impl_;
  Abort();
  namespace fs = std::filesystem;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec) || access(dir.c_str(), W_OK) != 0)
    throw MediaError("cannot write " + base::Printable(path) + ": directory " +
                     base::Printable(dir.string()) + " does not exist or is not writable");
  m.codecs = &internal::LoadCodecs();  // before anything is written
  m.path = path;
  base::RemoveStaleTemporaries(path);
  m.tmp = path + ".tmp." + std::to_string(getpid()) + ".mp4";
  {
    // The encoder opens the temporary by name: it is made here first,
    // exclusively and not through a link (a planted one is refused).
    std::string why;
    const int fd = base::CreateTemporary(m.tmp, &why);
    if (fd < 0) {
      m.tmp.clear();
      throw MediaError("cannot write " + base::Printable(path) + ": " + why);
    }
    ::close(fd);
  }
  errno = 0;
  m.writer = m.codecs->open_video(m.tmp, m.o.fps, m.o.width, m.o.height);
  if (m.writer == nullptr) {
    const int err = errno;  // a failed write of the header, or no encoder
    std::remove(m.tmp.c_str());
    if (err == ENOSPC || err == EIO || err == EDQUOT || err == EROFS || err == EACCES)
      throw MediaError("cannot write " + base::Printable(path) + ": " + std::strerror(err));
    throw MediaError("cannot write " + base::Printable(path) +
                     ": OpenCV has no H.264 (avc1) encoder through FFmpeg");
  }
  m.frames = 0;
  m.rewards.clear();
}

void Recorder::Frame(const sim::World& world, const StepInfo& info) {
  Impl& m = *impl_;
  m.rewards.push_back(info.reward);
  render::Image frame;
  m.Compose(world, info, &frame);
  cv::Mat rgb = AsMat(frame), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  m.codecs->write_video(m.writer, bgr.data, bgr.cols, bgr.rows);
  ++m.frames;
}

int Recorder::Finish() {
  Impl& m = *impl_;
  if (m.writer == nullptr) return 0;
  m.codecs->close_video(m.writer);
  m.writer = nullptr;
  const int err = errno;  // the encoder's last write error, if any (OpenCV does not report it)
  try {
    FastStart(m.tmp);
  } catch (const MediaError& e) {
    std::remove(m.tmp.c_str());
    m.tmp.clear();
    throw MediaError("cannot write " + m.path + ": " +
                     (err ? std::string(std::strerror(err)) + ": " : "") + e.what() +
                     "; the previous file, if any, is unchanged");
  }
  if (std::rename(m.tmp.c_str(), m.path.c_str()) != 0) {
    const int why = errno;
    std::remove(m.tmp.c_str());
    throw MediaError("cannot write " + m.path + ": " + std::strerror(why));
  }
  m.tmp.clear();
  return m.frames;
}

void Recorder::Abort() {
  Impl& m = *impl_;
  if (m.writer != nullptr) m.codecs->close_video(m.writer);
  m.writer = nullptr;
  if (!m.tmp.empty()) std::remove(m.tmp.c_str());
  m.tmp.clear();
}

render::Image Recorder::Compose(const sim::World& world, const StepInfo& info) {
  impl_->rewards.push_back(info.reward);
  render::Image out;
  impl_->Compose(world, info, &out);
  return out;
}

render::Image Recorder::Compose(const sim::World& world, const StepInfo& info,
                                std::span<const double> rewards) {
  impl_->rewards.assign(rewards.begin(), rewards.end());
  render::Image out;
  impl_->Compose(world, info, &out);
  return out;
}

render::Image Recorder::View(const sim::World& world) {
  impl_->RenderView(world);
  return impl_->view;
}

namespace {
render::Image DrawAutomaton(const internal::AutomatonPanel& panel, const internal::Text& text,
                            int width, int height, int q, int from, int to) {
  if (width <= 0 || height <= 0)
    throw MediaError("picture size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is invalid: expected positive width and height");
  render::Image img;
  img.width = width;
  img.height = height;
  img.rgb.assign(static_cast<size_t>(width) * height * 3, 255);
  cv::Mat m = AsMat(img);
  panel.Draw(m, cv::Rect(0, 0, width, height), q, from, to, text);
  cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
  return img;
}
}  // namespace

render::Image Recorder::AutomatonPicture(int width, int height, int q, int from, int to) {
  return DrawAutomaton(impl_->panel, impl_->text, width, height, q, from, to);
}

render::Image AutomatonImage(const fsa::Automaton& a, int width, int height, int q) {
  internal::AutomatonPanel panel(a);
  internal::Text text;
  return DrawAutomaton(panel, text, width, height, q, -1, -1);
}

void Recorder::AddFilmstripFrame(const sim::World& world, const StepInfo& info) {
  impl_->strip.push_back({View(world), info});
}

void Recorder::WriteFilmstrip(const std::string& path) {
  Impl& m = *impl_;
  if (m.strip.empty()) throw MediaError("filmstrip: no frames");
  const int tile_h = 240, tile_w = tile_h * m.view_w / m.o.height;
  const int label = 26, gap = 6;
  int n = static_cast<int>(m.strip.size());
  int graph_w = 360;
  int W = n * (tile_w + gap) + graph_w + gap, H = tile_h + label + gap * 2;
  render::Image out;
  out.width = W;
  out.height = H;
  out.rgb.assign(static_cast<size_t>(W) * H * 3, 255);
  cv::Mat canvas = AsMat(out);  // BGR while drawing
  for (int i = 0; i < n; ++i) {
    cv::Mat v = AsMat(m.strip[i].first), small;
    cv::resize(v, small, cv::Size(tile_w, tile_h), 0, 0, cv::INTER_AREA);
    cv::cvtColor(small, small, cv::COLOR_RGB2BGR);
    int x = gap + i * (tile_w + gap);
    small.copyTo(canvas(cv::Rect(x, gap, tile_w, tile_h)));
    const StepInfo& s = m.strip[i].second;
    m.text.Put(canvas, "t = " + std::to_string(s.step) + "   " + m.automaton.states()[s.q].name,
               cv::Point(x + 4, gap + tile_h + 4), 16, cv::Scalar(40, 40, 40));
  }
  const StepInfo& last = m.strip.back().second;
  m.panel.Draw(canvas, cv::Rect(W - graph_w - gap, gap, graph_w, tile_h + label), last.q, -1, -1,
               m.text);
  cv::cvtColor(canvas, canvas, cv::COLOR_BGR2RGB);
  WritePng(path, out);
  m.strip.clear();
}

}  // namespace agrl::media
