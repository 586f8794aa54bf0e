// The quoting that keeps a name a name where the experiment writes it:
// gnuplot scripts and CSV files.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "app/experiment/internal/experiment.h"
#include "app/experiment/process.h"
#include "base/printable.h"
#include "tests/support/hostile.h"
#include "tests/support/run.h"

namespace agrl::experiment {
namespace {

namespace fs = std::filesystem;
using testing::Canary;
using testing::HostileNames;

// --- one quoting function for gnuplot -----------------------------------

// Every hostile string, given to gnuplot through GnuplotString, is printed
// back as its printable self; nothing in it runs.
TEST(Gnuplot, EveryStringStaysAString) {
  const fs::path dir = testing::TempDir();
  Canary canary(dir / "outside");
  std::vector<std::string> strings = HostileNames();
  for (const char* s : {"'", "''", "\\", "\\'", "@term", "`id`", "\r", "\x7f", "a'\n'b",
                        "'.system('touch PWNED').'", "\"; system(\"touch PWNED\"); \""})
    strings.push_back(s);
  std::string script = "set print '-'\n";
  for (const std::string& s : strings) script += "print " + internal::GnuplotString(s) + "\n";
  testing::WriteText((dir / "t.gp").string(), script);
  ProcessSpec spec;
  spec.argv = {"gnuplot", "t.gp"};
  spec.cwd = dir.string();
  spec.capture = true;
  std::string out;
  ASSERT_TRUE(RunProcess(spec, &out).ok()) << out;
  std::string expected;
  for (const std::string& s : strings) expected += base::Printable(s, 4096) + "\n";
  EXPECT_EQ(out, expected);
  EXPECT_FALSE(testing::Pwned(dir.string()));
  EXPECT_TRUE(canary.Untouched());
}

TEST(Gnuplot, CsvFieldsHoldNoSeparator) {
  EXPECT_EQ(internal::CsvField("a,b\nc"), "a\\x2cb\\nc");
  EXPECT_EQ(internal::CsvField("Task 1"), "Task 1");
}

}  // namespace
}  // namespace agrl::experiment
