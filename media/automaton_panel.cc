#include <cmath>
#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>

#include "fsa/export.h"
#include "media/internal/parts.h"

namespace agrl::media::internal {

std::string PrettyFormula(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    bool word_start =
        i == 0 || !(std::isalnum(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '_');
    bool word_end = i + 1 == s.size() ||
                    !(std::isalnum(static_cast<unsigned char>(s[i + 1])) || s[i + 1] == '_');
    if (c == '&')
      out += "\u2227";
    else if (c == '|')
      out += "\u2228";
    else if (c == '!')
      out += "\u00AC";
    else if (c == '-' && i + 1 < s.size() && s[i + 1] == '>')
      out += "\u2192", ++i;
    else if (c == 'F' && word_start && word_end)
      out += "\u25C7";
    else if (c == 'X' && word_start && word_end)
      out += "\u25CB";
    else
      out += c;
  }
  return out;
}

Text::Text() {
  ft_ = cv::freetype::createFreeType2();
  const char* candidates[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                              "/usr/share/fonts/dejavu/DejaVuSans.ttf"};
  for (const char* c : candidates) {
    FILE* f = std::fopen(c, "rb");
    if (f == nullptr) continue;
    std::fclose(f);
    ft_->loadFontData(c, 0);
    return;
  }
  throw std::runtime_error("media: DejaVu Sans not found (Debian package fonts-dejavu-core)");
}

int Text::Put(cv::Mat& img, const std::string& text, cv::Point org, int height,
              cv::Scalar bgr) const {
  int baseline = 0;
  cv::Size sz = ft_->getTextSize(text, height, -1, &baseline);
  ft_->putText(img, text, cv::Point(org.x, org.y + sz.height), height, bgr, -1, cv::LINE_AA, true);
  return sz.width;
}

cv::Size Text::Measure(const std::string& text, int height) const {
  int baseline = 0;
  return ft_->getTextSize(text, height, -1, &baseline);
}

AutomatonPanel::AutomatonPanel(const fsa::Automaton& a) {
  for (const auto& st : a.states()) state_names_.push_back(st.name);
  num_edges_ = static_cast<int>(a.edges().size());
  table_ = static_cast<int>(a.states().size()) > kGraphStates || num_edges_ > kGraphEdges;
  if (table_) {
    compact_ = true;
    for (const auto& st : a.states())
      nodes_.push_back(Node{st.name, 0, 0, 0, 0, st.accepting, st.trap});
    for (const auto& ae : a.edges()) {
      Edge e{};
      e.from = ae.from;
      e.to = ae.to;
      e.label = a.GuardText(ae.guard);
      edges_.push_back(std::move(e));
    }
    return;
  }
  static std::mutex mu;  // graphviz keeps global state
  std::lock_guard<std::mutex> lock(mu);
  fsa::DotOptions o;
  compact_ = static_cast<int>(a.states().size()) > kCompactStates;
  o.edge_labels = !compact_;
  std::string dot = fsa::ToDot(a, o);
  // One graphviz context for the whole process, never freed: graphviz caches
  // font data across contexts, and freeing one leaves that cache dangling
  // (a use-after-free in textspan_size that ASan reports with a second context).
  static GVC_t* gvc = gvContext();
  Agraph_t* g = agmemread(dot.c_str());
  if (g == nullptr) throw std::runtime_error("media: graphviz cannot read the automaton");
  gvLayout(gvc, g, "dot");
  boxf bb = GD_bb(g);
  width_ = std::max(1.0, bb.UR.x - bb.LL.x);
  height_ = std::max(1.0, bb.UR.y - bb.LL.y);
  auto P = [&](pointf p) { return cv::Point2d(p.x - bb.LL.x, p.y - bb.LL.y); };
  std::map<std::string, int> index;
  for (Agnode_t* n = agfstnode(g); n != nullptr; n = agnxtnode(g, n)) {
    std::string name = agnameof(n);
    if (name == "__start") continue;
    Node node;
    node.name = name;
    cv::Point2d c = P(ND_coord(n));
    node.x = c.x;
    node.y = c.y;
    node.w = ND_width(n) * 72;
    node.h = ND_height(n) * 72;
    int id = -1;
    for (const auto& s : a.states())
      if (s.name == name) id = s.id;
    node.accepting = id >= 0 && a.states()[id].accepting;
    node.trap = id >= 0 && a.states()[id].trap;
    index[name] = static_cast<int>(nodes_.size());
    nodes_.push_back(node);
  }
  // Edges in the automaton's order, with the state ids of their ends.
  for (Agnode_t* n = agfstnode(g); n != nullptr; n = agnxtnode(g, n)) {
    for (Agedge_t* e = agfstout(g, n); e != nullptr; e = agnxtout(g, e)) {
      std::string tail = agnameof(agtail(e)), head = agnameof(aghead(e));
      Edge edge;
      edge.from = -1;
      edge.to = -1;
      for (const auto& s : a.states()) {
        if (s.name == tail) edge.from = s.id;
        if (s.name == head) edge.to = s.id;
      }
      splines* spl = ED_spl(e);
      edge.arrow = false;
      if (spl != nullptr && spl->size > 0) {
        const bezier& bz = spl->list[0];
        for (int i = 0; i < bz.size; ++i) edge.curve.push_back(P(bz.list[i]));
        if (bz.eflag) {
          edge.arrow = true;
          edge.tip = P(bz.ep);
        }
      }
      if (textlabel_t* l = ED_label(e)) {
        edge.label = l->text != nullptr ? l->text : "";
        edge.label_pos = P(l->pos);
      }
      if (compact_ && edge.from >= 0 && edge.to >= 0)
        for (const auto& ae : a.edges())
          if (ae.from == edge.from && ae.to == edge.to) edge.label = a.GuardText(ae.guard);
      edges_.push_back(std::move(edge));
    }
  }
  gvFreeLayout(gvc, g);
  agclose(g);
}

void AutomatonPanel::Draw(cv::Mat& img, cv::Rect area, int q, int from, int to,
                          const Text& text) const {
  if (table_) {
    DrawTable(img, area, q, from, to, text);
    return;
  }
  // Compact: the graph above, the guards out of q below it, one per line.
  std::vector<const Edge*> out;
  if (compact_) {
    for (const Edge& e : edges_)
      if (e.from == q && e.to != q) out.push_back(&e);
    int lines = std::min<int>(static_cast<int>(out.size()), std::max(1, area.height / 2 / 13));
    out.resize(static_cast<size_t>(lines));
    area.height -= lines * 13 + 4;
  }
  double scale = std::min(area.width / (width_ + 20), area.height / (height_ + 20));
  double ox = area.x + (area.width - width_ * scale) / 2,
         oy = area.y + (area.height - height_ * scale) / 2;
  auto map = [&](cv::Point2d p) {
    return cv::Point2d(ox + p.x * scale, oy + (height_ - p.y) * scale);  // y down
  };
  const int shift = 4;  // sub-pixel drawing
  auto fix = [&](cv::Point2d p) {
    return cv::Point(static_cast<int>(std::lround(p.x * 16)),
                     static_cast<int>(std::lround(p.y * 16)));
  };
  const cv::Scalar ink(60, 50, 40), hot(40, 40, 214), fill(69, 201, 246), trap_ink(140, 140, 140);
  int font = std::max(9, static_cast<int>(std::lround(11 * scale)));
  for (const Edge& e : edges_) {
    bool taken = e.from == from && e.to == to && from >= 0;
    bool leaving = compact_ && e.from == q && e.to != q;
    cv::Scalar c = taken      ? hot
                   : leaving  ? cv::Scalar(180, 110, 30)
                   : compact_ ? cv::Scalar(170, 165, 160)
                              : ink;
    int thick = taken ? std::max(2, static_cast<int>(std::lround(2.5 * scale))) : 1;
    std::vector<cv::Point> pts;
    // Cubic Bezier pieces p0 p1 p2 p3, p3 p4 p5 p6, ...
    for (size_t i = 0; i + 3 < e.curve.size(); i += 3) {
      for (int k = 0; k <= 12; ++k) {
        double t = k / 12.0, u = 1 - t;
        cv::Point2d p = u * u * u * e.curve[i] + 3 * u * u * t * e.curve[i + 1] +
                        3 * u * t * t * e.curve[i + 2] + t * t * t * e.curve[i + 3];
        pts.push_back(fix(map(p)));
      }
    }
    if (pts.size() >= 2) cv::polylines(img, pts, false, c, thick, cv::LINE_AA, shift);
    if (e.arrow && !e.curve.empty()) {
      cv::Point2d a = map(e.curve.back()), b = map(e.tip);
      cv::Point2d d = b - a;
      double len = std::hypot(d.x, d.y);
      if (len > 1e-6) {
        d /= len;
        cv::Point2d nrm(-d.y, d.x);
        double s = 7 * std::max(scale, 0.6);
        std::vector<cv::Point> tri = {fix(b), fix(b - d * s * 1.4 + nrm * s * 0.6),
                                      fix(b - d * s * 1.4 - nrm * s * 0.6)};
        cv::fillConvexPoly(img, tri, c, cv::LINE_AA, shift);
      }
    }
    if (!e.label.empty() && !compact_) {
      cv::Size sz = text.Measure(e.label, font);
      cv::Point2d p = map(e.label_pos);
      text.Put(img, e.label,
               cv::Point(static_cast<int>(p.x - sz.width / 2.0),
                         static_cast<int>(p.y - sz.height / 2.0)),
               font, c);
    }
  }
  for (const Node& n : nodes_) {
    cv::Point2d c = map(cv::Point2d(n.x, n.y));
    double r = std::min(n.w, n.h) / 2 * scale;
    bool current = q >= 0 && q < static_cast<int>(state_names_.size()) && n.name == state_names_[q];
    cv::Scalar line = n.trap ? trap_ink : ink;
    if (current)
      cv::circle(img, fix(c), static_cast<int>(r * 16), fill, cv::FILLED, cv::LINE_AA, shift);
    cv::circle(img, fix(c), static_cast<int>(r * 16), line, current ? 2 : 1, cv::LINE_AA, shift);
    if (n.accepting)
      cv::circle(img, fix(c), static_cast<int>((r - 4 * scale) * 16), line, 1, cv::LINE_AA, shift);
    cv::Size sz = text.Measure(n.name, font + 2);
    text.Put(
        img, n.name,
        cv::Point(static_cast<int>(c.x - sz.width / 2.0), static_cast<int>(c.y - sz.height / 2.0)),
        font + 2, line);
  }
  // The guards out of q, as "q -> q': guard".
  int y = area.y + area.height + 4;
  for (const Edge* e : out) {
    std::string s = state_names_[static_cast<size_t>(e->from)] + " \u2192 " +
                    state_names_[static_cast<size_t>(e->to)] + ": " + PrettyFormula(e->label);
    bool taken = e->from == from && e->to == to;
    text.Put(img, s, cv::Point(area.x + 4, y), 11, taken ? hot : cv::Scalar(180, 110, 30));
    y += 13;
  }
}

void AutomatonPanel::DrawTable(cv::Mat& img, cv::Rect area, int q, int from, int to,
                               const Text& text) const {
  const cv::Scalar ink(60, 50, 40), hot(40, 40, 214), leave(180, 110, 30), grey(140, 140, 140);
  int x = area.x + 6, y = area.y + 4;
  text.Put(img,
           std::to_string(nodes_.size()) + " states, " + std::to_string(num_edges_) +
               " edges: too many to draw",
           cv::Point(x, y), 12, grey);
  y += 18;
  if (q < 0 || q >= static_cast<int>(nodes_.size())) return;
  const Node& n = nodes_[static_cast<size_t>(q)];
  std::string name = n.name + (n.accepting ? "  (accepting)" : n.trap ? "  (trap)" : "");
  text.Put(img, name, cv::Point(x, y), 22, n.trap ? grey : ink);
  y += 30;
  int shown = 0, left = 0;
  for (const Edge& e : edges_) {
    if (e.from != q || e.to == q) continue;
    if (y + 13 > area.y + area.height - 13) {
      ++left;
      continue;
    }
    std::string s = n.name + " \u2192 " + state_names_[static_cast<size_t>(e.to)] + ": " +
                    PrettyFormula(e.label);
    bool taken = e.from == from && e.to == to;
    text.Put(img, s, cv::Point(x, y), 11, taken ? hot : leave);
    y += 13;
    ++shown;
  }
  if (left > 0) text.Put(img, "and " + std::to_string(left) + " more", cv::Point(x, y), 11, grey);
  if (shown == 0 && left == 0) text.Put(img, "no edge leaves it", cv::Point(x, y), 11, grey);
}

}  // namespace agrl::media::internal
