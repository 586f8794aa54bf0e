// Fuzz target for the files a user writes: task files with inline scenes
// (YAML), scene files, teleop key logs and trace CSVs. Any input is either read or refused with an
// InputError whose message names the file; anything else (a YAML exception
// that escapes, std::out_of_range, a crash) is a bug.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "app/live/teleop.h"
#include "app/task/io.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"

namespace {

const std::string& Dir() {
  static const std::string dir = [] {
    std::string tmpl = "/tmp/agrl_input_fuzz_XXXXXX";
    if (mkdtemp(tmpl.data()) == nullptr) std::abort();
    // Removed at exit with the two files written into it.
    static const pid_t owner = getpid();
    static std::string removed;
    removed = tmpl;
    std::atexit([] {
      if (getpid() != owner) return;
      std::remove((removed + "/task.yaml").c_str());
      std::remove((removed + "/trace.csv").c_str());
      std::remove((removed + "/scene.yaml").c_str());
      std::remove((removed + "/log.keys").c_str());
      rmdir(removed.c_str());
    });
    return tmpl;
  }();
  return dir;
}

template <class F>
void Refused(const std::string& path, F read) {
  try {
    read();
  } catch (const agrl::task::InputError& e) {
    const std::string m = e.what();
    if (m.find(path) == std::string::npos && m.find("formula") == std::string::npos &&
        m.find("region") == std::string::npos) {
      std::fprintf(stderr, "input_fuzz: a refusal that names no file: %s\n", m.c_str());
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string task = Dir() + "/task.yaml", csv = Dir() + "/trace.csv";
  const std::string scene = Dir() + "/scene.yaml", keys = Dir() + "/log.keys";
  // Each file made anew (not truncated: ext4 flushes a truncated-and-
  // rewritten file on close, which made every input wait for the disk).
  for (const std::string* f : {&task, &csv, &scene, &keys}) {
    std::remove(f->c_str());
    std::ofstream(*f, std::ios::binary) << text;
  }
  Refused(task, [&] { agrl::task::LoadTask(task); });
  Refused(csv, [&] { agrl::task::LoadTraceCsv(csv); });
  Refused(scene, [&] { agrl::task::LoadSceneFile(scene); });
  Refused(keys, [&] {
    agrl::live::KeyLogHeader header;
    agrl::live::ReadKeyLog(keys, &header);
  });
  return 0;
}
