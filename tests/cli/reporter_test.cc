// The reporter: the libraries' words reach the command line's streams only
// through it, and its status line survives a note written while it is up.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/cli_main.h"
#include "base/report.h"

namespace agrl::app {
namespace {

class Recording final : public base::Reporter {
 public:
  void Result(std::string_view t) override { results.emplace_back(t); }
  void Note(std::string_view t) override { notes.emplace_back(t); }
  void Status(std::string_view l) override { status.emplace_back(l); }
  bool interactive() const override { return true; }
  std::vector<std::string> results, notes, status;
};

TEST(Reporter, TextGoesToTheInstalledReporterAsStreamsFormatIt) {
  Recording r;
  {
    base::ScopedReporter installed(&r);
    base::Out() << "wrote " << 3 << " demonstrations, success " << 0.25 << "\n";
    base::Note() << "note: " << 1e-7 << "\n";
    base::Report().Status("[#] 1/2");
  }
  base::Out() << "after the scope: dropped\n";  // the silent default again
  EXPECT_EQ(r.results, std::vector<std::string>{"wrote 3 demonstrations, success 0.25\n"});
  EXPECT_EQ(r.notes, std::vector<std::string>{"note: 1e-07\n"});
  EXPECT_EQ(r.status, std::vector<std::string>{"[#] 1/2"});
  EXPECT_FALSE(base::Report().interactive());
}

TEST(Reporter, TheCommandLinesRedrawsItsStatusLineBelowANote) {
  testing::internal::CaptureStderr();
  {
    CliReporter cli(true);
    cli.Status("[##] 1/2");
    cli.Note("wrote a.mp4\n");
    cli.Status("");
    cli.Status("");  // nothing up: nothing to clear
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "\r[##] 1/2\033[K\r\033[Kwrote a.mp4\n\r[##] 1/2\033[K\r\033[K");
}

TEST(Reporter, NoStatusLineWhereStderrIsNoTerminal) {
  testing::internal::CaptureStderr();
  {
    CliReporter cli(false);
    cli.Status("[##] 1/2");
    cli.Note("a note\n");
    cli.Status("");
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "a note\n");
}

}  // namespace
}  // namespace agrl::app
