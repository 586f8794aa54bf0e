// agrl, the front: the command a user types. It runs `agrl fsa` (without
// --png), `agrl robustness`, `--help` and `--version` itself, linked
// against fsa and yaml-cpp alone, so that they start in milliseconds; every
// other command needs physics, rendering, video or HDF5 and is handed,
// arguments unchanged, to agrl-full (app/main.cc) by exec. agrl-full lies
// beside the front in the build tree and in AGRL_FULL_FROM_BINDIR (the
// libexec directory, relative to the front's) when installed.

#include <limits.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>

#include "app/cli_main.h"
#include "app/command_table.h"
#include "app/commands.h"

#ifndef AGRL_FULL_FROM_BINDIR
#define AGRL_FULL_FROM_BINDIR "../libexec/agrl/agrl-full"
#endif

namespace {

// The directory of this executable (not of argv[0], which a shell or a
// symlink may have given as anything).
std::string SelfDir() {
  char buf[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string path(buf, static_cast<size_t>(n));
  size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// Replaces this process with agrl-full, the same arguments; returns only
// when neither place holds it, saying where it looked.
[[noreturn]] void HandToFull(char** argv) {
  const std::string dir = SelfDir();
  const std::string candidates[] = {dir + "/agrl-full", dir + "/" AGRL_FULL_FROM_BINDIR};
  int err = ENOENT;
  for (const std::string& full : candidates) {
    execv(full.c_str(), argv);
    if (errno != ENOENT) err = errno;
  }
  std::cerr << "agrl: error: cannot start agrl-full, which runs '" << argv[1] << "' ("
            << std::strerror(err) << "); looked for " << candidates[0] << " and " << candidates[1]
            << ": reinstall agrl\n";
  _exit(1);
}

// The command line, for agrl-full when a command needs it.
char** g_argv = nullptr;

// `agrl fsa ... --png FILE`: the formula is parsed and its automaton built
// here, but drawing needs media's renderer, which only agrl-full has; it
// runs the whole command again (the DOT file, if any, is rewritten with the
// same bytes; nothing has been printed yet).
void PaintInFull(const agrl::fsa::Automaton&, const std::string&) { HandToFull(g_argv); }

}  // namespace

int main(int argc, char** argv) {
  g_argv = argv;
  if (argc >= 2) {
    const agrl::app::CommandInfo* c = agrl::app::FindCommand(argv[1]);
    if (c != nullptr && !c->light) HandToFull(argv);
  }
  CLI::App app{agrl::app::kDescription};
  app.require_subcommand(1);
  app.set_version_flag("--version", agrl::app::kVersion);
  agrl::app::RegisterFsaCommands(&app, &PaintInFull);
  // The other commands, for `agrl --help` (and the suggestions of a
  // misspelt one) only: a command line that names one never gets here.
  for (const agrl::app::CommandInfo& c : agrl::app::kCommands)
    if (!c.light) app.add_subcommand(c.name, c.description);
  return agrl::app::ParseAndRun(app, argc, argv);
}
