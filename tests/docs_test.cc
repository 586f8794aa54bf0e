// The documentation as a newcomer reads it: every link in README.md,
// CONTRIBUTING.md, bench/README.md and docs/*.md leads to a file of the
// repository (none points outside it); the README stays a front door (at
// most 200 lines); and the files its "first task" shows whole are the
// shipped ones, byte for byte.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/run.h"

namespace agrl::testing {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Documents() {
  std::vector<fs::path> docs = {Src("README.md"), Src("CONTRIBUTING.md"), Src("bench/README.md")};
  for (const auto& e : fs::directory_iterator(Src("docs")))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  return docs;
}

TEST(Docs, EveryLinkLeadsToAFileOfTheRepository) {
  const std::regex link(R"(\]\(([^)\s]+)\))");
  int links = 0;
  for (const fs::path& doc : Documents()) {
    const std::string text = Slurp(doc.string());
    ASSERT_FALSE(text.empty()) << doc;
    for (std::sregex_iterator it(text.begin(), text.end(), link), end; it != end; ++it) {
      std::string target = (*it)[1].str();
      ++links;
      EXPECT_EQ(target.find("://"), std::string::npos)
          << doc << " points outside the repository: " << target;
      if (target.find("://") != std::string::npos || target[0] == '#') continue;
      target = target.substr(0, target.find('#'));
      const fs::path file = (doc.parent_path() / target).lexically_normal();
      EXPECT_TRUE(fs::exists(file)) << doc << ": " << target << " does not exist";
      EXPECT_EQ(fs::relative(file, SourceDir()).string().rfind("..", 0), std::string::npos)
          << doc << ": " << target << " is outside the repository";
    }
  }
  EXPECT_GT(links, 50);
}

TEST(Docs, TheReadmeIsAFrontDoor) {
  const std::string readme = Slurp(Src("README.md"));
  EXPECT_LE(std::count(readme.begin(), readme.end(), '\n'), 200);
  for (const char* part :
       {"## The two commands", "## Your first task in five steps", "## The commands",
        "## Documentation", "bash scripts/main.sh", "bash scripts/test.sh"})
    EXPECT_NE(readme.find(part), std::string::npos) << part;
}

// The scene and the task of the first task appear whole, in a yaml block
// that follows the line naming the file.
TEST(Docs, TheFirstTaskShowsTheShippedFilesWhole) {
  const std::string readme = Slurp(Src("README.md"));
  for (const char* file : {"assets/scenes/desk5.yaml", "assets/tasks/desk5_task1.yaml"}) {
    const size_t named = readme.find(std::string("`") + file + "`");
    ASSERT_NE(named, std::string::npos) << file;
    const size_t open = readme.find("```yaml\n", named);
    ASSERT_NE(open, std::string::npos) << file;
    const size_t close = readme.find("```\n", open + 8);
    ASSERT_NE(close, std::string::npos) << file;
    EXPECT_EQ(readme.substr(open + 8, close - open - 8), Slurp(Src(file))) << file;
  }
}

}  // namespace
}  // namespace agrl::testing
