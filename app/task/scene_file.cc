#include "app/task/scene_file.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "app/task/data_dir.h"
#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/worlds.h"
#include "base/printable.h"

namespace agrl::task {
namespace {

namespace fs = std::filesystem;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  std::string Where(const YAML::Node& n) const {
    return base::Printable(file_) + ":" + std::to_string(n.Mark().line + 1) + ":" +
           std::to_string(n.Mark().column + 1);
  }
  [[noreturn]] void Fail(const YAML::Node& n, const std::string& what) const {
    throw InputError(Where(n) + ": error: " + what);
  }

  // Every key of `map` must be one of `keys`.
  void Keys(const YAML::Node& map, const std::string& what,
            const std::vector<std::string>& keys) const {
    if (!map.IsMap()) Fail(map, what + " must be a mapping");
    for (const auto& kv : map) {
      std::string k = kv.first.Scalar();
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        std::string list;
        for (const auto& v : keys) list += (list.empty() ? "" : ", ") + v;
        Fail(kv.first, "unknown key '" + base::Printable(k, 60) + "' in " + what +
                           " (expected one of: " + list + ")");
      }
    }
  }

  double Number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, key + ": expected a number");
    const std::string& s = n.Scalar();
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size())
      Fail(n, key + ": expected a number, got '" + base::Printable(s) + "'");
    if (!std::isfinite(v))
      Fail(n, key + ": expected a finite number, got '" + base::Printable(s) + "'");
    return v;
  }
  double Positive(const YAML::Node& n, const std::string& key) const {
    double v = Number(n, key);
    if (!(v > 0)) Fail(n, key + ": expected a positive number, got " + n.Scalar());
    return v;
  }
  double NonNegative(const YAML::Node& n, const std::string& key) const {
    double v = Number(n, key);
    if (v < 0) Fail(n, key + ": expected a number >= 0, got " + n.Scalar());
    return v;
  }
  int Integer(const YAML::Node& n, const std::string& key, int lo, int hi = 1000000000) const {
    double v = Number(n, key);
    if (v != std::floor(v))
      Fail(n, key + ": expected a whole number from " + std::to_string(lo) + " to " +
                  std::to_string(hi) + ", got " + base::Printable(n.Scalar()));
    if (v < lo || v > hi)
      Fail(n, key + ": " + base::Printable(n.Scalar()) + " is out of range: expected " +
                  std::to_string(lo) + " to " + std::to_string(hi));
    return static_cast<int>(v);
  }
  // A number in (lo, hi] (`open_lo`) or [lo, hi], `unit` after the figures.
  double Between(const YAML::Node& n, const std::string& key, double lo, double hi,
                 const std::string& unit, bool open_lo = true) const {
    double v = Number(n, key);
    if ((open_lo ? !(v > lo) : !(v >= lo)) || v > hi)
      Fail(n, key + ": " + base::Printable(n.Scalar()) + " is out of range: expected " +
                  (open_lo ? "more than " : "") + Figure(lo) + (open_lo ? " and up to " : " to ") +
                  Figure(hi) + (unit.empty() ? "" : " " + unit));
    return v;
  }
  static std::string Figure(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }
  bool Bool(const YAML::Node& n, const std::string& key) const {
    if (n.IsScalar()) {
      if (n.Scalar() == "true") return true;
      if (n.Scalar() == "false") return false;
    }
    Fail(n, key + ": expected true or false");
  }
  std::string String(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Scalar().empty()) Fail(n, key + ": expected a string");
    if (n.Scalar().find('\0') != std::string::npos)
      Fail(n, key + ": '" + base::Printable(n.Scalar(), 60) + "' holds a NUL byte");
    return n.Scalar();
  }
  std::vector<double> Numbers(const YAML::Node& n, const std::string& key, size_t lo,
                              size_t hi) const {
    std::string count =
        lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
    if (!n.IsSequence() || n.size() < lo || n.size() > hi)
      Fail(n, key + ": expected a list of " + count + " numbers, e.g. [" +
                  std::string(lo >= 3 ? "0, 0, 0" : "0, 0") + "]");
    std::vector<double> v;
    for (const auto& e : n) v.push_back(Number(e, key));
    return v;
  }
  Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& key) const {
    std::vector<double> v = Numbers(n, key, 3, 3);
    return {v[0], v[1], v[2]};
  }
  Eigen::Vector2d Range(const YAML::Node& n, const std::string& key) const {
    std::vector<double> v = Numbers(n, key, 2, 2);
    if (v[0] > v[1])
      Fail(n, key + ": expected [low, high] with low <= high, got [" + n[0].Scalar() + ", " +
                  n[1].Scalar() + "]");
    return {v[0], v[1]};
  }
  std::vector<std::string> Strings(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) Fail(n, key + ": expected a list of names");
    std::vector<std::string> v;
    for (const auto& e : n) v.push_back(String(e, key));
    return v;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// A colour: [r, g, b] linear in [0, 1], or "#rrggbb" (sRGB, as on the web).
Eigen::Vector3f Color(const Reader& in, const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    auto hex = [](char c) {
      if (c >= '0' && c <= '9') return c - '0';
      if (c >= 'a' && c <= 'f') return c - 'a' + 10;
      if (c >= 'A' && c <= 'F') return c - 'A' + 10;
      return -1;
    };
    bool ok = s.size() == 7 && s[0] == '#';
    for (size_t i = 1; ok && i < 7; ++i) ok = hex(s[i]) >= 0;
    if (!ok) in.Fail(n, "color: expected \"#rrggbb\" or [r, g, b] in [0, 1], got '" + s + "'");
    Eigen::Vector3f c;
    for (int k = 0; k < 3; ++k) {
      float srgb = static_cast<float>(hex(s[1 + 2 * k]) * 16 + hex(s[2 + 2 * k])) / 255.0f;
      c[k] = srgb <= 0.04045f ? srgb / 12.92f : std::pow((srgb + 0.055f) / 1.055f, 2.4f);
    }
    return c;
  }
  std::vector<double> v = in.Numbers(n, "color", 3, 3);
  for (size_t k = 0; k < 3; ++k)
    if (v[k] < 0 || v[k] > 1)
      in.Fail(n[k], "color: expected components in [0, 1] (linear RGB), got " + n[k].Scalar());
  return Eigen::Vector3d(v[0], v[1], v[2]).cast<float>();
}

std::string G(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

sim::RegionSpec ParseRegion(const Reader& in, const YAML::Node& n, const sim::SceneSpec& scene) {
  in.Keys(n, "a region", {"name", "shape", "radius", "size", "color", "at", "sample", "role"});
  sim::RegionSpec r;
  if (!n["name"])
    in.Fail(n, "a region needs a name, e.g. {name: red, shape: disk, at: [0.7, 0.1]}");
  r.name = in.String(n["name"], "name");
  // Names become features (dist_<name>, <name>_x) and predicates.
  static const std::set<std::string> reserved = {
      "F",     "G",       "X",      "U",          "R",      "W",     "M",   "true",
      "false", "gripper", "height", "eventually", "always", "until", "next"};
  if (!IsIdentifier(r.name))
    in.Fail(n["name"],
            "name: '" + base::Printable(r.name, 60) +
                "' is not a plain name (letters, digits and _, not starting with a digit)");
  if (reserved.count(r.name) || (r.name.size() > 1 && r.name[0] == 'j' &&
                                 r.name.find_first_not_of("0123456789", 1) == std::string::npos))
    in.Fail(n["name"],
            "name: '" + r.name + "' is reserved (an operator, a constant or a robot feature)");
  if (scene.FindRegion(r.name) >= 0)
    in.Fail(n["name"], "name: a second region named '" + r.name + "'");
  std::string shape = n["shape"] ? in.String(n["shape"], "shape") : "disk";
  if (shape == "disk") {
    r.shape = sim::RegionShape::kDisk;
  } else if (shape == "sphere") {
    r.shape = sim::RegionShape::kSphere;
  } else if (shape == "box") {
    r.shape = sim::RegionShape::kBox;
  } else {
    in.Fail(n["shape"], "shape: expected disk, sphere or box, got '" + shape + "'");
  }
  if (r.shape == sim::RegionShape::kBox) {
    if (n["radius"]) in.Fail(n["radius"], "radius: a box has a size [x, y, z], not a radius");
    if (!n["size"]) in.Fail(n, "region '" + r.name + "': a box needs size: [x, y, z] (m)");
    r.size = in.Vec3(n["size"], "size");
    for (int k = 0; k < 3; ++k)
      if (!(r.size[k] > 0)) in.Fail(n["size"], "size: expected positive extents (m)");
  } else {
    if (n["size"]) in.Fail(n["size"], "size: a " + shape + " has a radius, not a size");
    r.radius = n["radius"] ? in.Positive(n["radius"], "radius") : 0.05;
  }
  if (n["color"]) r.color = Color(in, n["color"]);
  if (n["role"]) {
    std::string role = in.String(n["role"], "role");
    if (role == "obstacle") {
      r.role = sim::RegionRole::kObstacle;
    } else if (role != "target") {
      in.Fail(n["role"], "role: expected target or obstacle, got '" + role + "'");
    }
  }
  const bool disk = r.shape == sim::RegionShape::kDisk;
  if (n["at"] && n["sample"])
    in.Fail(n["sample"], "region '" + r.name + "': give at or sample, not both");
  if (!n["at"] && !n["sample"])
    in.Fail(n, "region '" + r.name + "': needs at: [x, y" + std::string(disk ? "" : ", z") +
                   "] or sample: {x: [lo, hi], y: [lo, hi]" +
                   std::string(disk ? "" : ", z: [lo, hi]") + "}");
  if (n["at"]) {
    std::vector<double> at = in.Numbers(n["at"], "at", disk ? 2 : 3, 3);
    if (disk && at.size() == 3 && at[2] != 0)
      in.Fail(n["at"], "at: a disk lies on the table (z = 0)");
    r.at = Eigen::Vector3d(at[0], at[1], at.size() == 3 ? at[2] : 0.0);
  } else {
    const YAML::Node& s = n["sample"];
    in.Keys(s, "sample",
            disk ? std::vector<std::string>{"x", "y"} : std::vector<std::string>{"x", "y", "z"});
    if (!s["x"] || !s["y"] || (!disk && !s["z"]))
      in.Fail(s, std::string("sample: expected {x: [lo, hi], y: [lo, hi]") +
                     (disk ? "" : ", z: [lo, hi]") + "}");
    r.sampled = true;
    Eigen::Vector2d x = in.Range(s["x"], "sample.x"), y = in.Range(s["y"], "sample.y");
    Eigen::Vector2d z = disk ? Eigen::Vector2d::Zero() : in.Range(s["z"], "sample.z");
    r.sample_lo = Eigen::Vector3d(x[0], y[0], z[0]);
    r.sample_hi = Eigen::Vector3d(x[1], y[1], z[1]);
  }
  // On the table (disks) and above it (the rest).
  const sim::TableSpec& t = scene.table;
  Eigen::Vector3d lo = r.sampled ? r.sample_lo : r.at, hi = r.sampled ? r.sample_hi : r.at;
  const YAML::Node& where = n["at"] ? n["at"] : n["sample"];
  if (disk) {
    Eigen::Vector2d tlo = t.center - t.size / 2, thi = t.center + t.size / 2;
    if (lo.x() - r.radius < tlo.x() || hi.x() + r.radius > thi.x() || lo.y() - r.radius < tlo.y() ||
        hi.y() + r.radius > thi.y())
      in.Fail(where, "region '" + r.name +
                         "': the disk must lie on the table (its centre within x [" +
                         G(tlo.x() + r.radius) + ", " + G(thi.x() - r.radius) + "], y [" +
                         G(tlo.y() + r.radius) + ", " + G(thi.y() - r.radius) + "])");
  } else if (lo.z() < 0) {
    in.Fail(where, "region '" + r.name + "': below the table top (z < 0)");
  }
  return r;
}

}  // namespace

std::string PaperArmUrdf() { return DataPath("robots/baxter_arm/baxter_arm.urdf"); }

namespace {

// robot: for the point robot (`r` of type point).
sim::RobotSpec ParsePointRobot(const Reader& in, const YAML::Node& r,
                               const std::vector<std::string>& urdf_keys) {
  sim::RobotSpec rb;
  rb.type = sim::RobotSpec::Type::kPoint;
  for (const auto& k : urdf_keys)
    if (r[k])
      in.Fail(r[k], "robot." + k + ": the point robot has no " + k +
                        " (it takes max_speed, bounds, terminate_at_table)");
  if (r["max_speed"]) rb.max_speed = in.Positive(r["max_speed"], "robot.max_speed");
  if (const YAML::Node& b = r["bounds"]) {
    in.Keys(b, "robot.bounds", {"x", "y", "z"});
    for (int k = 0; k < 3; ++k) {
      const char* axis[] = {"x", "y", "z"};
      if (!b[axis[k]]) continue;
      Eigen::Vector2d v = in.Range(b[axis[k]], std::string("robot.bounds.") + axis[k]);
      rb.lower[k] = v[0];
      rb.upper[k] = v[1];
    }
    if (rb.lower.z() < 0) in.Fail(b, "robot.bounds.z: the point stays above the table (z >= 0)");
    if (rb.upper.z() < rb.min_start_height)
      in.Fail(b, "robot.bounds.z: the point starts at least " +
                     std::to_string(rb.min_start_height) + " m above the table");
  }
  if (r["terminate_at_table"])
    rb.terminate_at_table = in.Bool(r["terminate_at_table"], "robot.terminate_at_table");
  if (r["min_start_height"])
    rb.min_start_height =
        in.Between(r["min_start_height"], "robot.min_start_height", 0, 100, "m", false);
  return rb;
}

// robot: for a URDF robot; relative paths are relative to `base_dir`.
sim::RobotSpec ParseUrdfRobot(const Reader& in, const YAML::Node& r, const std::string& file,
                              const std::string& base_dir,
                              const std::vector<std::string>& point_keys) {
  auto rel = [&](const std::string& p) {
    return fs::path(p).is_absolute() ? p : (fs::path(base_dir) / p).string();
  };
  sim::RobotSpec rb;
  for (const auto& k : point_keys)
    if (r[k]) in.Fail(r[k], "robot." + k + ": only the point robot has " + k);
  if (!r["urdf"])
    in.Fail(r, "robot: type urdf needs urdf: FILE (relative to " + base::Printable(file) + ")");
  rb.urdf = rel(in.String(r["urdf"], "robot.urdf"));
  std::error_code ec;
  if (!fs::is_regular_file(rb.urdf, ec))
    in.Fail(r["urdf"], "robot.urdf: " + rb.urdf +
                           (fs::exists(rb.urdf, ec) ? " is not a file" : " does not exist"));
  if (r["urdf_hash"]) {
    std::string want = in.String(r["urdf_hash"], "robot.urdf_hash"), got = FileHash(rb.urdf);
    if (want != got)
      in.Fail(r["urdf_hash"], "robot.urdf_hash: " + rb.urdf +
                                  " has changed since it was recorded (recorded hash " + want +
                                  ", the file's now " + got + ")");
  }
  if (r["package_paths"])
    for (const auto& p : in.Strings(r["package_paths"], "robot.package_paths"))
      rb.package_paths.push_back(rel(p));
  if (r["tip"]) rb.tip = in.String(r["tip"], "robot.tip");
  if (r["tip_offset"]) rb.tip_offset = in.Vec3(r["tip_offset"], "robot.tip_offset");
  if (const YAML::Node& b = r["base"]) {
    in.Keys(b, "robot.base", {"xyz", "rpy"});
    Eigen::Vector3d xyz = b["xyz"] ? in.Vec3(b["xyz"], "robot.base.xyz") : Eigen::Vector3d::Zero();
    Eigen::Vector3d rpy = b["rpy"] ? in.Vec3(b["rpy"], "robot.base.rpy") : Eigen::Vector3d::Zero();
    rb.base = Eigen::Translation3d(xyz) * Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
  }
  if (r["joints"]) rb.joints = in.Strings(r["joints"], "robot.joints");
  if (r["colors"]) {
    rb.colors = in.String(r["colors"], "robot.colors");
    if (rb.colors != "urdf" && rb.colors != "meshes")
      in.Fail(r["colors"],
              "robot.colors: expected urdf (the URDF's materials) or meshes (the "
              "mesh files' own), got '" +
                  base::Printable(rb.colors, 60) + "'");
  }
  if (r["home"]) rb.home = in.Numbers(r["home"], "robot.home", 1, 64);
  if (!rb.joints.empty() && !rb.home.empty() && rb.joints.size() != rb.home.size())
    in.Fail(r["home"], "robot.home: " + std::to_string(rb.home.size()) + " values for " +
                           std::to_string(rb.joints.size()) + " joints");
  if (r["start_spread"])
    rb.start_spread = in.Between(r["start_spread"], "robot.start_spread", 0, 10, "rad", false);
  if (r["min_start_height"])
    rb.min_start_height =
        in.Between(r["min_start_height"], "robot.min_start_height", 0, 100, "m", false);
  if (r["max_joint_velocity"])
    rb.max_joint_velocity =
        in.Between(r["max_joint_velocity"], "robot.max_joint_velocity", 0, 100, "rad/s");
  if (r["physics_hz"])
    rb.physics_hz = in.Between(r["physics_hz"], "robot.physics_hz", 1, 10000, "Hz", false);
  if (r["solver_iterations"])
    rb.solver_iterations = in.Integer(r["solver_iterations"], "robot.solver_iterations", 1, 1000);
  if (r["motor_max_impulse"])
    rb.motor_max_impulse =
        in.Between(r["motor_max_impulse"], "robot.motor_max_impulse", 0, 1e6, "N s");
  return rb;
}

// robot: the point robot or a URDF robot, over the paper's arm.
void ParseRobot(const Reader& in, const YAML::Node& r, const std::string& file,
                const std::string& base_dir, sim::RobotSpec* robot) {
  in.Keys(
      r, "robot",
      {"type", "urdf", "package_paths", "colors", "tip", "tip_offset", "base", "joints", "home",
       "start_spread", "min_start_height", "max_joint_velocity", "physics_hz", "solver_iterations",
       "motor_max_impulse", "max_speed", "bounds", "terminate_at_table", "urdf_hash"});
  std::string type = r["type"] ? in.String(r["type"], "robot.type") : (r["urdf"] ? "urdf" : "");
  if (type.empty()) in.Fail(r, "robot: expected urdf: FILE or type: point");
  const std::vector<std::string> urdf_keys = {"urdf",
                                              "urdf_hash",
                                              "package_paths",
                                              "colors",
                                              "tip",
                                              "tip_offset",
                                              "base",
                                              "joints",
                                              "home",
                                              "start_spread",
                                              "max_joint_velocity",
                                              "physics_hz",
                                              "solver_iterations",
                                              "motor_max_impulse"};
  const std::vector<std::string> point_keys = {"max_speed", "bounds", "terminate_at_table"};
  if (type == "point")
    *robot = ParsePointRobot(in, r, urdf_keys);
  else if (type == "urdf")
    *robot = ParseUrdfRobot(in, r, file, base_dir, point_keys);
  else
    in.Fail(r["type"], "robot.type: expected urdf or point, got '" + type + "'");
}

// table: its size and centre.
void ParseTable(const Reader& in, const YAML::Node& t, sim::TableSpec* table) {
  in.Keys(t, "table", {"size", "center"});
  if (t["size"]) {
    std::vector<double> v = in.Numbers(t["size"], "table.size", 2, 2);
    if (!(v[0] > 0 && v[1] > 0)) in.Fail(t["size"], "table.size: expected positive extents (m)");
    table->size = Eigen::Vector2d(v[0], v[1]);
  }
  if (t["center"]) {
    std::vector<double> v = in.Numbers(t["center"], "table.center", 2, 2);
    table->center = Eigen::Vector2d(v[0], v[1]);
  }
}

// camera: views by name, presets changed or views of the scene's own.
std::vector<sim::CameraSpec> ParseCameras(const Reader& in, const YAML::Node& c) {
  std::vector<sim::CameraSpec> cameras;
  if (!c.IsMap())
    in.Fail(c,
            "camera: expected a mapping of views by name, e.g. {iso: {fov: 30}} or {close: {eye: "
            "[1.6, -0.8, 0.9], target: [0.6, 0.1, 0.1]}}");
  static const std::vector<std::string> presets = {"iso", "front", "side", "top"};
  for (const auto& kv : c) {
    sim::CameraSpec cs;
    cs.name = in.String(kv.first, "camera");
    if (!sim::IsViewName(cs.name))
      in.Fail(kv.first, "camera: '" + base::Printable(cs.name, 60) +
                            "' is not a view name (letters, digits, _ and -, at most 40)");
    for (const sim::CameraSpec& other : cameras)
      if (other.name == cs.name) in.Fail(kv.first, "camera: '" + cs.name + "' is given twice");
    const std::string key = "camera." + cs.name;
    const YAML::Node& v = kv.second;
    in.Keys(v, key, {"eye", "target", "up", "fov"});
    if (v["eye"]) cs.eye = in.Vec3(v["eye"], key + ".eye");
    if (v["target"]) cs.target = in.Vec3(v["target"], key + ".target");
    if (v["up"]) {
      cs.up = in.Vec3(v["up"], key + ".up");
      if (!(cs.up->norm() > 1e-9)) in.Fail(v["up"], key + ".up: expected a direction, not zero");
    }
    if (v["fov"]) cs.fov = in.Between(v["fov"], key + ".fov", 1, 170, "degrees");
    const bool preset = std::find(presets.begin(), presets.end(), cs.name) != presets.end();
    if (!preset && (!cs.eye || !cs.target))
      in.Fail(v, key +
                     ": a view of its own needs eye and target (or name one of iso, front, "
                     "side, top to change that view)");
    if (cs.eye && cs.target && !((*cs.eye - *cs.target).norm() > 1e-6))
      in.Fail(v, key + ": eye and target are the same point");
    cameras.push_back(std::move(cs));
  }
  return cameras;
}

// Every feature name once: regions "dist_p" and "p_x" would both make
// dist_p_x, a region "gripper" would make the gripper's own gripper_x.
void CheckFeatureNames(const Reader& in, const YAML::Node& regions, const sim::SceneSpec& s) {
  std::map<std::string, std::string> made;  // feature -> what makes it
  for (const char* n : {"gripper_x", "gripper_y", "gripper_z", "height"}) made[n] = "the world";
  for (size_t i = 0; i < s.regions.size(); ++i) {
    const std::string& name = s.regions[i].name;
    const std::string who = "region '" + base::Printable(name) + "'";
    for (const std::string& f : {"dist_" + name, name + "_x", name + "_y", name + "_z"}) {
      auto [it, fresh] = made.emplace(f, who);
      if (!fresh)
        in.Fail(regions[i], who + " makes the feature '" + base::Printable(f) + "', which " +
                                it->second +
                                " makes too; rename one of them (each region gives dist_NAME "
                                "and NAME_x, NAME_y, NAME_z)");
    }
  }
}

}  // namespace

sim::SceneSpec ParseScene(const YAML::Node& node, const std::string& file,
                          const std::string& base_dir) {
  Reader in(file);
  if (!node.IsMap()) in.Fail(node, "a scene must be a mapping with robot, table and regions");
  in.Keys(node, "the scene",
          {"robot", "table", "regions", "min_separation", "control_hz", "table_margin", "camera"});
  sim::SceneSpec s = sim::PaperScene(sim::RobotSpec::Type::kUrdf, PaperArmUrdf());
  s.source = file;
  s.regions.clear();
  if (const YAML::Node& r = node["robot"]) ParseRobot(in, r, file, base_dir, &s.robot);
  if (const YAML::Node& t = node["table"]) ParseTable(in, t, &s.table);
  if (const YAML::Node& c = node["camera"]) s.cameras = ParseCameras(in, c);
  if (node["min_separation"])
    s.min_separation = in.NonNegative(node["min_separation"], "min_separation");
  if (node["control_hz"])
    s.control_hz = in.Between(node["control_hz"], "control_hz", 1, 1000, "Hz", false);
  if (s.robot.type != sim::RobotSpec::Type::kPoint && s.robot.physics_hz < s.control_hz)
    in.Fail(node["control_hz"] ? node["control_hz"] : node,
            "control_hz " + Reader::Figure(s.control_hz) + " is above robot.physics_hz " +
                Reader::Figure(s.robot.physics_hz) +
                ": the physics must step at least once per control step");
  if (node["table_margin"]) s.table_margin = in.NonNegative(node["table_margin"], "table_margin");
  const YAML::Node& regions = node["regions"];
  if (!regions || !regions.IsSequence() || regions.size() == 0)
    in.Fail(regions ? regions : node,
            "regions: expected a list of regions, e.g. - {name: red, shape: disk, at: [0.7, 0.1]}");
  if (regions.size() > 48)
    in.Fail(regions, "regions: at most 48 regions (got " + std::to_string(regions.size()) + ")");
  for (const auto& r : regions) s.regions.push_back(ParseRegion(in, r, s));
  CheckFeatureNames(in, regions, s);
  // The point robot must be able to reach every region.
  if (s.robot.type == sim::RobotSpec::Type::kPoint) {
    for (size_t i = 0; i < s.regions.size(); ++i) {
      const sim::RegionSpec& r = s.regions[i];
      Eigen::Vector3d lo = r.sampled ? r.sample_lo : r.at, hi = r.sampled ? r.sample_hi : r.at;
      if ((lo.array() < s.robot.lower.array()).any() || (hi.array() > s.robot.upper.array()).any())
        in.Fail(regions[i], "region '" + r.name +
                                "' lies outside the point robot's bounds: it cannot be reached");
    }
  }
  return s;
}

sim::SceneSpec LoadSceneFile(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError(base::Printable(path) + ": error: a directory, expected a scene file (YAML)",
                     EISDIR);
  return ParseScene(ReadYaml(path), path, fs::path(path).parent_path().string());
}

std::string FileHash(const std::string& path) {
  std::string bytes = ReadFile(path);
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string SceneIdentity(const std::string& scene_yaml) {
  std::istringstream in(scene_yaml);
  std::string out;
  bool camera = false;  // inside the camera: block (rendering only)
  for (std::string line; std::getline(in, line);) {
    if (line == "camera:")
      camera = true;
    else if (!line.empty() && line[0] != ' ')
      camera = false;
    if (camera) continue;
    const size_t b = line.find_first_not_of(' ');
    if (b != std::string::npos &&
        (line.compare(b, 6, "urdf: ") == 0 || line.compare(b, 15, "package_paths: ") == 0 ||
         line.compare(b, 20, "# resolved scene of ") == 0))
      continue;
    out += line + "\n";
  }
  return out;
}

std::string SceneYaml(const sim::SceneSpec& s, const std::string& relative_to) {
  // Made by yaml-cpp's emitter: every name is a scalar it quotes as it needs,
  // every number reads back bit for bit (17 significant digits).
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  auto list = [&](std::initializer_list<double> v) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double x : v) e << x;
    e << YAML::EndSeq;
  };
  auto vec = [&](const auto& v) { list({double(v.x()), double(v.y()), double(v.z())}); };
  auto key = [&](const char* k) -> YAML::Emitter& { return e << YAML::Key << k << YAML::Value; };
  // Where a file is: relative to the recording's own directory when one is
  // given (a moved copy of both still reads), else absolute.
  auto place = [&](const std::string& path) {
    const fs::path abs = fs::absolute(path).lexically_normal();
    if (relative_to.empty()) return abs.string();
    return abs.lexically_relative(fs::absolute(relative_to).lexically_normal()).string();
  };
  const sim::RobotSpec& r = s.robot;
  e << YAML::BeginMap;
  key("robot") << YAML::BeginMap;
  if (r.type == sim::RobotSpec::Type::kPoint) {
    key("type") << "point";
    key("max_speed") << r.max_speed;
    key("bounds") << YAML::Flow << YAML::BeginMap;
    key("x"), list({r.lower.x(), r.upper.x()});
    key("y"), list({r.lower.y(), r.upper.y()});
    key("z"), list({r.lower.z(), r.upper.z()});
    e << YAML::EndMap;
    key("terminate_at_table") << r.terminate_at_table;
    key("min_start_height") << r.min_start_height;
  } else {
    key("urdf") << YAML::DoubleQuoted << place(r.urdf);
    key("urdf_hash") << YAML::DoubleQuoted << FileHash(r.urdf);
    if (!r.package_paths.empty()) {
      key("package_paths") << YAML::Flow << YAML::BeginSeq;
      for (const std::string& p : r.package_paths) e << YAML::DoubleQuoted << place(p);
      e << YAML::EndSeq;
    }
    const Eigen::Vector3d rpy = r.base.linear().eulerAngles(2, 1, 0);
    key("tip") << YAML::DoubleQuoted << r.tip;
    key("tip_offset"), vec(r.tip_offset);
    key("base") << YAML::Flow << YAML::BeginMap;
    key("xyz"), vec(r.base.translation());
    key("rpy"), list({rpy[2], rpy[1], rpy[0]});
    e << YAML::EndMap;
    if (!r.joints.empty()) {
      key("joints") << YAML::Flow << YAML::BeginSeq;
      for (const std::string& j : r.joints) e << YAML::DoubleQuoted << j;
      e << YAML::EndSeq;
    }
    if (!r.colors.empty()) key("colors") << r.colors;
    if (!r.home.empty()) key("home") << YAML::Flow << r.home;
    if (r.start_spread >= 0) key("start_spread") << r.start_spread;
    key("min_start_height") << r.min_start_height;
    key("max_joint_velocity") << r.max_joint_velocity;
    key("physics_hz") << r.physics_hz;
    key("solver_iterations") << r.solver_iterations;
    key("motor_max_impulse") << r.motor_max_impulse;
  }
  e << YAML::EndMap;
  key("table") << YAML::Flow << YAML::BeginMap;
  key("size"), list({s.table.size.x(), s.table.size.y()});
  key("center"), list({s.table.center.x(), s.table.center.y()});
  e << YAML::EndMap;
  key("regions") << YAML::BeginSeq;
  for (const sim::RegionSpec& g : s.regions) {
    e << YAML::Flow << YAML::BeginMap;
    key("name") << g.name;
    key("shape") << (g.shape == sim::RegionShape::kDisk     ? "disk"
                     : g.shape == sim::RegionShape::kSphere ? "sphere"
                                                            : "box");
    if (g.shape == sim::RegionShape::kBox) {
      key("size"), vec(g.size);
    } else {
      key("radius") << g.radius;
    }
    key("color"), vec(g.color);
    if (g.sampled) {
      key("sample") << YAML::Flow << YAML::BeginMap;
      key("x"), list({g.sample_lo.x(), g.sample_hi.x()});
      key("y"), list({g.sample_lo.y(), g.sample_hi.y()});
      if (g.shape != sim::RegionShape::kDisk) key("z"), list({g.sample_lo.z(), g.sample_hi.z()});
      e << YAML::EndMap;
    } else {
      key("at"), vec(g.at);
    }
    if (g.role == sim::RegionRole::kObstacle) key("role") << "obstacle";
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  key("min_separation") << s.min_separation;
  key("control_hz") << s.control_hz;
  key("table_margin") << s.table_margin;
  if (!s.cameras.empty()) {  // last: SceneIdentity leaves it out
    key("camera") << YAML::BeginMap;
    for (const sim::CameraSpec& c : s.cameras) {
      e << YAML::Key << c.name << YAML::Value << YAML::Flow << YAML::BeginMap;
      if (c.eye) key("eye"), vec(*c.eye);
      if (c.target) key("target"), vec(*c.target);
      if (c.up) key("up"), vec(*c.up);
      if (c.fov) key("fov") << *c.fov;
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  // The comment line holds the source escaped (Printable): no newline in it.
  return "# resolved scene of " + base::Printable(s.source) + "\n" + e.c_str() + "\n";
}

sim::SceneSpec WithEnv(sim::SceneSpec scene, const std::string& env) {
  if (env == "point" && scene.robot.type != sim::RobotSpec::Type::kPoint) {
    scene.robot = sim::RobotSpec();
    scene.robot.type = sim::RobotSpec::Type::kPoint;
  } else if (env == "arm" && scene.robot.type == sim::RobotSpec::Type::kPoint) {
    scene.robot = sim::PaperScene(sim::RobotSpec::Type::kUrdf, PaperArmUrdf()).robot;
  }
  return scene;
}

}  // namespace agrl::task
