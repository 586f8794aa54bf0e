// The instruction set agrl was built for (AGRL_ARCH), checked before any
// other code runs: on a CPU without it agrl says so and exits, instead of
// dying of SIGILL somewhere in Eigen. This file alone is compiled for the
// baseline x86-64 (app/CMakeLists.txt), so the check itself runs anywhere.

#include <unistd.h>

#include <cstring>

namespace {

void Say(const char* s) {
  if (write(2, s, std::strlen(s)) < 0) return;
}

// Before every other static initializer (priority 101: the first one that
// is not the implementation's).
__attribute__((constructor(101))) void CheckInstructionSet() {
#if defined(__x86_64__) && defined(AGRL_MARCH)
  const char* level = AGRL_MARCH;
  __builtin_cpu_init();
  bool ok = true;
  if (std::strcmp(level, "x86-64-v4") == 0) ok = __builtin_cpu_supports("x86-64-v4");
  if (std::strcmp(level, "x86-64-v3") == 0) ok = __builtin_cpu_supports("x86-64-v3");
  if (std::strcmp(level, "x86-64-v2") == 0) ok = __builtin_cpu_supports("x86-64-v2");
  if (!ok) {
    Say("agrl: this build of agrl is for the instruction set ");
    Say(level);
    Say(", which this CPU lacks; use a build for a lower level (packages are built for "
        "x86-64-v3; AGRL_ARCH=none gives baseline x86-64), or build agrl on this machine\n");
    _exit(70);
  }
#endif
}

}  // namespace
