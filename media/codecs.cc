// Loads libagrl_codecs.so (media/internal/codecs.h) the first time a video
// or an image is written or read.

#include "media/internal/codecs.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "base/printable.h"
#include "media/media.h"

namespace agrl::media::internal {
namespace {

namespace fs = std::filesystem;

// The file that holds this code: a shared object that links media (the
// Python module), else the executable.
fs::path ThisObject() {
  Dl_info info{};
  std::error_code ec;
  if (dladdr(reinterpret_cast<void*>(&LoadCodecs), &info) != 0 && info.dli_fname != nullptr) {
    const std::string name = info.dli_fname;
    if (name.find(".so") != std::string::npos) {
      fs::path p = fs::canonical(name, ec);
      if (!ec) return p;
    }
  }
  fs::path exe = fs::canonical("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

struct Loaded {
  const Codecs* codecs = nullptr;
  std::string error;
};

Loaded Open(const std::string& path) {
  Loaded l;
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    l.error = "cannot load the video and image codecs " + base::Printable(path) + ": " +
              (why ? why : "unknown error");
    return l;
  }
  using Entry = const Codecs* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, "agrl_codecs"));
  const Codecs* c = entry ? entry() : nullptr;
  if (c == nullptr || c->version != kCodecsVersion) {
    l.error = base::Printable(path) + " is not this agrl's codec plugin (expected version " +
              std::to_string(kCodecsVersion) + "): reinstall agrl";
    return l;
  }
  l.codecs = c;
  return l;
}

Loaded Find() {
  const char* env = std::getenv("AGRL_CODECS");
  if (env != nullptr && *env != '\0') return Open(env);
  const fs::path self = ThisObject();
  std::vector<std::string> looked;
  std::error_code ec;
  fs::path dir = self.parent_path();
  for (int up = 0; up <= 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
    const fs::path plugin = dir / "lib" / "agrl" / "libagrl_codecs.so";
    if (fs::is_regular_file(plugin, ec)) return Open(plugin.string());
    looked.push_back(plugin.parent_path().string());
    if (dir == dir.root_path()) break;
  }
  Loaded l;
  l.error = "the video and image codecs (libagrl_codecs.so) were not found in lib/agrl above " +
            base::Printable(self.string()) + " (looked in";
  for (const std::string& d : looked) l.error += " " + base::Printable(d);
  l.error += "): reinstall agrl, or set AGRL_CODECS to the plugin's path";
  return l;
}

}  // namespace

const Codecs& LoadCodecs() {
  static const Loaded loaded = Find();
  if (loaded.codecs == nullptr) throw MediaError(loaded.error);
  return *loaded.codecs;
}

}  // namespace agrl::media::internal
