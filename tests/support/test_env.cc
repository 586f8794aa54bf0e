// Linked into every test binary: the environment the tests expect, set
// before main.

#include <cstdlib>

namespace {
struct TestEnvironment {
  TestEnvironment() {
    // Software rendering with llvmpipe: deterministic frames (golden images).
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    setenv("AGRL_SOURCE_DIR", AGRL_TEST_SOURCE_DIR, 0);
    setenv("AGRL_BINARY", AGRL_TEST_BINARY, 0);
  }
} environment;
}  // namespace
