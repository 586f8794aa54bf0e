#include "app/task/run_config.h"

#include <yaml-cpp/yaml.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <variant>

#include "app/task/chooser.h"
#include "app/task/data_dir.h"
#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/scene_file.h"
#include "app/task/worlds.h"
#include "fsa/parse.h"

namespace agrl::task {
namespace {

using Ref = std::variant<int*, long long*, float*, double*, bool*, std::string*>;

// A number's accepted range: [lo, hi], either end open; lo = -inf: none.
struct Range {
  double lo = -INFINITY, hi = INFINITY;
  bool lo_open = false, hi_open = false;
};

struct Def {
  ConfigKey key;
  Range range;
  std::vector<std::string> choices;  ///< for a string option
  std::function<Ref(RunConfig&)> ref;
};

Range AtLeast(double lo) { return Range{lo, INFINITY, false, false}; }
Range Between(double lo, double hi) { return Range{lo, hi, false, false}; }
Range Positive() { return Range{0, INFINITY, true, false}; }
Range Unit(bool lo_open = false) { return Range{0, 1, lo_open, false}; }
Range Finite() { return Range{}; }

template <typename T>
constexpr bool kIsInt = std::is_same_v<T, int> || std::is_same_v<T, long long>;

std::string Expected(const Def& d, const Ref& r) {
  if (std::holds_alternative<bool*>(r)) return "true or false";
  if (std::holds_alternative<std::string*>(r)) {
    std::string s;
    for (size_t i = 0; i < d.choices.size(); ++i)
      s += (i == 0 ? "" : i + 1 == d.choices.size() ? " or " : ", ") + d.choices[i];
    return s;
  }
  const bool integer = std::holds_alternative<int*>(r) || std::holds_alternative<long long*>(r);
  const Range& g = d.range;
  auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (integer && std::isfinite(g.hi)) {
    char b[64];
    std::snprintf(b, sizeof b, "an integer from %.0f to %.0f", g.lo, g.hi);
    return b;
  }
  if (integer) return "an integer, at least " + num(g.lo);
  if (std::isinf(g.lo) && std::isinf(g.hi)) return "a finite number";
  if (std::isinf(g.hi))
    return g.lo == 0 && g.lo_open ? "a positive number" : "a number >= " + num(g.lo);
  return std::string("a number in ") + (g.lo_open ? "(" : "[") + num(g.lo) + ", " + num(g.hi) +
         (g.hi_open ? ")" : "]");
}

std::vector<Def> MakeDefs() {
  std::vector<Def> d;
  auto add = [&](const char* name, const char* help, Range range,
                 std::function<Ref(RunConfig&)> ref, std::vector<std::string> choices = {}) {
    Def def{ConfigKey{name, help, ""}, range, std::move(choices), std::move(ref)};
    RunConfig probe;
    def.key.expected = Expected(def, def.ref(probe));
    d.push_back(std::move(def));
  };
  using C = RunConfig;
  // The schedule.
  add("total_steps", "env steps of the run", Between(1, 1e10),
      [](C& c) { return &c.train.total_steps; });
  add("scale_steps_with_visits",
      "total_steps is for up to three visits; each visit beyond two adds it once more", Finite(),
      [](C& c) { return &c.scale_steps_with_visits; });
  add("episodes_per_cycle", "exploration episodes before each round of updates", AtLeast(1),
      [](C& c) { return &c.train.episodes_per_cycle; });
  add("updates_per_cycle", "updates after each round of episodes (the paper: 10)", AtLeast(0),
      [](C& c) { return &c.train.updates_per_cycle; });
  add("updates_per_step", "when > 0: this many updates per env step collected instead", AtLeast(0),
      [](C& c) { return &c.train.updates_per_step; });
  add("batch_interaction", "interaction samples per update", AtLeast(1),
      [](C& c) { return &c.train.batch_interaction; });
  add("batch_demo", "demonstration samples per update (unused without demonstrations)", AtLeast(0),
      [](C& c) { return &c.train.batch_demo; });
  add("exploration_noise", "std of the action noise, in units of the action limit", AtLeast(0),
      [](C& c) { return &c.train.exploration_noise; });
  add("curriculum", "episodes start in a random automaton state (the paper)", Finite(),
      [](C& c) { return &c.train.curriculum; });
  add("eval_every", "env steps between evaluations", AtLeast(1),
      [](C& c) { return &c.train.eval_every; });
  add("eval_episodes", "episodes per evaluation (from q0)", AtLeast(1),
      [](C& c) { return &c.train.eval_episodes; });
  add("bc_updates", "behaviour-cloning steps before RL (0: none)", AtLeast(0),
      [](C& c) { return &c.train.bc_updates; });
  add("replay_capacity", "interaction transitions the replay buffer holds", AtLeast(1),
      [](C& c) { return &c.train.replay_capacity; });
  add("prioritized", "prioritized replay (the paper) instead of uniform", Finite(),
      [](C& c) { return &c.train.prioritized; });
  add("per_alpha", "prioritized replay: priority exponent", Unit(),
      [](C& c) { return &c.train.per_alpha; });
  add("per_beta_start", "prioritized replay: importance-weight exponent at the start", Unit(),
      [](C& c) { return &c.train.per_beta_start; });
  add("n_step", "n-step returns (1: the paper's one-step TD)", AtLeast(1),
      [](C& c) { return &c.train.n_step; });
  add("warmup_steps", "without demonstrations: env steps of random actions before the first update",
      AtLeast(0), [](C& c) { return &c.train.warmup_steps; });
  add("warmup_noise", "std of the warm-up's random actions (the noise process alone)", Positive(),
      [](C& c) { return &c.train.warmup_noise; });
  add("noise_theta",
      "exploration noise: 1 independent per step, < 1 Ornstein-Uhlenbeck over ~1/theta steps",
      Unit(true), [](C& c) { return &c.train.noise_theta; });
  add("crm", "counterfactual experience: every step replayed in every automaton state", Finite(),
      [](C& c) { return &c.train.crm; });
  add("relabel",
      "with crm: copies of each episode stored again with the target regions moved to where "
      "the gripper went (hindsight relabelling; 0.5: every other episode; 0: none)",
      Between(0, 8), [](C& c) { return &c.train.relabel; });
  add("normalize_obs", "running mean / std normalisation of the observation", Finite(),
      [](C& c) { return &c.train.normalize_obs; });
  // The agent.
  add("actor_lr", "Adam step size of the actor", Positive(),
      [](C& c) { return &c.train.agent.actor_lr; });
  add("critic_lr", "Adam step size of the critic", Positive(),
      [](C& c) { return &c.train.agent.critic_lr; });
  add("lr_end",
      "learning rates at the end of the run, a fraction of their start (linear; 1: constant)",
      Unit(), [](C& c) { return &c.train.lr_end; });
  add("schedule_steps",
      "env steps the learning-rate and replay-beta schedules span (0: total_steps; agrl train "
      "--end-after keeps the whole budget's)",
      AtLeast(0), [](C& c) { return &c.train.schedule_steps; });
  add("gamma", "discount", Unit(true), [](C& c) { return &c.gamma; });
  add("tau", "soft target update rate", Unit(true), [](C& c) { return &c.train.agent.tau; });
  add("bc_lambda_start", "weight of the cloning term at the start of RL", Unit(),
      [](C& c) { return &c.train.agent.bc_lambda_start; });
  add("bc_lambda_end", "weight of the cloning term after bc_decay_updates", Unit(),
      [](C& c) { return &c.train.agent.bc_lambda_end; });
  add("bc_decay_updates", "actor updates over which the cloning weight decays", AtLeast(0),
      [](C& c) { return &c.train.agent.bc_decay_updates; });
  add("critic_warmup", "updates that train only the critic first", AtLeast(0),
      [](C& c) { return &c.train.agent.critic_warmup; });
  add("normalize_q", "actor's Q term scaled by 1 / mean |Q| (TD3+BC)", Finite(),
      [](C& c) { return &c.train.agent.normalize_q; });
  add("q_filter",
      "clone a demonstration's action only where Q(s, a_demo) > Q(s, pi(s)) (Nair et al.)",
      Finite(), [](C& c) { return &c.train.agent.q_filter; });
  add("action_l2", "L2 penalty on the actions in the actor loss", AtLeast(0),
      [](C& c) { return &c.train.agent.action_l2; });
  add("twin_critics", "TD3: two critics, the smaller target", Finite(),
      [](C& c) { return &c.train.agent.twin_critics; });
  add("target_noise", "TD3: noise on the target action (normalised units)", AtLeast(0),
      [](C& c) { return &c.train.agent.target_noise; });
  add("target_noise_clip", "TD3: clip of the target noise", AtLeast(0),
      [](C& c) { return &c.train.agent.target_noise_clip; });
  add("policy_delay", "TD3: critic updates per actor update", AtLeast(1),
      [](C& c) { return &c.train.agent.policy_delay; });
  // The reward.
  add("rho_max", "robustness of `true` in the reward", Positive(),
      [](C& c) { return &c.product.rho_max; });
  add("success_bonus", "added on reaching qf", Finite(),
      [](C& c) { return &c.product.success_bonus; });
  add("failure_penalty", "subtracted at the trap or the world's termination", Finite(),
      [](C& c) { return &c.product.failure_penalty; });
  add("absorbing", "credit the terminal step with the absorbing state's discounted tail", Finite(),
      [](C& c) { return &c.product.absorbing; });
  add("progress_bonus", "added when q moves to another non-trap state", Finite(),
      [](C& c) { return &c.product.progress_bonus; });
  // The generated demonstrations.
  add("num_demos", "demonstrations generated for the run", Between(1, 100000),
      [](C& c) { return &c.num_demos; });
  add("few_demos_below", "fewer demonstrations than this get the few-demos sections (0: never)",
      AtLeast(0), [](C& c) { return &c.few_demos_below; });
  add("demo_speed", "m/s: their cruise speed", Positive(),
      [](C& c) { return &c.demo.cruise_speed; });
  add("demo_gain", "1/s: slowing within demo_speed / demo_gain of a region", Positive(),
      [](C& c) { return &c.demo.feedback_gain; });
  add("demo_lift", "m: lift between regions", AtLeast(0),
      [](C& c) { return &c.demo.travel_height; });
  add("demo_min_speed", "m/s: the slowest approach", AtLeast(0),
      [](C& c) { return &c.demo.min_speed; });
  add("demo_order", "which allowed region a demonstration visits first", Finite(),
      [](C& c) { return &c.demo_order; }, {"fixed", "shortest", "random"});
  return d;
}

const std::vector<Def>& Defs() {
  static const std::vector<Def> defs = MakeDefs();
  return defs;
}

const Def* Find(const std::string& name) {
  for (const Def& d : Defs())
    if (d.key.name == name) return &d;
  return nullptr;
}

std::string Format(const Ref& r) {
  std::ostringstream o;
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>)
          o << (*p ? "true" : "false");
        else
          o << *p;
      },
      r);
  return o.str();
}

bool InRange(const Range& g, double v) {
  if (!std::isfinite(v)) return false;
  if (g.lo_open ? !(v > g.lo) : !(v >= g.lo)) return false;
  return g.hi_open ? v < g.hi : v <= g.hi;
}

void Set(const Def& d, const YAML::Node& value, const std::string& file, RunConfig* c) {
  Ref r = d.ref(*c);
  const std::string text = value.IsScalar() ? value.Scalar() : "";
  const std::string shown = value.IsScalar() ? "'" + fsa::EscapeControlCharacters(text) + "'"
                            : value.IsNull() ? "nothing"
                            : value.IsMap()  ? "a mapping"
                                             : "a list";
  auto fail = [&] {
    throw InputError(YamlWhere(file, value.Mark()) + ": error: " + d.key.name + ": expected " +
                     d.key.expected + ", got " + shown);
  };
  if (!value.IsScalar()) fail();
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          if (!YAML::convert<bool>::decode(value, *p)) fail();
        } else if constexpr (std::is_same_v<T, std::string>) {
          bool ok = false;
          for (const auto& ch : d.choices) ok = ok || ch == text;
          if (!ok) fail();
          *p = text;
        } else if constexpr (kIsInt<T>) {
          // Integers may be written 1e5 or 150000.0, not 1.5.
          char* end = nullptr;
          double v = std::strtod(text.c_str(), &end);
          const double hi = std::is_same_v<T, int> ? INT_MAX : 9e15;
          if (text.empty() || *end != '\0' || !std::isfinite(v) || v != std::floor(v) || v > hi ||
              !InRange(d.range, v))
            fail();
          *p = static_cast<T>(v);
        } else {
          T v{};
          if (!YAML::convert<T>::decode(value, v) || !InRange(d.range, static_cast<double>(v)))
            fail();
          *p = v;
        }
      },
      r);
}

std::string Keys() {
  std::string list;
  for (const Def& d : Defs()) list += (list.empty() ? "" : ", ") + d.key.name;
  return list;
}

}  // namespace

RunConfig::RunConfig() {
  demo.feedback = true;
  gamma = train.agent.gamma;
}

const std::vector<ConfigKey>& ConfigKeys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> k;
    for (const Def& d : Defs()) k.push_back(d.key);
    return k;
  }();
  return keys;
}

void ApplyConfig(const YAML::Node& map, const std::string& file, RunConfig* c,
                 std::set<std::string>* set,
                 const std::vector<std::pair<std::string, std::string>>& refused) {
  if (map.IsNull()) return;
  if (!map.IsMap())
    throw InputError(YamlWhere(file, map.Mark()) + ": error: expected a mapping of option: value");
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    for (const auto& [name, why] : refused)
      if (name == key)
        throw InputError(YamlWhere(file, kv.first.Mark()) + ": error: '" + key +
                         "' cannot be set by --config: " + why);
    const Def* d = Find(key);
    if (d == nullptr)
      throw InputError(YamlWhere(file, kv.first.Mark()) + ": error: unknown option '" +
                       fsa::EscapeControlCharacters(key) + "' (expected one of: " + Keys() + ")");
    Set(*d, kv.second, file, c);
    if (set != nullptr) set->insert(key);
  }
  c->train.agent.gamma = static_cast<float>(c->gamma);
}

std::string ConfigValue(const RunConfig& c, const std::string& key) {
  const Def* d = Find(key);
  if (d == nullptr) return "";
  return Format(d->ref(const_cast<RunConfig&>(c)));
}

std::string ConfigLines(const RunConfig& c) {
  std::string out;
  for (const Def& d : Defs())
    out += d.key.name + ": " + Format(d.ref(const_cast<RunConfig&>(c))) + "\n";
  return out;
}

namespace {

struct PresetTable {
  std::string path;
  YAML::Node root;
  std::vector<std::string> names;
};

const char* const kSections[] = {"all",         "point",          "arm",
                                 "demos",       "no_demos",       "few_demos",
                                 "point_demos", "point_no_demos", "point_few_demos",
                                 "arm_demos",   "arm_no_demos",   "arm_few_demos"};
const char* const kSectionList =
    "all, point, arm, demos, no_demos, few_demos, point_demos, point_no_demos, point_few_demos, "
    "arm_demos, arm_no_demos, arm_few_demos";

PresetTable LoadPresets(const std::string& path_arg) {
  PresetTable t;
  t.path = path_arg.empty() ? DataPath("presets.yaml") : path_arg;
  t.root = ReadYaml(t.path);
  if (!t.root.IsMap())
    throw InputError(YamlWhere(t.path, t.root.Mark()) +
                     ": error: expected a mapping of preset: sections");
  for (const auto& p : t.root) {
    const std::string name = p.first.Scalar();
    t.names.push_back(name);
    if (!p.second.IsMap())
      throw InputError(YamlWhere(t.path, p.second.Mark()) + ": error: preset '" + name +
                       "': expected a mapping of section: options (sections: " + kSectionList +
                       ")");
    for (const auto& s : p.second) {
      const std::string section = s.first.Scalar();
      bool known = false;
      for (const char* k : kSections) known = known || section == k;
      if (!known)
        throw InputError(YamlWhere(t.path, s.first.Mark()) + ": error: preset '" + name +
                         "': unknown section '" + fsa::EscapeControlCharacters(section) +
                         "' (expected one of " + kSectionList + ")");
      RunConfig scratch;  // every value checked, used or not
      ApplyConfig(s.second, t.path, &scratch);
    }
  }
  return t;
}

RunConfig Resolve(const PresetTable& t, const std::string& name, PresetCase which) {
  YAML::Node p;
  bool found = false;
  for (const auto& kv : t.root)
    if (kv.first.Scalar() == name) p = kv.second, found = true;
  if (!found) {
    std::string list;
    for (const auto& n : t.names) list += (list.empty() ? "" : ", ") + n;
    throw InputError("error: --preset " + fsa::EscapeControlCharacters(name) +
                     ": no such preset in " + t.path + " (presets: " + list + ")");
  }
  RunConfig c;
  c.train.preset = name;
  const std::string kind = which.arm ? "arm" : "point", demos = which.demos ? "demos" : "no_demos";
  std::vector<std::string> sections = {"all", kind, demos, kind + "_" + demos};
  if (which.demos && which.few) sections.insert(sections.end(), {"few_demos", kind + "_few_demos"});
  for (const std::string& section : sections)
    if (p[section]) ApplyConfig(p[section], t.path, &c);
  return c;
}

}  // namespace

RunConfig ResolvePreset(const std::string& name, PresetCase which, const std::string& path) {
  return Resolve(LoadPresets(path), name, which);
}

std::vector<std::string> PresetNames(const std::string& path) { return LoadPresets(path).names; }

std::string ShowPreset(const std::string& name, const std::string& path) {
  PresetTable t = LoadPresets(path);
  const PresetCase cases[] = {{false, true, false}, {false, true, true}, {false, false, false},
                              {true, true, false},  {true, true, true},  {true, false, false}};
  std::vector<RunConfig> cs;
  for (const PresetCase& k : cases) cs.push_back(Resolve(t, name, k));
  size_t w = 0;
  for (const ConfigKey& k : ConfigKeys()) w = std::max(w, k.name.size());
  std::ostringstream o;
  o << "preset " << name << " (" << t.path << "): every option, per robot kind, with\n"
    << "demonstrations, with few of them (fewer than few_demos_below) and without;\n"
    << "--config and --steps override them\n\n";
  auto row = [&](const std::string& k, const std::vector<std::string>& v, const std::string& help) {
    o << std::left << std::setw(static_cast<int>(w) + 2) << k;
    for (const std::string& x : v) o << std::setw(11) << x;
    o << help << "\n";
  };
  row("", {"point", "point", "point", "arm", "arm", "arm"}, "");
  row("option", {"demos", "few demos", "no demos", "demos", "few demos", "no demos"}, "meaning");
  for (const ConfigKey& k : ConfigKeys()) {
    std::vector<std::string> v;
    for (const RunConfig& c : cs) v.push_back(ConfigValue(c, k.name));
    row(k.name, v, k.help + " (" + k.expected + ")");
  }
  return o.str();
}

namespace {

// The preset for one case, then the visits scaling, --steps, --num-demos
// and --config.
RunConfig ResolveCase(const fsa::Automaton& automaton, const RunRequest& r, PresetCase which) {
  RunConfig rc = ResolvePreset(r.preset, which);
  if (rc.scale_steps_with_visits) {
    // Each visit beyond two gets the budget once more (docs/learning.md,
    // "Choices the code makes").
    const int visits = ProgressSteps(automaton);
    if (visits > 3) rc.train.total_steps *= visits - 2;
  }
  if (r.steps != -1) {
    if (r.steps < 1)
      throw InputError("error: --steps " + std::to_string(r.steps) +
                       ": expected at least 1 env step");
    rc.train.total_steps = r.steps;
  }
  if (r.num_demos > 0) rc.num_demos = r.num_demos;
  if (!r.config.empty()) {
    YAML::Node y = ReadYaml(r.config);  // a missing file or a directory: named as such
    ApplyConfig(y, r.config, &rc, nullptr,
                {{"task", "the task is --task"},
                 {"env", "the world is --env (or the task file's env:)"},
                 {"reward", "the reward is --reward"},
                 {"preset", "the preset is --preset"},
                 {"seed", "the seed is --seed"},
                 {"demos", "demonstrations are --demos, --no-demos or --num-demos"},
                 {"hidden", "the network sizes are fixed at [100, 100, 100]"},
                 {"demo_transitions", "it reports how many demonstration transitions the run had"},
                 {"formula", "the formula is the task file's"},
                 {"scene", "the scene is the task file's"},
                 {"predicates", "the predicates are the task file's"}});
  }
  if (r.end_after != 0) {
    if (r.end_after < 1)
      throw InputError("error: --end-after " + std::to_string(r.end_after) +
                       ": expected at least 1 env step");
    // The first end_after steps of the whole run: its schedules keep their
    // span.
    if (rc.train.schedule_steps == 0) rc.train.schedule_steps = rc.train.total_steps;
    rc.train.total_steps = std::min(rc.train.total_steps, r.end_after);
  }
  return rc;
}

}  // namespace

RunConfig ResolveRunConfig(const Task& task, const fsa::Automaton& automaton, const RunRequest& r) {
  PresetCase which{task.scene.robot.type != sim::RobotSpec::Type::kPoint, r.demos, false};
  RunConfig rc = ResolveCase(automaton, r, which);
  // Few demonstrations (a person's, say ten) show the way less well than
  // the hundreds a demonstrator makes: the preset's few-demos sections.
  const int count = r.demo_count >= 0 ? r.demo_count : rc.num_demos;
  if (r.demos && count < rc.few_demos_below) {
    which.few = true;
    rc = ResolveCase(automaton, r, which);
  }
  // The shaped baseline has no automaton state to replay counterfactually;
  // everything else (exploration, normalisation, budget) it shares.
  if (r.shaped) rc.train.crm = false;
  return rc;
}

std::string ConfigYaml(const RunIdentity& id, const RunConfig& c) {
  // Made by yaml-cpp's emitter, one key a line (ConfigDifferences compares
  // lines): every string is a scalar the emitter quotes as it needs, so a
  // task path such as "my task #1.yaml" reads back as itself.
  YAML::Emitter e;
  e << YAML::BeginMap;
  auto line = [&](const char* key, const std::string& value) {
    e << YAML::Key << key << YAML::Value << value;
  };
  line("task", id.task_path);
  line("env", id.env);
  line("reward", id.reward);
  line("preset", id.preset);
  e << YAML::Key << "seed" << YAML::Value << id.seed;
  line("demos", id.demos);
  e << YAML::Key << "demo_transitions" << YAML::Value << id.demo_transitions;
  e << YAML::Key << "hidden" << YAML::Value << YAML::Flow << std::vector<int>{100, 100, 100};
  for (const Def& d : Defs())
    e << YAML::Key << d.key.name << YAML::Value << Format(d.ref(const_cast<RunConfig&>(c)));
  e << YAML::Key << "formula" << YAML::Value << YAML::DoubleQuoted << id.formula;
  // The predicates as a flow mapping of double-quoted strings (JSON's form).
  e << YAML::Key << "predicates" << YAML::Value << YAML::Flow << YAML::BeginMap;
  if (!id.predicates.empty())
    for (const auto& kv : YAML::Load(id.predicates))
      e << YAML::Key << YAML::DoubleQuoted << kv.first.Scalar() << YAML::Value << YAML::DoubleQuoted
        << kv.second.Scalar();
  e << YAML::EndMap;
  line("scene", id.scene_hash);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::vector<std::string> ConfigDifferences(const std::string& saved, const std::string& now,
                                           const std::set<std::string>& ignore) {
  auto lines = [](const std::string& text) {
    std::vector<std::pair<std::string, std::string>> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      size_t colon = line.find(": ");
      if (colon == std::string::npos) colon = line.size();
      out.emplace_back(line.substr(0, colon), colon < line.size() ? line.substr(colon + 2) : "");
    }
    return out;
  };
  auto a = lines(saved), b = lines(now);
  std::map<std::string, std::string> av(a.begin(), a.end());
  std::vector<std::string> diff;
  std::set<std::string> seen;
  for (const auto& [k, v] : b) {
    seen.insert(k);
    if (ignore.count(k)) continue;
    auto it = av.find(k);
    if (it == av.end())
      diff.push_back(k + ": not recorded, now " + v);
    else if (it->second != v)
      diff.push_back(k + ": " + it->second + ", now " + v);
  }
  for (const auto& [k, v] : a)
    if (!seen.count(k) && !ignore.count(k)) diff.push_back(k + ": " + v + ", now not an option");
  return diff;
}

std::string SceneHash(const std::string& yaml) {
  // Where the scene's files are is not part of it (their hashes are).
  std::string body = SceneIdentity(yaml.substr(yaml.find('\n') + 1));
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : body) h = (h ^ ch) * 1099511628211ULL;
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace agrl::task
