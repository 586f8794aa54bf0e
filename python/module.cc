// agrl._agrl: the Python bindings (pybind11, NumPy). Bindings only: every
// computation is agrl::fsa's, agrl::learn's or agrl::task's; the Python
// package around it (python/agrl/) adds Gymnasium's shapes.
//
// Arrays returned to Python are new NumPy arrays (copies of small
// per-step values), never views of C++ buffers that the next call
// overwrites. Arrays passed in are read in place when they are float64
// (traces of any strides, actions and observations when contiguous).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "app/experiment/training.h"
#include "app/task/data_dir.h"
#include "app/task/io.h"
#include "app/task/task.h"
#include "app/task/task_env.h"
#include "app/task/worlds.h"
#include "base/report.h"
#include "base/seeds.h"
#include "fsa/automaton.h"
#include "fsa/export.h"
#include "fsa/parse.h"
#include "fsa/robustness.h"
#include "fsa/run.h"
#include "learn/ddpg.h"
#include "learn/mdp.h"
#include "sim/demo_file.h"

namespace py = pybind11;
using agrl::task::InputError;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// What the task library says (a note that a run's task file has changed,
// say) goes to Python's own sys.stdout and sys.stderr, wherever they are.
class PythonReporter final : public agrl::base::Reporter {
 public:
  void Result(std::string_view text) override { Write("stdout", text); }
  void Note(std::string_view text) override { Write("stderr", text); }
  void Status(std::string_view) override {}
  bool interactive() const override { return false; }

 private:
  static void Write(const char* stream, std::string_view text) {
    py::gil_scoped_acquire gil;
    py::module_::import("sys").attr(stream).attr("write")(py::str(text.data(), text.size()));
  }
};

// A parse error, raised in Python as agrl.FormulaError with line and column.
struct FormulaParseError : std::runtime_error {
  FormulaParseError(const std::string& message, int l, int c)
      : std::runtime_error(message), line(l), column(c) {}
  int line, column;
};
PyObject* g_formula_error = nullptr;
PyObject* g_error = nullptr;
PyObject* g_file_error = nullptr;

// A formula with the predicate table its feature uses point into.
struct PyFormula {
  std::string text;
  std::shared_ptr<agrl::fsa::PredicateTable> predicates;
  agrl::fsa::ParseResult parsed;
  agrl::fsa::Formula formula() const { return parsed.formula; }

  // The last evaluator (its buffers are what costs, about 2 ms to build),
  // reused while the features and rho_max stay the same; one evaluation at
  // a time (the GIL is released while it runs).
  std::mutex mu;
  std::vector<std::string> names;
  double rho_max = 0;
  std::unique_ptr<agrl::fsa::RobustnessEvaluator> evaluator;

  // Locks mu (held by the caller's `lock`) and returns the evaluator.
  agrl::fsa::RobustnessEvaluator& Evaluator(const std::vector<std::string>& features, double rho,
                                            std::unique_lock<std::mutex>* lock) {
    *lock = std::unique_lock<std::mutex>(mu);
    if (!evaluator || names != features || !(rho_max == rho)) {
      agrl::fsa::RobustnessOptions o;
      o.rho_max = rho;
      evaluator = std::make_unique<agrl::fsa::RobustnessEvaluator>(formula(), features, o);
      names = features;
      rho_max = rho;
    }
    return *evaluator;
  }
};

std::shared_ptr<PyFormula> Parse(const std::string& text, const py::object& predicates) {
  auto f = std::make_shared<PyFormula>();
  f->text = text;
  f->predicates = std::make_shared<agrl::fsa::PredicateTable>();
  agrl::fsa::ParseOptions opts;
  if (!predicates.is_none()) {
    if (!py::isinstance<py::dict>(predicates))
      throw py::type_error(
          "predicates: expected a dict {name: definition}, e.g. {'red': "
          "'dist_red < 0.05'}");
    for (auto item : py::cast<py::dict>(predicates)) {
      if (!py::isinstance<py::str>(item.first) || !py::isinstance<py::str>(item.second))
        throw py::type_error("predicates: expected text names and definitions, got " +
                             py::cast<std::string>(py::repr(item.first)) + ": " +
                             py::cast<std::string>(py::repr(item.second)));
      const std::string name = py::cast<std::string>(item.first);
      const std::string def = py::cast<std::string>(item.second);
      std::vector<agrl::fsa::Diagnostic> d =
          f->predicates->Define(name, agrl::fsa::Source{"predicate " + name, def});
      if (!d.empty()) {
        std::string msg = agrl::fsa::FormatDiagnostics(agrl::fsa::Source{}, d);
        if (!msg.empty() && msg.back() == '\n') msg.pop_back();
        throw FormulaParseError(msg, d[0].location.line, d[0].location.column);
      }
    }
    opts.predicates = f->predicates.get();
  } else {
    opts.free_atoms = true;
  }
  f->parsed = agrl::fsa::Parse(text, opts);
  if (!f->parsed.ok()) {
    agrl::fsa::Source src;
    src.text = text;
    std::string msg = agrl::fsa::FormatDiagnostics(src, f->parsed.errors);
    if (!msg.empty() && msg.back() == '\n') msg.pop_back();
    const auto& loc = f->parsed.errors[0].location;
    throw FormulaParseError(msg, loc.line, loc.column);
  }
  return f;
}

std::shared_ptr<PyFormula> AsFormula(const py::object& f) {
  if (py::isinstance<py::str>(f)) return Parse(py::cast<std::string>(f), py::none());
  if (!py::isinstance<PyFormula>(f))
    throw py::type_error(
        "formula: expected an agrl.Formula (from agrl.parse) or the text of one, "
        "got " +
        py::cast<std::string>(py::str(py::type::of(f).attr("__name__"))));
  return py::cast<std::shared_ptr<PyFormula>>(f);
}

// An automaton with the formula it was built from (which keeps its
// predicates alive).
struct PyAutomaton {
  std::shared_ptr<PyFormula> formula;
  agrl::fsa::Automaton automaton;
};

// The trace as the evaluator reads it: a view of a float64 array (any
// strides), or of a float64 copy of another dtype kept in `hold`.
agrl::fsa::Trace TraceOf(const py::object& trace, const std::vector<std::string>& names,
                         py::array* hold) {
  py::array a = py::array::ensure(trace);
  if (!a) throw py::type_error("trace: expected a 2-D array of numbers (steps x features)");
  if (!a.dtype().is(py::dtype::of<double>()))
    a = py::array_t<double, py::array::forcecast>::ensure(a);
  if (!a) throw py::type_error("trace: expected an array of numbers convertible to float64");
  if (a.ndim() != 2)
    throw py::value_error("trace: expected a 2-D array (steps x features), got " +
                          std::to_string(a.ndim()) + " dimensions");
  if (a.shape(0) < 1) throw py::value_error("trace: expected at least one step (row)");
  if (static_cast<size_t>(a.shape(1)) != names.size())
    throw py::value_error("trace: " + std::to_string(a.shape(1)) + " columns but " +
                          std::to_string(names.size()) + " feature names");
  *hold = a;
  const auto item = static_cast<py::ssize_t>(sizeof(double));
  if (a.strides(0) % item != 0 || a.strides(1) % item != 0)
    throw py::value_error("trace: strides that are not whole float64 elements");
  const double* data = static_cast<const double*>(a.data());
  const py::ssize_t rs = a.strides(0) / item, cs = a.strides(1) / item;
  // NaN has no robustness (every comparison with it is false, so a NaN
  // feature would read as the largest margin): refused, where it is.
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j)
      if (std::isnan(data[i * rs + j * cs]))
        throw py::value_error("trace: row " + std::to_string(i) + ", feature '" +
                              names[static_cast<size_t>(j)] +
                              "' is NaN; expected numbers (infinities are allowed)");
  return agrl::fsa::Trace::View(names, data, a.shape(0), rs, cs);
}

// rho_max: the robustness of `true`, a positive number (infinity allowed
// where `finite` is false).
double RhoMax(const py::handle& value, bool finite) {
  if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value))
    throw py::type_error("rho_max: expected a number, got " +
                         py::cast<std::string>(py::repr(value)));
  const double v = py::cast<double>(value);
  if (!(v > 0) || (finite && !std::isfinite(v)))
    throw py::value_error("rho_max: expected a positive" + std::string(finite ? " finite" : "") +
                          " number (the robustness of 'true'), got " +
                          py::cast<std::string>(py::repr(value)));
  return v;
}

// A finite number option of the product.
double FiniteOption(const std::string& key, const py::handle& value, double lo, double hi) {
  if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value))
    throw py::type_error(key + ": expected a number, got " +
                         py::cast<std::string>(py::repr(value)));
  const double v = py::cast<double>(value);
  if (!std::isfinite(v) || v < lo || v > hi) {
    char range[96];
    std::snprintf(range, sizeof range, "%g to %g", lo, hi);
    throw py::value_error(key + ": expected a finite number from " + range + ", got " +
                          py::cast<std::string>(py::repr(value)));
  }
  return v;
}

// The formula can be evaluated on these features: every predicate defined,
// every feature present (FormulaError, located, otherwise).
void CheckEvaluable(const PyFormula& f, const std::vector<std::string>& names) {
  for (agrl::fsa::Formula atom : f.formula().Atoms())
    if (atom.kind() == agrl::fsa::Kind::kPredicate && atom.definition().is_null())
      throw FormulaParseError("predicate '" + atom.name() +
                                  "' has no definition: parse the formula with predicates={'" +
                                  atom.name() + "': 'dist_" + atom.name() + " < 0.05', ...}",
                              1, 1);
  std::vector<agrl::fsa::Diagnostic> missing = agrl::fsa::CheckFeatures(f.parsed.features, names);
  if (!missing.empty()) {
    agrl::fsa::Source src;
    src.text = f.text;
    std::string msg = agrl::fsa::FormatDiagnostics(src, missing);
    if (!msg.empty() && msg.back() == '\n') msg.pop_back();
    throw FormulaParseError(msg + "\n(the features are feature_names)", missing[0].location.line,
                            missing[0].location.column);
  }
}

// `fn(evaluator, trace)` on the formula's evaluator and a view of the
// trace, with the GIL released (checked first: FormulaError, ValueError).
template <class Fn>
auto OnTrace(const py::object& formula, const py::object& trace,
             const std::vector<std::string>& feature_names, double rho_max, Fn fn) {
  std::shared_ptr<PyFormula> f = AsFormula(formula);
  CheckEvaluable(*f, feature_names);
  py::array hold;
  agrl::fsa::Trace t = TraceOf(trace, feature_names, &hold);
  py::gil_scoped_release release;
  std::unique_lock<std::mutex> lock;
  return fn(f->Evaluator(feature_names, rho_max, &lock), t);
}

py::array_t<double> Vector(const double* data, size_t n) {
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  if (n > 0) std::memcpy(out.mutable_data(), data, n * sizeof(double));
  return out;
}

py::array_t<double> Matrix(const Eigen::MatrixXd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto r = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return out;
}

// An action as contiguous float64 of the expected size.
Array ActionArray(const py::object& action, int size) {
  Array a = Array::ensure(action);
  if (!a) throw py::type_error("action: expected an array of numbers");
  if (a.size() != size)
    throw py::value_error("action: expected " + std::to_string(size) + " values, got " +
                          std::to_string(a.size()));
  return a;
}

uint64_t LetterOf(const agrl::fsa::Automaton& a, const py::object& atoms) {
  if (py::isinstance<py::int_>(atoms)) return py::cast<uint64_t>(atoms);
  uint64_t letter = 0;
  const auto& names = a.atom_names();
  if (py::isinstance<py::dict>(atoms)) {
    for (auto item : py::cast<py::dict>(atoms)) {
      const std::string name = py::cast<std::string>(item.first);
      size_t i = 0;
      while (i < names.size() && names[i] != name) ++i;
      if (i == names.size())
        throw py::key_error("atom '" + name + "' is not one of the automaton's atoms");
      if (py::cast<bool>(item.second)) letter |= uint64_t{1} << i;
    }
    return letter;
  }
  py::sequence seq = py::cast<py::sequence>(atoms);
  if (seq.size() != names.size())
    throw py::value_error("atoms: expected " + std::to_string(names.size()) +
                          " truth values (one per atom), got " + std::to_string(seq.size()));
  for (size_t i = 0; i < names.size(); ++i)
    if (py::cast<bool>(seq[i])) letter |= uint64_t{1} << i;
  return letter;
}

// The Gymnasium-shaped core of one environment (python/agrl/env.py wraps it).
struct PyEnv {
  std::unique_ptr<agrl::task::TaskEnv> env;
  std::vector<double> obs;

  py::array_t<double> Observation() {
    env->Observe(obs.data());
    return Vector(obs.data(), obs.size());
  }
  py::dict Info() {
    const agrl::fsa::Automaton& a = env->automaton();
    py::dict info;
    const int q = env->q();
    info["q"] = q;
    info["state"] = a.states()[static_cast<size_t>(q)].name;
    info["reward_guard"] = a.GuardText(a.states()[static_cast<size_t>(q)].reward_guard);
    py::dict atoms;
    std::span<const double> rho = env->atom_rho();
    for (size_t i = 0; i < rho.size(); ++i) atoms[py::str(a.atom_names()[i])] = rho[i];
    info["atom_robustness"] = atoms;
    info["robustness"] = env->robustness_so_far();
    info["success"] = q == a.final_state();
    info["steps"] = env->steps();
    return info;
  }
};

// The product's options from a dict of the Python keywords.
agrl::learn::ProductOptions ProductOptionsOf(const py::dict& product) {
  agrl::learn::ProductOptions o;
  for (auto item : product) {
    const std::string k = py::cast<std::string>(item.first);
    if (k == "rho_max")
      o.rho_max = RhoMax(item.second, true);
    else if (k == "success_bonus")
      o.success_bonus = FiniteOption(k, item.second, -1e6, 1e6);
    else if (k == "failure_penalty")
      o.failure_penalty = FiniteOption(k, item.second, -1e6, 1e6);
    else if (k == "progress_bonus")
      o.progress_bonus = FiniteOption(k, item.second, -1e6, 1e6);
    else if (k == "gamma")
      o.gamma = FiniteOption(k, item.second, 0, 1);
    else if (k == "absorbing")
      o.absorbing = py::cast<bool>(item.second);
    else
      throw py::type_error("unknown product option '" + k +
                           "' (expected rho_max, success_bonus, failure_penalty, progress_bonus, "
                           "gamma or absorbing)");
  }
  return o;
}

agrl::task::TaskEnvOptions EnvOptions(const std::string& reward, const std::string& env,
                                      int horizon, const py::dict& product) {
  agrl::task::TaskEnvOptions o;
  o.reward = reward;
  o.env = env;
  o.horizon = horizon;
  o.product = ProductOptionsOf(product);
  return o;
}

// A trained run's policy: agent and the options of the env it was trained in.
struct PyPolicy {
  agrl::experiment::RunFiles files;
  std::unique_ptr<agrl::learn::Agent> agent;
  int obs_size = 0, action_size = 0;
  double limit = 1;
  std::vector<float> in, out;
};

struct PyVectorEnv {
  std::unique_ptr<agrl::task::VectorTaskEnv> vec;
  std::mutex mu;  // one step at a time, even from several Python threads
};

// agrl.Error, FormulaError, FileError and UsageError, and the translation of C++ errors into them.
void BindErrors(py::module_& m) {
  g_error = PyErr_NewException("agrl.Error", PyExc_RuntimeError, nullptr);
  g_formula_error = PyErr_NewException("agrl.FormulaError", PyExc_ValueError, nullptr);
  // A file that could not be opened: an OSError (errno, agrl's message) that
  // is also an agrl.Error.
  {
    PyObject* bases = PyTuple_Pack(2, PyExc_OSError, g_error);
    g_file_error = PyErr_NewException("agrl.FileError", bases, nullptr);
    Py_DECREF(bases);
  }
  m.attr("Error") = py::handle(g_error);
  m.attr("FileError") = py::handle(g_file_error);
  m.attr("FormulaError") = py::handle(g_formula_error);
  py::register_exception<agrl::task::EnvUsageError>(m, "UsageError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FormulaParseError& e) {
      py::object inst = py::reinterpret_borrow<py::object>(g_formula_error)(e.what());
      inst.attr("line") = e.line;
      inst.attr("column") = e.column;
      PyErr_SetObject(g_formula_error, inst.ptr());
    } catch (const agrl::base::Error& e) {
      if (e.os_error() != 0) {
        PyObject* args = Py_BuildValue("(is)", e.os_error(), e.what());
        PyErr_SetObject(g_file_error, args);
        Py_XDECREF(args);
      } else {
        PyErr_SetString(g_error, e.what());  // every agrl error, a bad formula's too
      }
    }
  });
}

// The data directory, the seed of an evaluation episode, and the reporter that carries the
// library's notes to sys.stderr.
void BindHost(py::module_& m) {
  static PythonReporter reporter;
  static agrl::base::ScopedReporter installed(&reporter);
  m.attr("__version__") = AGRL_VERSION;  // the C++ library's (CMake's project version)
  m.def("_set_data_dir", &agrl::task::SetDataDir);
  m.def("data_dir", &agrl::task::DataDir, "agrl's data directory (robots, scenes, tasks, presets)");
  m.def("_resolve_task", &agrl::task::ResolveTaskFile, py::arg("task"),
        "A path as given, or the data directory's file of one of agrl's task names (as --task)");
  m.def(
      "_eval_seed",
      [](uint64_t seed, uint64_t episode, bool held_out) {
        return agrl::base::SeedFor(
            held_out ? agrl::base::Stream::kHeldOut : agrl::base::Stream::kEvalCommand, seed,
            episode);
      },
      py::arg("seed"), py::arg("episode"), py::arg("held_out") = false,
      "The world seed of `agrl eval --seed S`'s episode K, or with held_out of `agrl eval "
      "--eval-seed S`'s (base/seeds.h)");
}

// The task language: agrl.Formula and agrl.parse.
void BindFormula(py::module_& m) {
  py::class_<PyFormula, std::shared_ptr<PyFormula>>(m, "Formula", "A parsed task formula")
      .def("__str__", [](const PyFormula& f) { return f.formula().ToString(); })
      .def("__repr__",
           [](const PyFormula& f) { return "agrl.Formula('" + f.formula().ToString() + "')"; })
      .def("__eq__",
           [](const PyFormula& a, const PyFormula& b) { return a.formula() == b.formula(); })
      .def("__hash__", [](const PyFormula& f) { return f.formula().id(); })
      .def_property_readonly("text", [](const PyFormula& f) { return f.text; })
      .def_property_readonly(
          "atoms",
          [](const PyFormula& f) {
            std::vector<std::string> names;
            for (agrl::fsa::Formula a : f.formula().Atoms())
              names.push_back(a.kind() == agrl::fsa::Kind::kPredicate ? a.name() : a.ToString());
            return names;
          })
      .def_property_readonly("features",
                             [](const PyFormula& f) {
                               std::vector<std::string> names;
                               for (const auto& u : f.parsed.features)
                                 if (std::find(names.begin(), names.end(), u.name) == names.end())
                                   names.push_back(u.name);
                               return names;
                             })
      .def_property_readonly("predicates",
                             [](const PyFormula& f) {
                               py::dict d;
                               for (const std::string& n : f.predicates->names())
                                 d[py::str(n)] =
                                     f.predicates->Find(n)->predicate.definition().ToString();
                               return d;
                             })
      .def_property_readonly("is_state_formula",
                             [](const PyFormula& f) { return f.formula().is_state_formula(); })
      .def_property_readonly("size", [](const PyFormula& f) { return f.formula().size(); });

  m.def("parse", &Parse, py::arg("text"), py::arg("predicates") = py::none(),
        "Parses a task formula. predicates: {name: state formula over features}; without it, "
        "names are free atoms (automata only). FormulaError (line, column) on error.");
}

// agrl.Automaton: the minimal DFA of a formula.
void BindAutomaton(py::module_& m) {
  py::class_<PyAutomaton, std::shared_ptr<PyAutomaton>>(m, "Automaton",
                                                        "The minimal DFA of a co-safe formula")
      .def(py::init([](const py::object& formula, int max_states) {
             auto a = std::make_shared<PyAutomaton>();
             a->formula = AsFormula(formula);
             a->automaton = agrl::fsa::Automaton::Build(a->formula->formula(), max_states);
             return a;
           }),
           py::arg("formula"), py::arg("max_states") = agrl::fsa::Automaton::kDefaultMaxStates)
      .def_property_readonly("formula", [](const PyAutomaton& a) { return a.formula; })
      .def_property_readonly("atoms", [](const PyAutomaton& a) { return a.automaton.atom_names(); })
      .def_property_readonly("states",
                             [](const PyAutomaton& a) {
                               std::vector<std::string> names;
                               for (const auto& s : a.automaton.states()) names.push_back(s.name);
                               return names;
                             })
      .def_property_readonly("num_states",
                             [](const PyAutomaton& a) { return a.automaton.num_states(); })
      .def_property_readonly("initial", [](const PyAutomaton& a) { return a.automaton.initial(); })
      .def_property_readonly("final",
                             [](const PyAutomaton& a) -> py::object {
                               int f = a.automaton.final_state();
                               return f < 0 ? py::object(py::none()) : py::object(py::int_(f));
                             })
      .def_property_readonly("trap",
                             [](const PyAutomaton& a) -> py::object {
                               int t = a.automaton.trap_state();
                               return t < 0 ? py::object(py::none()) : py::object(py::int_(t));
                             })
      .def_property_readonly(
          "edges",
          [](const PyAutomaton& a) {
            py::list out;
            for (const auto& e : a.automaton.edges())
              out.append(py::make_tuple(e.from, e.to, a.automaton.GuardText(e.guard)));
            return out;
          })
      .def("state_name",
           [](const PyAutomaton& a, int q) {
             if (q < 0 || q >= a.automaton.num_states())
               throw py::index_error("no state " + std::to_string(q));
             return a.automaton.states()[static_cast<size_t>(q)].name;
           })
      .def(
          "reward_guard",
          [](const PyAutomaton& a, int q) {
            if (q < 0 || q >= a.automaton.num_states())
              throw py::index_error("no state " + std::to_string(q));
            return a.automaton.GuardText(a.automaton.states()[static_cast<size_t>(q)].reward_guard);
          },
          py::arg("q"), "D_q: the guard whose robustness is the reward in state q")
      .def(
          "step",
          [](const PyAutomaton& a, int q, const py::object& atoms) {
            if (q < 0 || q >= a.automaton.num_states())
              throw py::index_error("no state " + std::to_string(q));
            return a.automaton.Step(q, LetterOf(a.automaton, atoms));
          },
          py::arg("q"), py::arg("atoms"),
          "delta(q, letter): atoms as {name: bool}, a sequence of bools in atom order, or a "
          "bit mask")
      .def("to_dot", [](const PyAutomaton& a) { return agrl::fsa::ToDot(a.automaton); })
      .def("to_json", [](const PyAutomaton& a) { return agrl::fsa::ToJson(a.automaton); });
}

// Robustness, satisfaction and the automaton's run over a trace.
void BindTraces(py::module_& m) {
  m.def(
      "robustness",
      [](const py::object& formula, const py::object& trace,
         const std::vector<std::string>& feature_names, const py::object& rho_max) {
        return OnTrace(formula, trace, feature_names, RhoMax(rho_max, false),
                       [](agrl::fsa::RobustnessEvaluator& e, const agrl::fsa::Trace& t) {
                         return e.Robustness(t);
                       });
      },
      py::arg("formula"), py::arg("trace"), py::arg("feature_names"),
      py::arg("rho_max") = py::float_(std::numeric_limits<double>::infinity()),
      "rho(phi, 0, n) of a trace (a steps x features float64 array, read in place)");

  m.def(
      "satisfied",
      [](const py::object& formula, const py::object& trace,
         const std::vector<std::string>& feature_names) {
        return OnTrace(formula, trace, feature_names, std::numeric_limits<double>::infinity(),
                       [](agrl::fsa::RobustnessEvaluator& e, const agrl::fsa::Trace& t) {
                         return e.Satisfied(t);
                       });
      },
      py::arg("formula"), py::arg("trace"), py::arg("feature_names"),
      "Whether the trace satisfies the formula (Boolean semantics)");

  m.def(
      "run",
      [](const PyAutomaton& a, const py::object& trace,
         const std::vector<std::string>& feature_names) {
        CheckEvaluable(*a.formula, feature_names);
        py::array hold;
        agrl::fsa::Trace t = TraceOf(trace, feature_names, &hold);
        const agrl::fsa::RunResult run = agrl::fsa::Run(a.automaton, t);
        const int n = t.num_steps();
        py::array_t<int32_t> q(n);
        for (int s = 0; s < n; ++s) q.mutable_at(s) = run.q[static_cast<size_t>(s)];
        const int first = run.steps_to_accept;
        py::dict out;
        out["q"] = q;
        out["steps_to_accept"] = first < 0 ? py::object(py::none()) : py::object(py::int_(first));
        out["accepted"] = run.accepted;
        return out;
      },
      py::arg("automaton"), py::arg("trace"), py::arg("feature_names"),
      "The automaton's run on a trace: {'q': state per step, 'steps_to_accept': first step in qf "
      "or None, 'accepted': bool}");
}

// The product over a user's own states (agrl.ProductWrapper).
void BindProduct(py::module_& m) {
  struct PyProduct {
    std::shared_ptr<PyAutomaton> automaton;
    std::unique_ptr<agrl::learn::ProductRun> run;
    size_t nf = 0;
  };
  py::class_<PyProduct>(m, "_Product")
      .def(py::init([](std::shared_ptr<PyAutomaton> a, const std::vector<std::string>& names,
                       const py::dict& options) {
        CheckEvaluable(*a->formula, names);
        auto p = std::make_unique<PyProduct>();
        p->automaton = a;
        p->nf = names.size();
        p->run = std::make_unique<agrl::learn::ProductRun>(a->automaton, names,
                                                           ProductOptionsOf(options));
        return p;
      }))
      .def("reset",
           [](PyProduct& p, const Array& features) {
             if (static_cast<size_t>(features.size()) != p.nf)
               throw py::value_error("features: expected " + std::to_string(p.nf) + " values");
             return p.run->Reset(features.data());
           })
      .def("step",
           [](PyProduct& p, const Array& features, bool world_terminated) {
             if (static_cast<size_t>(features.size()) != p.nf)
               throw py::value_error("features: expected " + std::to_string(p.nf) + " values");
             agrl::learn::Transition t = p.run->Step(features.data(), world_terminated);
             return py::make_tuple(p.run->q(), t.reward, t.terminal, t.success);
           })
      .def_property_readonly("q", [](const PyProduct& p) { return p.run->q(); })
      .def_property_readonly("atom_robustness",
                             [](const PyProduct& p) {
                               auto r = p.run->atom_rho();
                               return Vector(r.data(), r.size());
                             })
      .def_property_readonly("active", [](const PyProduct& p) { return p.run->active(); })
      .def("counterfactual", [](const PyProduct& p) {
        // Written straight into the arrays it returns (int is int32 here,
        // and NumPy's bool one byte).
        static_assert(sizeof(int) == sizeof(int32_t) && sizeof(bool) == sizeof(uint8_t));
        const std::vector<int>& active = p.run->active();
        const auto k = static_cast<py::ssize_t>(active.size());
        py::array_t<int32_t> from(k), next(k);
        py::array_t<double> reward(k);
        py::array_t<bool> terminal(k);
        std::copy(active.begin(), active.end(), from.mutable_data());
        p.run->Counterfactual(next.mutable_data(), reward.mutable_data(),
                              reinterpret_cast<uint8_t*>(terminal.mutable_data()));
        return py::make_tuple(from, next, reward, terminal);
      });
}

// Environments: one task env.
void BindEnv(py::module_& m) {
  py::class_<PyEnv>(m, "_Env")
      .def(py::init([](const std::string& task, const std::string& reward, const std::string& env,
                       int horizon, int width, int height, const std::string& camera,
                       const py::dict& product, const std::string& run_dir) {
             auto e = std::make_unique<PyEnv>();
             agrl::task::TaskEnvOptions o = EnvOptions(reward, env, horizon, product);
             o.render.width = width;
             o.render.height = height;
             o.render.camera = camera;
             agrl::experiment::RunFiles files;
             std::string path = task;
             if (!run_dir.empty()) {
               files = agrl::experiment::ReadRunFiles(run_dir);
               path = files.task;
               o.env = files.env;
               o.reward = files.reward;
               o.scene = files.scene.get();
             }
             e->env = std::make_unique<agrl::task::TaskEnv>(path, o);
             e->obs.resize(static_cast<size_t>(e->env->observation_size()));
             return e;
           }),
           py::arg("task"), py::arg("reward"), py::arg("env"), py::arg("horizon"), py::arg("width"),
           py::arg("height"), py::arg("camera"), py::arg("product"), py::arg("run_dir"))
      .def_property_readonly("observation_size",
                             [](const PyEnv& e) { return e.env->observation_size(); })
      .def_property_readonly("action_size", [](const PyEnv& e) { return e.env->action_size(); })
      .def_property_readonly("action_limit", [](const PyEnv& e) { return e.env->action_limit(); })
      .def_property_readonly("horizon", [](const PyEnv& e) { return e.env->horizon(); })
      .def_property_readonly("feature_names", [](const PyEnv& e) { return e.env->feature_names(); })
      .def_property_readonly("observation_names",
                             [](const PyEnv& e) {
                               std::vector<std::string> names = e.env->world().observation_names();
                               if (e.env->observation_size() > static_cast<int>(names.size()))
                                 for (const auto& s : e.env->automaton().states())
                                   names.push_back("q=" + s.name);
                               return names;
                             })
      .def_property_readonly("task_path", [](const PyEnv& e) { return e.env->task().path; })
      .def_property_readonly("world", [](const PyEnv& e) { return e.env->world().name(); })
      .def_property_readonly("formula",
                             [](const PyEnv& e) { return e.env->task().formula().ToString(); })
      .def_property_readonly("formula_text",
                             [](const PyEnv& e) { return e.env->task().formula_text; })
      .def_property_readonly("predicates",
                             [](const PyEnv& e) {
                               return py::module_::import("json").attr("loads")(
                                   agrl::task::PredicatesJson(*e.env->task().predicates));
                             })
      .def("reset",
           [](PyEnv& e, uint64_t seed) {
             e.env->Reset(seed);
             return py::make_tuple(e.Observation(), e.Info());
           })
      .def("step",
           [](PyEnv& e, const py::object& action) {
             Array a = ActionArray(action, e.env->action_size());
             agrl::task::TaskEnvStep s = e.env->Step(a.data());
             return py::make_tuple(e.Observation(), s.reward, s.terminated, s.truncated, e.Info());
           })
      .def("features",
           [](const PyEnv& e) {
             auto f = e.env->features();
             return Vector(f.data(), f.size());
           })
      .def("render", [](PyEnv& e, bool overlay) {
        const agrl::render::Image& img = e.env->Render(overlay);
        py::array_t<uint8_t> out({img.height, img.width, 3});
        std::memcpy(out.mutable_data(), img.rgb.data(), img.rgb.size());
        return out;
      });
}

// Environments: n task envs stepped on threads.
void BindVectorEnv(py::module_& m) {
  py::class_<PyVectorEnv>(m, "_VectorEnv")
      .def(py::init([](const std::string& task, int n, int threads, const std::string& reward,
                       const std::string& env, int horizon, const py::dict& product) {
             auto v = std::make_unique<PyVectorEnv>();
             agrl::task::TaskEnvOptions o = EnvOptions(reward, env, horizon, product);
             v->vec = std::make_unique<agrl::task::VectorTaskEnv>(task, n, threads, o);
             return v;
           }),
           py::arg("task"), py::arg("n"), py::arg("threads"), py::arg("reward"), py::arg("env"),
           py::arg("horizon"), py::arg("product"))
      .def_property_readonly("num_envs", [](const PyVectorEnv& v) { return v.vec->size(); })
      .def_property_readonly("threads", [](const PyVectorEnv& v) { return v.vec->threads(); })
      .def_property_readonly("observation_size",
                             [](const PyVectorEnv& v) { return v.vec->observation_size(); })
      .def_property_readonly("action_size",
                             [](const PyVectorEnv& v) { return v.vec->action_size(); })
      .def_property_readonly("action_limit",
                             [](const PyVectorEnv& v) { return v.vec->env(0).action_limit(); })
      .def("reset",
           [](PyVectorEnv& v, const std::vector<uint64_t>& seeds) {
             if (static_cast<int>(seeds.size()) != v.vec->size())
               throw py::value_error("seed: expected " + std::to_string(v.vec->size()) +
                                     " seeds (one per environment), got " +
                                     std::to_string(seeds.size()));
             py::array_t<double> obs({v.vec->size(), v.vec->observation_size()});
             double* o = obs.mutable_data();
             {
               py::gil_scoped_release release;
               std::lock_guard<std::mutex> lock(v.mu);
               v.vec->Reset(seeds.data(), o);
             }
             return obs;
           })
      .def("step", [](PyVectorEnv& v, const py::object& actions) {
        const int n = v.vec->size(), na = v.vec->action_size(), no = v.vec->observation_size();
        Array a = Array::ensure(actions);
        if (!a) throw py::type_error("actions: expected an array of numbers");
        if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != na)
          throw py::value_error("actions: expected shape (" + std::to_string(n) + ", " +
                                std::to_string(na) + ")");
        py::array_t<double> obs({n, no}), rew(n), final_obs({n, no});
        py::array_t<bool> term(n), trunc(n), success(n);
        py::array_t<int32_t> q(n);
        static_assert(sizeof(bool) == sizeof(uint8_t));
        agrl::task::VectorTaskEnv::Batch b{obs.mutable_data(),
                                           rew.mutable_data(),
                                           reinterpret_cast<uint8_t*>(term.mutable_data()),
                                           reinterpret_cast<uint8_t*>(trunc.mutable_data()),
                                           reinterpret_cast<uint8_t*>(success.mutable_data()),
                                           q.mutable_data(),
                                           final_obs.mutable_data()};
        std::memset(b.final_observations, 0, sizeof(double) * static_cast<size_t>(n) * no);
        const double* actions_data = a.data();
        {
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(v.mu);
          v.vec->Step(actions_data, b);
        }
        py::dict info;
        info["q"] = q;
        info["success"] = success;
        info["final_observation"] = final_obs;
        return py::make_tuple(obs, rew, term, trunc, info);
      });
}

// Trained policies.
void BindPolicy(py::module_& m) {
  py::class_<PyPolicy>(m, "_Policy")
      .def(py::init([](const std::string& run_dir) {
        auto p = std::make_unique<PyPolicy>();
        p->files = agrl::experiment::ReadRunFiles(run_dir);
        agrl::task::TaskEnvOptions o;
        o.env = p->files.env;
        o.reward = p->files.reward;
        o.scene = p->files.scene.get();
        agrl::task::TaskEnv env(p->files.task, o);
        p->obs_size = env.observation_size();
        p->action_size = env.action_size();
        p->limit = env.action_limit();
        p->agent = agrl::experiment::LoadRunAgent(run_dir, env.task().formula(), p->obs_size,
                                                  p->action_size);
        p->in.resize(static_cast<size_t>(p->obs_size));
        p->out.resize(static_cast<size_t>(p->action_size));
        return p;
      }))
      .def_property_readonly("observation_size", [](const PyPolicy& p) { return p.obs_size; })
      .def_property_readonly("action_size", [](const PyPolicy& p) { return p.action_size; })
      .def_property_readonly("action_limit", [](const PyPolicy& p) { return p.limit; })
      .def_property_readonly("task", [](const PyPolicy& p) { return p.files.task; })
      .def_property_readonly("env", [](const PyPolicy& p) { return p.files.env; })
      .def_property_readonly("reward", [](const PyPolicy& p) { return p.files.reward; })
      .def("act", [](PyPolicy& p, const py::object& observation) {
        Array o = Array::ensure(observation);
        if (!o) throw py::type_error("observation: expected an array of numbers");
        const bool batched = o.ndim() == 2;
        if ((o.ndim() != 1 && !batched) || o.shape(o.ndim() - 1) != p.obs_size)
          throw py::value_error("observation: expected shape (" + std::to_string(p.obs_size) +
                                ",) or (n, " + std::to_string(p.obs_size) + ")");
        const py::ssize_t n = batched ? o.shape(0) : 1;
        py::array_t<double> out =
            batched ? py::array_t<double>({n, static_cast<py::ssize_t>(p.action_size)})
                    : py::array_t<double>(p.action_size);
        const double* src = o.data();
        double* dst = out.mutable_data();
        for (py::ssize_t r = 0; r < n; ++r) {
          for (int k = 0; k < p.obs_size; ++k)
            p.in[static_cast<size_t>(k)] = static_cast<float>(src[r * p.obs_size + k]);
          p.agent->Act(p.in.data(), p.out.data());
          for (int k = 0; k < p.action_size; ++k)
            dst[r * p.action_size + k] = p.out[static_cast<size_t>(k)] * p.limit;
        }
        return out;
      });
}

// Demonstration files.
void BindDemos(py::module_& m) {
  m.def(
      "load_demos",
      [](const std::string& path) {
        agrl::sim::DemoFile f;
        try {
          f = agrl::sim::ReadDemoFile(path);
        } catch (const agrl::sim::DemoFileError& e) {
          throw InputError(e);
        }
        py::dict out;
        out["env"] = f.env;
        out["formula"] = f.formula;
        out["predicates"] = py::module_::import("json").attr("loads")(f.predicates);
        out["scene"] = f.scene;
        out["env_args"] = f.env_args;
        out["feature_names"] = f.feature_names;
        py::list keys;
        for (const auto& k : f.obs_keys) keys.append(py::make_tuple(k.name, k.size));
        out["obs_keys"] = keys;
        py::list demos;
        for (const agrl::sim::DemoRecord& d : f.demos) {
          py::dict one;
          one["obs"] = Matrix(d.observations);
          one["actions"] = Matrix(d.actions);
          one["states"] = Matrix(d.states);
          one["features"] = Matrix(d.features);
          one["rewards"] = Vector(d.rewards.data(), static_cast<size_t>(d.rewards.size()));
          py::array_t<int32_t> q(d.q.size());
          for (Eigen::Index i = 0; i < d.q.size(); ++i) q.mutable_at(i) = d.q(i);
          one["q"] = q;
          demos.append(one);
        }
        out["demos"] = demos;
        return out;
      },
      py::arg("path"),
      "A demonstration file: {'demos': [{'obs', 'actions', 'states', 'features', 'rewards', "
      "'q'}], 'formula', 'predicates', 'scene', 'env', 'feature_names', 'obs_keys', "
      "'env_args'}");
}

}  // namespace

PYBIND11_MODULE(_agrl, m) {
  m.doc() = "agrl: the task language, worlds and trained policies (C++ core)";
  BindErrors(m);
  BindHost(m);
  BindFormula(m);
  BindAutomaton(m);
  BindTraces(m);
  BindProduct(m);
  BindEnv(m);
  BindVectorEnv(m);
  BindPolicy(m);
  BindDemos(m);
}
