#include "sim/demo_file.h"

#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "base/atomic_file.h"
#include "base/hdf5_image.h"
#include "base/printable.h"
#include "base/read_file.h"

namespace agrl::sim {
namespace {

constexpr int kFormatVersion = 1;

// An hid_t closed on scope exit with the right H5*close.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// HDF5 prints its own error stack by default; agrl reports its own messages.
void Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

[[noreturn]] void Fail(const std::string& path, const std::string& where, const std::string& what) {
  throw DemoFileError(path + ": error: " + (where.empty() ? "" : where + ": ") + what);
}

// A failed HDF5 call while writing: what failed; the caller adds the path
// and the OS's reason.
struct WriteFailed {
  std::string what;
};
hid_t Must(hid_t id, const std::string& what) {
  if (id < 0) throw WriteFailed{what};
  return id;
}
void Must(herr_t status, const char* what, const std::string& name) {
  if (status < 0) throw WriteFailed{std::string(what) + " " + name};
}

void WriteStringAttr(hid_t obj, const char* name, const std::string& value) {
  Handle type(Must(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(Must(H5Screate(H5S_SCALAR), "dataspace"), H5Sclose);
  Handle attr(Must(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   std::string("attribute ") + name),
              H5Aclose);
  const char* s = value.c_str();
  Must(H5Awrite(attr.get(), type.get(), &s), "attribute", name);
}

void WriteIntAttr(hid_t obj, const char* name, long long value) {
  Handle space(Must(H5Screate(H5S_SCALAR), "dataspace"), H5Sclose);
  Handle attr(Must(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   std::string("attribute ") + name),
              H5Aclose);
  Must(H5Awrite(attr.get(), H5T_NATIVE_LLONG, &value), "attribute", name);
}

// Datasets carry a Fletcher-32 checksum (one chunk each): a flipped bit is
// an error at read time, naming the dataset.
hid_t ChecksummedLayout(int rank, const hsize_t* dims) {
  hid_t p = Must(H5Pcreate(H5P_DATASET_CREATE), "dataset properties");
  H5Pset_obj_track_times(p, false);  // no creation times: the same demonstrations, the same bytes
  bool empty = false;
  for (int i = 0; i < rank; ++i) empty = empty || dims[i] == 0;
  if (!empty) {
    H5Pset_chunk(p, rank, dims);
    H5Pset_fletcher32(p);
  }
  return p;
}

hid_t Group(hid_t parent, const std::string& name) {
  Handle gcpl(Must(H5Pcreate(H5P_GROUP_CREATE), "group properties"), H5Pclose);
  H5Pset_obj_track_times(gcpl.get(), false);
  return Must(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
              "group " + name);
}

// Row-major rows x cols doubles (h5py sees rows x cols).
void WriteMatrix(hid_t group, const char* name, const Eigen::MatrixXd& m, bool as_vector = false) {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
  const int rank = as_vector ? 1 : 2;
  Handle space(Must(H5Screate_simple(rank, dims, nullptr), "dataspace"), H5Sclose);
  Handle dcpl(ChecksummedLayout(rank, dims), H5Pclose);
  Handle set(Must(H5Dcreate2(group, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                             H5P_DEFAULT),
                  std::string("dataset ") + name),
             H5Dclose);
  if (r.size() > 0)
    Must(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()), "dataset",
         name);
}

void WriteInts(hid_t group, const char* name, const std::vector<long long>& v) {
  hsize_t dims[1] = {v.size()};
  Handle space(Must(H5Screate_simple(1, dims, nullptr), "dataspace"), H5Sclose);
  Handle dcpl(ChecksummedLayout(1, dims), H5Pclose);
  Handle set(Must(H5Dcreate2(group, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                             H5P_DEFAULT),
                  std::string("dataset ") + name),
             H5Dclose);
  if (!v.empty())
    Must(H5Dwrite(set.get(), H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "dataset",
         name);
}

std::string JsonList(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
  return s + "]";
}

// Reading ------------------------------------------------------------------

struct Reader {
  std::string path;
  hid_t file;

  std::string StringAttr(hid_t obj, const char* name, const std::string& where) {
    if (H5Aexists(obj, name) <= 0)
      Fail(path, where, std::string("missing attribute '") + name + "'");
    Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    Handle type(H5Aget_type(attr.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING)
      Fail(path, where, std::string("attribute '") + name + "' is not a string");
    if (H5Tis_variable_str(type.get()) > 0) {
      Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mem.get(), H5T_VARIABLE);
      H5Tset_cset(mem.get(), H5Tget_cset(type.get()));  // ASCII and UTF-8 do not convert
      char* s = nullptr;
      if (H5Aread(attr.get(), mem.get(), &s) < 0)
        Fail(path, where, std::string("attribute '") + name + "' cannot be read as a string");
      std::string out = s != nullptr ? s : "";
      H5free_memory(s);
      return out;
    }
    size_t n = H5Tget_size(type.get());
    std::string out(n, '\0');
    H5Aread(attr.get(), type.get(), out.data());
    while (!out.empty() && out.back() == '\0') out.pop_back();
    return out;
  }

  long long IntAttr(hid_t obj, const char* name, const std::string& where) {
    if (H5Aexists(obj, name) <= 0)
      Fail(path, where, std::string("missing attribute '") + name + "'");
    Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    long long v = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_LLONG, &v) < 0)
      Fail(path, where, std::string("attribute '") + name + "' is not an integer");
    return v;
  }

  // A dataset as rows x cols (1-D as n x 1), with its shape checked.
  Eigen::MatrixXd Matrix(hid_t group, const std::string& gpath, const char* name, long rows,
                         long cols) {
    std::string where = gpath + "/" + name;
    if (H5Lexists(group, name, H5P_DEFAULT) <= 0) Fail(path, where, "missing dataset");
    Handle set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set.get()), H5Sclose);
    int rank = H5Sget_simple_extent_ndims(space.get());
    hsize_t dims[2] = {0, 1};
    if (rank < 1 || rank > 2) Fail(path, where, "expected a 1-D or 2-D dataset");
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    long r = static_cast<long>(dims[0]), c = rank == 2 ? static_cast<long>(dims[1]) : 1;
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
      Fail(path, where,
           "expected shape (" + (rows >= 0 ? std::to_string(rows) : std::string("N")) + ", " +
               (cols >= 0 ? std::to_string(cols) : std::string("k")) + "), found (" +
               std::to_string(r) + ", " + std::to_string(c) + ")");
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(r, c);
    if (r * c > 0 &&
        H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data()) < 0)
      Fail(path, where,
           "cannot read as numbers (a checksum mismatch: the file is corrupt, or not numbers)");
    for (long i = 0; i < r; ++i)
      for (long j = 0; j < c; ++j)
        if (!std::isfinite(m(i, j)))
          Fail(path, where,
               "value at [" + std::to_string(i) + "][" + std::to_string(j) + "] is " +
                   (std::isnan(m(i, j)) ? "NaN" : "infinite"));
    return m;
  }
};

}  // namespace

void WriteDemoFile(const std::string& path, const DemoFile& f) {
  Quiet();
  namespace fs = std::filesystem;
  fs::path dir = fs::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw DemoFileError("cannot write " + base::Printable(path) + ": directory " +
                        base::Printable(dir.string()) + " does not exist");
  std::string tmp = path + ".tmp." + std::to_string(getpid());  // the in-memory file's name
  hid_t fid = -1;
  std::vector<char> image;
  try {
    // The 1.8 file format: checksums on every piece of metadata (object
    // headers and their attributes) too.
    // Built in memory (HDF5's core driver, no backing store), then written
    // out by WriteFileBytes: every disk write is checked there, and HDF5
    // never holds a half-written file.
    Handle fapl(Must(H5Pcreate(H5P_FILE_ACCESS), "file properties"), H5Pclose);
    H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    H5Pset_fapl_core(fapl.get(), 1 << 20, 0);
    Handle fcpl(Must(H5Pcreate(H5P_FILE_CREATE), "file properties"), H5Pclose);
    H5Pset_obj_track_times(fcpl.get(), false);
    fid = Must(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), "the file");
    Handle data(Group(fid, "data"), H5Gclose);
    long long total = 0;
    for (const DemoRecord& d : f.demos) total += d.length();
    WriteIntAttr(data.get(), "total", total);
    WriteStringAttr(data.get(), "env_args", f.env_args);
    if (!f.scene.empty()) WriteStringAttr(data.get(), "agrl_scene", f.scene);
    WriteStringAttr(data.get(), "formula", f.formula);
    WriteStringAttr(data.get(), "predicates", f.predicates);
    WriteStringAttr(data.get(), "env", f.env);
    std::string keys = "[";
    for (size_t i = 0; i < f.obs_keys.size(); ++i)
      keys += (i ? ", " : "") + std::string("[\"") + f.obs_keys[i].name + "\", " +
              std::to_string(f.obs_keys[i].size) + "]";
    WriteStringAttr(data.get(), "obs_keys", keys + "]");
    WriteStringAttr(data.get(), "feature_names", JsonList(f.feature_names));
    WriteIntAttr(data.get(), "agrl_format", kFormatVersion);
    for (size_t i = 0; i < f.demos.size(); ++i) {
      const DemoRecord& d = f.demos[i];
      const int n = d.length();
      std::string name = "demo_" + std::to_string(i);
      Handle g(Group(data.get(), name), H5Gclose);
      WriteIntAttr(g.get(), "num_samples", n);
      for (const char* which : {"obs", "next_obs"}) {
        Handle og(Group(g.get(), which), H5Gclose);
        int col = 0;
        int first = std::string(which) == "obs" ? 0 : 1;
        for (const ObsKey& k : f.obs_keys) {
          WriteMatrix(og.get(), k.name.c_str(), d.observations.block(first, col, n, k.size));
          col += k.size;
        }
      }
      WriteMatrix(g.get(), "actions", d.actions);
      WriteMatrix(g.get(), "states", d.states.topRows(n));
      WriteMatrix(g.get(), "final_state", d.states.bottomRows(1));
      WriteMatrix(g.get(), "rewards", d.rewards, true);
      std::vector<long long> dones(static_cast<size_t>(n), 0);
      if (n > 0) dones.back() = 1;
      WriteInts(g.get(), "dones", dones);
      WriteMatrix(g.get(), "features", d.features);
      std::vector<long long> q(d.q.data(), d.q.data() + d.q.size());
      WriteInts(g.get(), "q", q);
      {
        Handle set(Must(H5Dopen2(g.get(), "features", H5P_DEFAULT), "dataset features"), H5Dclose);
        WriteStringAttr(set.get(), "names", JsonList(f.feature_names));
      }
    }
    Must(H5Fflush(fid, H5F_SCOPE_GLOBAL), "flushing", "the file");
    ssize_t size = H5Fget_file_image(fid, nullptr, 0);
    if (size <= 0) throw WriteFailed{"the file image"};
    image.resize(static_cast<size_t>(size));
    if (H5Fget_file_image(fid, image.data(), image.size()) != size)
      throw WriteFailed{"the file image"};
    base::SealHdf5Image(image);
    hid_t closing = fid;
    fid = -1;
    Must(H5Fclose(closing), "closing", "the file");
  } catch (const WriteFailed& e) {
    if (fid >= 0) H5Fclose(fid);
    throw DemoFileError("cannot write " + base::Printable(path) + ": HDF5 could not build " +
                        e.what + "; the previous file, if any, is unchanged");
  }
  try {
    base::WriteFileBytes(path, image.data(), image.size());
  } catch (const base::WriteError& e) {
    throw DemoFileError(e.what());
  }
}

namespace {

// Minimal parsing of the JSON we write: [["name", 3], ...] and ["a", "b"].
std::vector<std::string> ParseStrings(const std::string& s) {
  std::vector<std::string> out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '"') continue;
    size_t j = s.find('"', i + 1);
    if (j == std::string::npos) break;
    out.push_back(s.substr(i + 1, j - i - 1));
    i = j;
  }
  return out;
}

std::vector<ObsKey> ParseObsKeys(const std::string& s, const std::string& path) {
  std::vector<ObsKey> keys;
  size_t i = 0;
  while ((i = s.find('"', i)) != std::string::npos) {
    size_t j = s.find('"', i + 1);
    size_t comma = s.find(',', j);
    if (j == std::string::npos || comma == std::string::npos)
      Fail(path, "/data", "attribute 'obs_keys' is malformed: " + s);
    keys.push_back(ObsKey{s.substr(i + 1, j - i - 1), std::atoi(s.c_str() + comma + 1)});
    if (keys.back().size <= 0) Fail(path, "/data", "attribute 'obs_keys' has a bad size: " + s);
    i = s.find(']', comma);
    if (i == std::string::npos) break;
  }
  return keys;
}

}  // namespace

DemoFile ReadDemoFile(const std::string& path) {
  Quiet();
  int err = 0;
  if (const std::string why = base::RegularFileProblem(path, &err); !why.empty())
    throw DemoFileError(
        base::Printable(path) +
            ": error: " + (err == ENOENT ? std::string("no such file") : "cannot read it: " + why),
        err);
  if (H5Fis_hdf5(path.c_str()) <= 0) throw DemoFileError(path + ": error: not an HDF5 file");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw DemoFileError(path + ": error: cannot open");
  Reader rd{path, file.get()};
  if (H5Lexists(file.get(), "data", H5P_DEFAULT) <= 0) Fail(path, "", "missing group /data");
  Handle data(H5Gopen2(file.get(), "data", H5P_DEFAULT), H5Gclose);
  DemoFile f;
  f.env_args = rd.StringAttr(data.get(), "env_args", "/data");
  f.formula = rd.StringAttr(data.get(), "formula", "/data");
  f.predicates = rd.StringAttr(data.get(), "predicates", "/data");
  f.env = rd.StringAttr(data.get(), "env", "/data");
  f.obs_keys = ParseObsKeys(rd.StringAttr(data.get(), "obs_keys", "/data"), path);
  f.feature_names = ParseStrings(rd.StringAttr(data.get(), "feature_names", "/data"));
  long long total = rd.IntAttr(data.get(), "total", "/data");
  if (f.env != "arm" && f.env != "point")
    Fail(path, "/data", "attribute 'env' is '" + f.env + "', expected arm or point");
  // Sizes from the observation groups: the robot's (joint_pos: n joints;
  // gripper_pos: the point) and one <region>_rel per region.
  // A state is the observation (the robot, then the regions) plus, on the
  // arm, the joint velocities, and the step.
  long joints = 0;
  for (const ObsKey& k : f.obs_keys)
    if (k.name == "joint_pos") joints = k.size;
  if (f.env == "arm" && joints < 1)
    Fail(path, "/data", "obs_keys has no joint_pos group (an arm's joints)");
  int obs_size = 0;
  for (const ObsKey& k : f.obs_keys) obs_size += k.size;
  const long action_size = f.env == "arm" ? joints : 3;
  const long state_size = obs_size + (f.env == "arm" ? joints : 0) + 1;
  if (H5Aexists(data.get(), "agrl_scene") > 0)
    f.scene = rd.StringAttr(data.get(), "agrl_scene", "/data");
  long long seen = 0;
  for (int i = 0;; ++i) {
    std::string name = "demo_" + std::to_string(i);
    if (H5Lexists(data.get(), name.c_str(), H5P_DEFAULT) <= 0) break;
    std::string gp = "/data/" + name;
    Handle g(H5Gopen2(data.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
    long n = static_cast<long>(rd.IntAttr(g.get(), "num_samples", gp));
    if (n < 1) Fail(path, gp, "num_samples is " + std::to_string(n) + ", expected at least 1");
    DemoRecord d;
    d.actions = rd.Matrix(g.get(), gp, "actions", n, action_size);
    Eigen::MatrixXd states = rd.Matrix(g.get(), gp, "states", n, state_size);
    Eigen::MatrixXd final_state = rd.Matrix(g.get(), gp, "final_state", 1, states.cols());
    d.states.resize(n + 1, states.cols());
    d.states << states, final_state;
    d.rewards = rd.Matrix(g.get(), gp, "rewards", n, 1).col(0);
    rd.Matrix(g.get(), gp, "dones", n, 1);
    d.features =
        rd.Matrix(g.get(), gp, "features", n + 1, static_cast<long>(f.feature_names.size()));
    d.q = rd.Matrix(g.get(), gp, "q", n + 1, 1).col(0).cast<int>();
    d.observations.resize(n + 1, obs_size);
    for (const char* which : {"obs", "next_obs"}) {
      std::string op = gp + "/" + which;
      if (H5Lexists(g.get(), which, H5P_DEFAULT) <= 0) Fail(path, op, "missing group");
      Handle og(H5Gopen2(g.get(), which, H5P_DEFAULT), H5Gclose);
      int col = 0;
      for (const ObsKey& k : f.obs_keys) {
        Eigen::MatrixXd part = rd.Matrix(og.get(), op, k.name.c_str(), n, k.size);
        if (std::string(which) == "obs") {
          d.observations.block(0, col, n, k.size) = part;
        } else {
          d.observations.block(n, col, 1, k.size) = part.bottomRows(1);
        }
        col += k.size;
      }
    }
    seen += n;
    f.demos.push_back(std::move(d));
  }
  if (f.demos.empty())
    Fail(path, "/data", "no demonstrations (expected groups demo_0, demo_1, ...)");
  if (seen != total)
    Fail(path, "/data",
         "attribute 'total' is " + std::to_string(total) + " but the demonstrations have " +
             std::to_string(seen) + " samples");
  return f;
}

}  // namespace agrl::sim
