// agrl render | replay | filmstrip: their options; the work is
// agrl::task's (app/task/recording.h), the terminal view agrl::live's.

#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli_checks.h"
#include "app/command_table.h"
#include "app/commands.h"
#include "app/live/replay_view.h"
#include "app/media_support.h"
#include "app/task/io.h"
#include "app/task_option.h"

namespace agrl::app {

using task::InputError;
using task::RecorderFlags;
using task::RunFilmstrip;
using task::RunRenderFrame;
using task::RunReplay;

void AddRecorderFlags(CLI::App* cmd, RecorderFlags* flags) {
  cmd->add_option("--size", flags->size, "frame size WxH (the world view is the left 4:3)");
  cmd->add_option("--camera", flags->camera,
                  "iso, front, side, top (framed for the scene) or a view the scene file names");
  cmd->add_option("--fps", flags->fps, "frames per second")->check(CLI::Range(1, 240));
}

void RegisterMediaCommands(CLI::App* app) {
  struct ReplayArgs {
    std::string file, out, view;
    int demo = 0;
    bool all = false;
    RecorderFlags flags;
  };
  auto r = std::make_shared<ReplayArgs>();
  CLI::App* replay = app->add_subcommand("replay", Describe("replay"));
  replay->add_option("demos", r->file, "demo file (.h5)")->required();
  auto* demo_opt = replay->add_option("--demo", r->demo, "which demonstration (0-based)");
  replay->add_flag("--all", r->all, "every demonstration, one after another")->excludes(demo_opt);
  auto* out = replay->add_option("--out", r->out, "output .mp4");
  replay
      ->add_option("--view", r->view,
                   "play in the terminal instead: terminal (detected), kitty, sixel, iterm, "
                   "symbols or symbols-256")
      ->excludes(out);
  AddRecorderFlags(replay, &r->flags);
  replay->callback([r] {
    if (!r->view.empty())
      return live::RunReplayTerminal(r->file, r->demo, r->view == "terminal" ? "auto" : r->view);
    if (r->out.empty())
      throw InputError("error: replay: --out FILE.mp4 or --view terminal is required");
    RunReplay(r->file, r->demo, r->all, r->out, r->flags);
  });

  auto f = std::make_shared<ReplayArgs>();
  CLI::App* strip = app->add_subcommand("filmstrip", Describe("filmstrip"));
  strip->add_option("demos", f->file, "demo file (.h5)")->required();
  strip->add_option("--demo", f->demo, "which demonstration (0-based)");
  strip->add_option("--out", f->out, "output .png")->required();
  AddRecorderFlags(strip, &f->flags);
  strip->callback([f] { RunFilmstrip(f->file, f->demo, f->out, f->flags); });

  struct RenderArgs {
    std::string task, env, out;
    uint64_t seed = 0;
    RecorderFlags flags;
  };
  auto g = std::make_shared<RenderArgs>();
  CLI::App* render = app->add_subcommand("render", Describe("render"));
  render->add_option("--task", g->task, "task file, or the name of one of agrl's tasks (task1)")
      ->required()
      ->transform(TaskFile());
  render->add_option("--env", g->env, "arm or point")->check(CLI::IsMember({"arm", "point"}));
  render->add_option("--seed", g->seed, "reset seed")->check(Seed());
  render->add_option("--out", g->out, "output .png")->required();
  AddRecorderFlags(render, &g->flags);
  render->callback([g] { RunRenderFrame(g->task, g->env, g->seed, g->out, g->flags); });
}

}  // namespace agrl::app
