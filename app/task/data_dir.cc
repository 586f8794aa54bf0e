#include "app/task/data_dir.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/task/io.h"
#include "base/printable.h"

namespace agrl::task {

namespace fs = std::filesystem;

namespace {
std::string& DataDirOverride() {
  static std::string dir;
  return dir;
}
}  // namespace

void SetDataDir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(dir) / "presets.yaml", ec))
    throw InputError("error: " + base::Printable(dir) +
                     " is not agrl's data directory (expected presets.yaml, robots/, scenes/ and "
                     "tasks/ in it)");
  DataDirOverride() = fs::absolute(dir).lexically_normal().string();
}

std::string DataDir() {
  if (!DataDirOverride().empty()) return DataDirOverride();
  // Installed: <prefix>/share/agrl, and the executable is
  // <prefix>/libexec/agrl/agrl-full (or a program in <prefix>/bin). In the
  // build tree build/share/agrl links to the source's assets/, and every
  // executable there (agrl-full, the tests, the benchmarks) is one level
  // below build/.
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& prefix :
         {exe.parent_path().parent_path(), exe.parent_path().parent_path().parent_path()}) {
      const fs::path beside = (prefix / "share" / "agrl").lexically_normal();
      if (fs::is_regular_file(beside / "presets.yaml", ec)) return beside.string();
    }
  }
  const char* env = std::getenv("AGRL_DATA_DIR");
  if (env != nullptr && *env != '\0') {
    if (!fs::is_regular_file(fs::path(env) / "presets.yaml", ec))
      throw InputError("error: AGRL_DATA_DIR=" + std::string(env) +
                       " is not agrl's data directory (expected presets.yaml, robots/, scenes/ "
                       "and tasks/ in it)");
    return fs::absolute(env).lexically_normal().string();
  }
  throw InputError("error: agrl's data directory was not found: not at " +
                   (ec ? std::string("../share/agrl beside the executable")
                       : (exe.parent_path().parent_path() / "share" / "agrl").string()) +
                   ", and AGRL_DATA_DIR is not set; reinstall agrl, or set AGRL_DATA_DIR to the "
                   "directory that holds presets.yaml, robots/, scenes/ and tasks/");
}

std::string DataPath(const std::string& relative) { return DataDir() + "/" + relative; }

std::string ResolveTaskFile(const std::string& task) {
  std::error_code ec;
  const bool here = fs::exists(fs::symlink_status(task, ec));
  if (task.find('/') != std::string::npos || here || task.empty()) return task;
  const bool has_ext = task.ends_with(".yaml") || task.ends_with(".yml");
  const fs::path own = fs::path(DataDir()) / "tasks" / (has_ext ? task : task + ".yaml");
  if (fs::is_regular_file(own, ec)) return own.string();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(DataDir()) / "tasks", ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("error: task file '" + base::Printable(task) +
                       "' not found (a path, or one of agrl's tasks: " + list + ")",
                   ENOENT);
}

}  // namespace agrl::task
