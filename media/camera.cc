// Cameras for any scene: the presets are the paper's views of its table;
// another scene gets them moved and scaled onto what it holds (the robot
// at home and every region), then pulled back until all of it is in view.

#include <algorithm>
#include <cmath>
#include <limits>

#include "media/media.h"

namespace agrl::media {
namespace {

// The paper's scene's frame box (assets/scenes/paper.yaml, Baxter at its
// home): the presets frame exactly this, and a scene whose box it is keeps
// them unchanged. A test checks these against the paper's world.
const Eigen::Vector3d kPaperLo(kPaperFrameLo[0], kPaperFrameLo[1], kPaperFrameLo[2]);
const Eigen::Vector3d kPaperHi(kPaperFrameHi[0], kPaperFrameHi[1], kPaperFrameHi[2]);

// Every corner of the box inside the view, `margin` (a fraction of the
// frame) from its edges.
bool InView(const render::Camera& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
            double margin) {
  const int w = 640, h = 480;  // the world view's 4:3
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p((k & 1 ? hi : lo).x(), (k & 2 ? hi : lo).y(), (k & 4 ? hi : lo).z());
    const Eigen::Vector2f px = render::ProjectToPixel(c, w, h, p.cast<float>());
    if (!(px.x() >= margin * w && px.x() <= (1 - margin) * w && px.y() >= margin * h &&
          px.y() <= (1 - margin) * h))
      return false;
  }
  return true;
}

}  // namespace

void FrameBox(const sim::World& world, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  auto add = [&](const Eigen::Vector3d& p) {
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  };
  for (const sim::RegionSpec& r : world.scene().regions) {
    const Eigen::Vector3d a = r.sampled ? r.sample_lo : r.at, b = r.sampled ? r.sample_hi : r.at;
    Eigen::Vector3d e = Eigen::Vector3d::Constant(r.BoundingRadius());
    if (r.shape == sim::RegionShape::kDisk) e.z() = 0;
    add(a - e);
    add(b + e);
  }
  if (const sim::RobotModel* m = world.model()) {
    // The robot at home: every vertex of its visual geometry.
    std::vector<double> q;
    world.Configuration(&q);
    const std::vector<int>& dofs = world.actuated_dofs();
    for (size_t k = 0; k < dofs.size() && k < world.home().size(); ++k)
      q[static_cast<size_t>(dofs[k])] = world.home()[k];
    std::vector<Eigen::Isometry3d> poses;
    sim::ForwardKinematics(*m, q.data(), world.base(), &poses);
    for (size_t l = 0; l < m->links.size(); ++l)
      for (const sim::Visual& v : m->links[l].visuals)
        for (const Eigen::Vector3f& p : v.shape.mesh.positions)
          add(poses[l] * (v.shape.origin * p.cast<double>()));
  } else {  // the point robot: the box it moves in
    const sim::RobotSpec& r = world.scene().robot;
    add(r.lower);
    add(r.upper);
  }
  if (!std::isfinite(lo->x())) *lo = *hi = Eigen::Vector3d::Zero();
}

render::Camera SceneCamera(const std::string& name, const sim::World& world) {
  const std::vector<sim::CameraSpec>& given = world.scene().cameras;
  const sim::CameraSpec* spec = nullptr;
  for (const sim::CameraSpec& c : given)
    if (c.name == name) spec = &c;
  const bool preset =
      std::find(CameraNames().begin(), CameraNames().end(), name) != CameraNames().end();
  if (!preset && spec == nullptr) {
    std::string list;
    for (const auto& n : CameraNames()) list += (list.empty() ? "" : ", ") + n;
    for (const sim::CameraSpec& c : given)
      if (std::find(CameraNames().begin(), CameraNames().end(), c.name) == CameraNames().end())
        list += ", " + c.name;
    throw MediaError("unknown camera '" + name + "' (expected one of: " + list + ")");
  }
  render::Camera c;
  if (preset) {
    c = NamedCamera(name);
    Eigen::Vector3d lo, hi;
    FrameBox(world, &lo, &hi);
    if (!((lo - kPaperLo).cwiseAbs().maxCoeff() < 1e-6 &&
          (hi - kPaperHi).cwiseAbs().maxCoeff() < 1e-6)) {
      // The paper's view moved and scaled from its box onto this one ...
      const Eigen::Vector3d c0 = 0.5 * (kPaperLo + kPaperHi), c1 = 0.5 * (lo + hi);
      const double s = std::max(0.05, (hi - lo).norm()) / (kPaperHi - kPaperLo).norm();
      const Eigen::Vector3d eye = c1 + s * (c.eye.cast<double>() - c0);
      const Eigen::Vector3d target = c1 + s * (c.target.cast<double>() - c0);
      c.eye = eye.cast<float>();
      c.target = target.cast<float>();
      c.near_plane = static_cast<float>(std::min(0.05, 0.05 * s));
      // ... then drawn back along its line of sight until all of it is in view.
      for (int i = 0; i < 40 && !InView(c, lo, hi, 0.03); ++i)
        c.eye = c.target + 1.08f * (c.eye - c.target);
    }
  }
  if (spec != nullptr) {
    if (spec->eye) c.eye = spec->eye->cast<float>();
    if (spec->target) c.target = spec->target->cast<float>();
    if (spec->up) c.up = spec->up->normalized().cast<float>();
    if (spec->fov) c.fov_y_degrees = static_cast<float>(*spec->fov);
  }
  return c;
}

}  // namespace agrl::media
