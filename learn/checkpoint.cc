#include "learn/checkpoint.h"

#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "base/atomic_file.h"
#include "base/hdf5_image.h"
#include "base/printable.h"
#include "base/read_file.h"

namespace agrl::learn {
namespace {

constexpr long long kFormat = 3;  // 3: observation normaliser, counterfactual replay

struct H {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H() {
    if (id >= 0) close(id);
  }
};

// A failed HDF5 call while writing; SaveCheckpoint adds the path and the
// OS's reason.
struct WriteFailed {
  std::string what;
};
hid_t Must(hid_t id, const std::string& what) {
  if (id < 0) throw WriteFailed{what};
  return id;
}
void Must(herr_t status, const std::string& what) {
  if (status < 0) throw WriteFailed{what};
}

void Str(hid_t obj, const char* name, const std::string& v) {
  H type{Must(H5Tcopy(H5T_C_S1), "a string type"), H5Tclose};
  H5Tset_size(type.id, H5T_VARIABLE);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  H space{Must(H5Screate(H5S_SCALAR), "a dataspace"), H5Sclose};
  H a{Must(H5Acreate2(obj, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT),
           std::string("attribute ") + name),
      H5Aclose};
  const char* s = v.c_str();
  Must(H5Awrite(a.id, type.id, &s), std::string("attribute ") + name);
}
void Num(hid_t obj, const char* name, double v) {
  H space{Must(H5Screate(H5S_SCALAR), "a dataspace"), H5Sclose};
  H a{Must(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT),
           std::string("attribute ") + name),
      H5Aclose};
  Must(H5Awrite(a.id, H5T_NATIVE_DOUBLE, &v), std::string("attribute ") + name);
}
// Datasets without modification times (the same state gives the same
// bytes), each one chunk with a Fletcher-32 checksum (a flipped bit is an
// error at read time, naming the dataset).
hid_t Layout(int rank, const hsize_t* dims) {
  hid_t p = Must(H5Pcreate(H5P_DATASET_CREATE), "dataset properties");
  H5Pset_obj_track_times(p, false);
  bool empty = false;
  for (int i = 0; i < rank; ++i) empty = empty || dims[i] == 0;
  if (!empty) {
    H5Pset_chunk(p, rank, dims);
    H5Pset_fletcher32(p);
  }
  return p;
}

void Vec(hid_t f, const char* name, const Eigen::VectorXf& v) {
  hsize_t n = static_cast<hsize_t>(v.size());
  H space{Must(H5Screate_simple(1, &n, nullptr), "a dataspace"), H5Sclose};
  H dcpl{Layout(1, &n), H5Pclose};
  H d{Must(H5Dcreate2(f, name, H5T_IEEE_F32LE, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
           std::string("dataset ") + name),
      H5Dclose};
  if (n > 0)
    Must(H5Dwrite(d.id, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
         std::string("dataset ") + name);
}

template <typename M>
void WriteMatrix(hid_t f, const char* name, const M& m, hid_t file_type, hid_t mem_type) {
  hsize_t dims[2] = {static_cast<hsize_t>(m.cols()),
                     static_cast<hsize_t>(m.rows())};  // row-major: one row per column
  H space{Must(H5Screate_simple(2, dims, nullptr), "a dataspace"), H5Sclose};
  H dcpl{Layout(2, dims), H5Pclose};
  H d{Must(H5Dcreate2(f, name, file_type, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
           std::string("dataset ") + name),
      H5Dclose};
  if (m.size() > 0)
    Must(H5Dwrite(d.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data()),
         std::string("dataset ") + name);
}
void Mat(hid_t f, const char* name, const Eigen::MatrixXf& m) {
  WriteMatrix(f, name, m, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT);
}
void MatD(hid_t f, const char* name, const Eigen::MatrixXd& m) {
  WriteMatrix(f, name, m, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
// A 1-D dataset of any element type.
template <typename T>
void Values(hid_t f, const char* name, const std::vector<T>& v, hid_t file_type, hid_t mem_type) {
  hsize_t n = v.size();
  H space{Must(H5Screate_simple(1, &n, nullptr), "a dataspace"), H5Sclose};
  H dcpl{Layout(1, &n), H5Pclose};
  H d{Must(H5Dcreate2(f, name, file_type, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
           std::string("dataset ") + name),
      H5Dclose};
  if (n > 0)
    Must(H5Dwrite(d.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
         std::string("dataset ") + name);
}
void VecD(hid_t f, const char* name, const std::vector<double>& v) {
  Values(f, name, v, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
template <typename T>
std::string RngText(const T& rng) {
  std::ostringstream o;
  o << rng;
  return o.str();
}
template <typename T>
bool ParseRng(const std::string& s, T* rng) {
  std::istringstream i(s);
  i >> *rng;
  return !i.fail();
}

[[noreturn]] void Fail(const std::string& path, const std::string& what, int os_error = 0) {
  throw CheckpointError(path + ": error: " + what, os_error);
}

std::string ReadStr(const std::string& path, hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) Fail(path, std::string("missing attribute '") + name + "'");
  H a{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
  H type{H5Aget_type(a.id), H5Tclose};
  H mem{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(mem.id, H5T_VARIABLE);
  H5Tset_cset(mem.id, H5Tget_cset(type.id));
  char* s = nullptr;
  if (H5Aread(a.id, mem.id, &s) < 0)
    Fail(path, std::string("attribute '") + name + "' is not a string");
  std::string out = s ? s : "";
  H5free_memory(s);
  return out;
}
double ReadNum(const std::string& path, hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) Fail(path, std::string("missing attribute '") + name + "'");
  H a{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
  double v = 0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0)
    Fail(path, std::string("attribute '") + name + "' is not a number");
  return v;
}
void ReadVec(const std::string& path, hid_t f, const char* name, Eigen::VectorXf* v) {
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0)
    Fail(path, std::string("missing dataset '") + name + "'");
  H d{H5Dopen2(f, name, H5P_DEFAULT), H5Dclose};
  H space{H5Dget_space(d.id), H5Sclose};
  hsize_t n = 0;
  if (H5Sget_simple_extent_ndims(space.id) != 1)
    Fail(path, std::string("'") + name + "' is not 1-D");
  H5Sget_simple_extent_dims(space.id, &n, nullptr);
  if (static_cast<long>(n) != v->size())
    Fail(path, std::string("'") + name + "' has " + std::to_string(n) + " values, expected " +
                   std::to_string(v->size()) + " (a different network size?)");
  if (n > 0 && H5Dread(d.id, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v->data()) < 0)
    Fail(path, std::string("dataset '") + name +
                   "' cannot be read (a checksum mismatch: the file is corrupt)");
  if (!v->allFinite()) Fail(path, std::string("'") + name + "' has NaN or infinite values");
}

// rows < 0: the file's.
template <typename M>
void ReadMatrix(const std::string& path, hid_t f, const char* name, int rows, int cols,
                hid_t mem_type, M* m) {
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0)
    Fail(path, std::string("missing dataset '") + name + "'");
  H d{H5Dopen2(f, name, H5P_DEFAULT), H5Dclose};
  H space{H5Dget_space(d.id), H5Sclose};
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space.id) != 2)
    Fail(path, std::string("'") + name + "' is not 2-D");
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  if (rows < 0) rows = static_cast<int>(dims[1]);
  if (dims[0] != static_cast<hsize_t>(cols) || dims[1] != static_cast<hsize_t>(rows))
    Fail(path, std::string("'") + name + "' has the wrong shape");
  m->resize(rows, cols);
  if (m->size() > 0 && H5Dread(d.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, m->data()) < 0)
    Fail(path, std::string("dataset '") + name +
                   "' cannot be read (a checksum mismatch: the file is corrupt)");
}
void ReadMat(const std::string& path, hid_t f, const char* name, int rows, int cols,
             Eigen::MatrixXf* m) {
  ReadMatrix(path, f, name, rows, cols, H5T_NATIVE_FLOAT, m);
}
void ReadMatD(const std::string& path, hid_t f, const char* name, int rows, int cols,
              Eigen::MatrixXd* m) {
  ReadMatrix(path, f, name, rows, cols, H5T_NATIVE_DOUBLE, m);
}
// A 1-D dataset of any element type; `expected` values, or any number
// when it is kAnyLength.
constexpr size_t kAnyLength = static_cast<size_t>(-1);
template <typename T>
void ReadValues(const std::string& path, hid_t f, const char* name, size_t expected, hid_t mem_type,
                std::vector<T>* v) {
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0)
    Fail(path, std::string("missing dataset '") + name + "'");
  H d{H5Dopen2(f, name, H5P_DEFAULT), H5Dclose};
  H space{H5Dget_space(d.id), H5Sclose};
  hsize_t got = 0;
  if (H5Sget_simple_extent_ndims(space.id) != 1)
    Fail(path, std::string("'") + name + "' is not 1-D");
  H5Sget_simple_extent_dims(space.id, &got, nullptr);
  if (expected != kAnyLength && got != expected)
    Fail(path, std::string("'") + name + "' has " + std::to_string(got) + " values, expected " +
                   std::to_string(expected));
  const size_t n = got;
  v->resize(n);
  if (n > 0 && H5Dread(d.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v->data()) < 0)
    Fail(path, std::string("dataset '") + name +
                   "' cannot be read (a checksum mismatch: the file is corrupt)");
}
void ReadVecD(const std::string& path, hid_t f, const char* name, std::vector<double>* v) {
  ReadValues(path, f, name, kAnyLength, H5T_NATIVE_DOUBLE, v);
}

hid_t Open(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  int err = 0;
  if (const std::string why = base::RegularFileProblem(path, &err); !why.empty())
    Fail(path, err == ENOENT ? std::string("no such checkpoint") : "cannot read it: " + why, err);
  if (H5Fis_hdf5(path.c_str()) <= 0) Fail(path, "not an HDF5 file");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) Fail(path, "cannot open");
  return f;
}

CheckpointMeta Meta(const std::string& path, hid_t f) {
  if (static_cast<long long>(ReadNum(path, f, "agrl_checkpoint_format")) != kFormat)
    Fail(path, "unknown checkpoint format version");
  CheckpointMeta m;
  m.formula = ReadStr(path, f, "formula");
  m.env = ReadStr(path, f, "env");
  m.reward = ReadStr(path, f, "reward");
  m.config = ReadStr(path, f, "config");
  if (H5Aexists(f, "scene") > 0) m.scene = ReadStr(path, f, "scene");  // absent before scenes
  m.obs_size = static_cast<int>(ReadNum(path, f, "obs_size"));
  m.action_size = static_cast<int>(ReadNum(path, f, "action_size"));
  m.env_steps = static_cast<long long>(ReadNum(path, f, "env_steps"));
  m.episodes = static_cast<long long>(ReadNum(path, f, "episodes"));
  m.action_limit = ReadNum(path, f, "action_limit");
  return m;
}

}  // namespace

void SaveCheckpoint(const std::string& path, const Agent& a, const CheckpointMeta& m,
                    const TrainerSnapshot* t) {
  // A checkpoint is a state to go back to: never one with NaN weights.
  if (!a.finite())
    throw CheckpointError(
        path +
        ": error: not written: a network parameter is NaN or infinite (the previous "
        "checkpoint, if any, is unchanged)");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::string tmp = path + ".tmp." + std::to_string(getpid());  // the in-memory file's name
  hid_t fid = -1;
  std::vector<char> image;
  try {
    // The 1.8 format: checksums on the metadata (attributes included);
    // no creation times anywhere (the same run gives the same bytes).
    // Built in memory (HDF5's core driver, no backing store), then written
    // out by WriteFileBytes: every disk write is checked there, and HDF5
    // never holds a half-written file.
    H fapl{Must(H5Pcreate(H5P_FILE_ACCESS), "file properties"), H5Pclose};
    H5Pset_libver_bounds(fapl.id, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    H5Pset_fapl_core(fapl.id, 1 << 20, 0);
    H fcpl{Must(H5Pcreate(H5P_FILE_CREATE), "file properties"), H5Pclose};
    H5Pset_obj_track_times(fcpl.id, false);
    fid = Must(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.id, fapl.id), "the file");
    struct {
      hid_t id;
    } f{fid};
    Num(f.id, "agrl_checkpoint_format", kFormat);
    Str(f.id, "formula", m.formula);
    Str(f.id, "env", m.env);
    Str(f.id, "reward", m.reward);
    Str(f.id, "config", m.config);
    if (!m.scene.empty()) Str(f.id, "scene", m.scene);
    Num(f.id, "obs_size", m.obs_size);
    Num(f.id, "action_size", m.action_size);
    Num(f.id, "env_steps", static_cast<double>(m.env_steps));
    Num(f.id, "episodes", static_cast<double>(m.episodes));
    Num(f.id, "updates", static_cast<double>(a.updates()));
    Num(f.id, "action_limit", m.action_limit);
    Num(f.id, "adam_t_actor", static_cast<double>(a.actor_opt.t));
    Num(f.id, "adam_t_critic", static_cast<double>(a.critic_opt.t));
    Vec(f.id, "actor", a.actor.params());
    Vec(f.id, "critic", a.critic.params());
    Vec(f.id, "actor_target", a.actor_target.params());
    Vec(f.id, "critic_target", a.critic_target.params());
    Vec(f.id, "adam_actor_m", a.actor_opt.m);
    Vec(f.id, "adam_actor_v", a.actor_opt.v);
    Vec(f.id, "adam_critic_m", a.critic_opt.m);
    Vec(f.id, "adam_critic_v", a.critic_opt.v);
    Num(f.id, "adam_t_critic2", static_cast<double>(a.critic2_opt.t));
    Vec(f.id, "critic2", a.critic2.params());
    Vec(f.id, "critic2_target", a.critic2_target.params());
    Vec(f.id, "adam_critic2_m", a.critic2_opt.m);
    Vec(f.id, "adam_critic2_v", a.critic2_opt.v);
    Str(f.id, "agent_noise_rng", RngText(a.noise_rng));
    Num(f.id, "obs_norm_count", a.norm.count());
    VecD(f.id, "obs_norm_mean",
         std::vector<double>(a.norm.mean().data(), a.norm.mean().data() + a.norm.dims()));
    VecD(f.id, "obs_norm_m2",
         std::vector<double>(a.norm.m2().data(), a.norm.m2().data() + a.norm.dims()));
    if (t != nullptr) {
      H gcpl{Must(H5Pcreate(H5P_GROUP_CREATE), "group properties"), H5Pclose};
      H5Pset_obj_track_times(gcpl.id, false);
      H g{Must(H5Gcreate2(f.id, "trainer", H5P_DEFAULT, gcpl.id, H5P_DEFAULT), "group trainer"),
          H5Gclose};
      Str(g.id, "rng", t->rng);
      Num(g.id, "env_steps", static_cast<double>(t->env_steps));
      Num(g.id, "episodes", static_cast<double>(t->episodes));
      Num(g.id, "next_eval", static_cast<double>(t->next_eval));
      Num(g.id, "last_eval", static_cast<double>(t->last_eval));
      Num(g.id, "started", t->started ? 1 : 0);
      Num(g.id, "loss_critic", t->last.critic);
      Num(g.id, "loss_actor", t->last.actor);
      Num(g.id, "loss_bc", t->last.bc);
      Num(g.id, "replay_size", t->replay_size);
      Num(g.id, "replay_head", t->replay_head);
      Num(g.id, "max_priority", t->max_priority);
      Mat(g.id, "obs", t->obs);
      Mat(g.id, "next_obs", t->next_obs);
      Mat(g.id, "actions", t->actions);
      Vec(g.id, "rewards", t->rewards);
      Vec(g.id, "discount", t->discount);
      VecD(g.id, "priorities", t->priorities);
      Num(g.id, "crm", t->crm ? 1 : 0);
      if (t->crm) {
        MatD(g.id, "atom_rho", t->atom_rho);
        Values(g.id, "letters", t->letters, H5T_STD_U64LE, H5T_NATIVE_UINT64);
        Values(g.id, "own_q", t->own_q, H5T_STD_I32LE, H5T_NATIVE_INT32);
        Values(g.id, "flags", t->flags, H5T_STD_U8LE, H5T_NATIVE_UINT8);
      }
    }
    Must(H5Fflush(fid, H5F_SCOPE_GLOBAL), "the file (flushing)");
    ssize_t size = H5Fget_file_image(fid, nullptr, 0);
    if (size <= 0) throw WriteFailed{"the file image"};
    image.resize(static_cast<size_t>(size));
    if (H5Fget_file_image(fid, image.data(), image.size()) != size)
      throw WriteFailed{"the file image"};
    base::SealHdf5Image(image);
    hid_t closing = fid;
    fid = -1;
    Must(H5Fclose(closing), "the file (closing)");
  } catch (const WriteFailed& e) {
    if (fid >= 0) H5Fclose(fid);
    throw CheckpointError("cannot write " + base::Printable(path) + ": HDF5 could not build " +
                          e.what + "; the previous checkpoint, if any, is unchanged");
  }
  try {
    base::WriteFileBytes(path, image.data(), image.size());
  } catch (const base::WriteError& e) {
    throw CheckpointError(e.what());
  }
}

CheckpointMeta ReadCheckpointMeta(const std::string& path) {
  hid_t fid = Open(path);
  H f{fid, H5Fclose};
  return Meta(path, f.id);
}

void LoadCheckpoint(const std::string& path, Agent* a, CheckpointMeta* meta, bool policy_only) {
  hid_t fid = Open(path);
  H f{fid, H5Fclose};
  *meta = Meta(path, f.id);
  ReadVec(path, f.id, "actor", &a->actor.params());
  ReadVec(path, f.id, "actor_target", &a->actor_target.params());
  // The observation normaliser is part of the policy: its size is the file's.
  std::vector<double> mean, m2;
  ReadVecD(path, f.id, "obs_norm_mean", &mean);
  ReadVecD(path, f.id, "obs_norm_m2", &m2);
  const double count = ReadNum(path, f.id, "obs_norm_count");
  if (mean.size() != m2.size() || mean.size() > static_cast<size_t>(a->actor.in()) ||
      !std::isfinite(count) || count < 0)
    Fail(path, "the observation normaliser's sizes do not match the policy");
  a->norm = ObsNorm(static_cast<int>(mean.size()));
  a->norm.Restore(count,
                  Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<long>(mean.size())),
                  Eigen::Map<const Eigen::VectorXd>(m2.data(), static_cast<long>(m2.size())));
  if (policy_only) return;
  ReadVec(path, f.id, "critic", &a->critic.params());
  ReadVec(path, f.id, "critic_target", &a->critic_target.params());
  ReadVec(path, f.id, "adam_actor_m", &a->actor_opt.m);
  ReadVec(path, f.id, "adam_actor_v", &a->actor_opt.v);
  ReadVec(path, f.id, "adam_critic_m", &a->critic_opt.m);
  ReadVec(path, f.id, "adam_critic_v", &a->critic_opt.v);
  ReadVec(path, f.id, "critic2", &a->critic2.params());
  ReadVec(path, f.id, "critic2_target", &a->critic2_target.params());
  ReadVec(path, f.id, "adam_critic2_m", &a->critic2_opt.m);
  ReadVec(path, f.id, "adam_critic2_v", &a->critic2_opt.v);
  a->actor_opt.t = static_cast<long long>(ReadNum(path, f.id, "adam_t_actor"));
  a->critic_opt.t = static_cast<long long>(ReadNum(path, f.id, "adam_t_critic"));
  a->critic2_opt.t = static_cast<long long>(ReadNum(path, f.id, "adam_t_critic2"));
  a->updates_ = static_cast<long long>(ReadNum(path, f.id, "updates"));
  if (!ParseRng(ReadStr(path, f.id, "agent_noise_rng"), &a->noise_rng))
    Fail(path, "bad 'agent_noise_rng'");
}

void LoadTrainerSnapshot(const std::string& path, TrainerSnapshot* t) {
  hid_t fid = Open(path);
  H f{fid, H5Fclose};
  Meta(path, f.id);
  if (H5Lexists(f.id, "trainer", H5P_DEFAULT) <= 0)
    Fail(path, "no trainer state (a policy-only checkpoint cannot be resumed)");
  H g{H5Gopen2(f.id, "trainer", H5P_DEFAULT), H5Gclose};
  t->rng = ReadStr(path, g.id, "rng");
  std::mt19937_64 probe;
  if (!ParseRng(t->rng, &probe)) Fail(path, "bad trainer 'rng'");
  t->env_steps = static_cast<long long>(ReadNum(path, g.id, "env_steps"));
  t->episodes = static_cast<long long>(ReadNum(path, g.id, "episodes"));
  t->next_eval = static_cast<long long>(ReadNum(path, g.id, "next_eval"));
  t->last_eval = static_cast<long long>(ReadNum(path, g.id, "last_eval"));
  t->started = ReadNum(path, g.id, "started") != 0;
  t->last.critic = static_cast<float>(ReadNum(path, g.id, "loss_critic"));
  t->last.actor = static_cast<float>(ReadNum(path, g.id, "loss_actor"));
  t->last.bc = static_cast<float>(ReadNum(path, g.id, "loss_bc"));
  t->replay_size = static_cast<int>(ReadNum(path, g.id, "replay_size"));
  t->replay_head = static_cast<int>(ReadNum(path, g.id, "replay_head"));
  t->max_priority = ReadNum(path, g.id, "max_priority");
  if (t->replay_size < 0) Fail(path, "negative replay size");
  const int n = t->replay_size;
  t->crm = ReadNum(path, g.id, "crm") != 0;
  // Row counts are the file's; Trainer::Restore checks them against its buffers.
  ReadMat(path, g.id, "obs", -1, n, &t->obs);
  ReadMat(path, g.id, "next_obs", static_cast<int>(t->obs.rows()), n, &t->next_obs);
  ReadMat(path, g.id, "actions", -1, n, &t->actions);
  t->rewards.resize(t->crm ? 0 : n);
  t->discount.resize(t->crm ? 0 : n);
  ReadVec(path, g.id, "rewards", &t->rewards);
  ReadVec(path, g.id, "discount", &t->discount);
  ReadVecD(path, g.id, "priorities", &t->priorities);
  if (!t->priorities.empty() && t->priorities.size() != static_cast<size_t>(n))
    Fail(path, "'priorities' does not match the replay size");
  if (t->crm) {
    ReadMatD(path, g.id, "atom_rho", -1, n, &t->atom_rho);
    ReadValues(path, g.id, "letters", static_cast<size_t>(n), H5T_NATIVE_UINT64, &t->letters);
    ReadValues(path, g.id, "own_q", static_cast<size_t>(n), H5T_NATIVE_INT32, &t->own_q);
    ReadValues(path, g.id, "flags", static_cast<size_t>(n), H5T_NATIVE_UINT8, &t->flags);
  }
}

}  // namespace agrl::learn
