#pragma once
// media internals: the world as a render scene, the automaton panel, text.

#include <graphviz/gvc.h>

#include <opencv2/core.hpp>
#include <opencv2/freetype.hpp>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "render/renderer.h"
#include "sim/world.h"

namespace agrl::media::internal {

/// Uploads the world's meshes once; fills a render::Scene per frame.
class WorldScene {
 public:
  WorldScene(render::Renderer* renderer, const sim::World& world);
  void Fill(const sim::SceneState& state, render::Scene* scene) const;

 private:
  struct Part {
    int mesh;
    int link;  // -1: fixed in the world
    Eigen::Isometry3d local;
    render::Material material;
  };
  // A piece of a region's picture, placed relative to its centre.
  struct RegionPart {
    int mesh;
    int region;
    Eigen::Isometry3d local;
    Eigen::Vector3f scale;
    render::Material material;
    bool casts_shadow;
  };
  std::vector<Part> robot_, fixed_;
  std::vector<RegionPart> regions_;
  std::vector<uint8_t> fixed_links_;  // per link: never moves
  int point_mesh_ = -1;
};

/// DejaVu Sans through OpenCV's freetype module.
class Text {
 public:
  Text();
  /// Draws `text` (UTF-8) with its top-left at `org`; returns its width.
  int Put(cv::Mat& img, const std::string& text, cv::Point org, int height, cv::Scalar bgr) const;
  cv::Size Measure(const std::string& text, int height) const;

 private:
  cv::Ptr<cv::freetype::FreeType2> ft_;
};

/// The automaton laid out by graphviz once; drawn per frame with a state
/// filled and an edge highlighted.
class AutomatonPanel {
 public:
  explicit AutomatonPanel(const fsa::Automaton& a);
  void Draw(cv::Mat& img, cv::Rect area, int q, int from, int to, const Text& text) const;

 private:
  void DrawTable(cv::Mat& img, cv::Rect area, int q, int from, int to, const Text& text) const;
  struct Node {
    std::string name;
    double x, y, w, h;  // points, y up
    bool accepting, trap;
  };
  struct Edge {
    int from, to;
    std::vector<cv::Point2d> curve;  // points, y up
    bool arrow;
    cv::Point2d tip;
    std::string label;
    cv::Point2d label_pos;
  };
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::vector<std::string> state_names_;  // by automaton state id
  double width_ = 1, height_ = 1;         // bounding box, points
  // More than kCompactStates states (task 1 has 4): laid out without labels; only the
  // guards of the edges that leave the current state are drawn, beside
  // the graph, in the edges' colours.
  static constexpr int kCompactStates = 4;
  bool compact_ = false;
  // Beyond these sizes a picture of the graph is unreadable in a panel, and graphviz's
  // layout grows to minutes (256 states, 6,561 edges: 48 s): the panel then
  // lists the current state and the guards that leave it, and never calls
  // graphviz. A fixed size rule rather than a time limit, so the picture
  // does not depend on the machine's speed.
  static constexpr int kGraphStates = 16, kGraphEdges = 40;
  bool table_ = false;
  int num_edges_ = 0;
};

/// "F (red & F green)" with the paper's symbols: "◇ (red ∧ ◇ green)".
std::string PrettyFormula(const std::string& ascii);

}  // namespace agrl::media::internal
