"""The task language from Python: parse, Automaton, robustness, run, and
the same numbers as `agrl fsa --json` and `agrl robustness --json`."""

import gc
import unittest

import numpy as np

import agrl
from support import TASK1, TempDirCase, cli, cli_json

PREDICATES = {"red": "dist_red < 0.05", "green": "dist_green < 0.05", "blue": "dist_blue < 0.05"}
TASK1_FORMULA = "F (red & F (green & F blue))"


class Version(unittest.TestCase):
    def test_one_version_everywhere(self):
        # The package, its C++ extension and the CLI are the same build.
        self.assertEqual(agrl.__version__, agrl._agrl.__version__)
        self.assertEqual(cli("--version").strip(), "agrl " + agrl.__version__)
        self.assertRegex(agrl.__version__, r"^[0-9]+\.[0-9]+\.[0-9]+$")


class Parse(unittest.TestCase):
    def test_formula(self):
        f = agrl.parse(TASK1_FORMULA, PREDICATES)
        self.assertEqual(str(f), TASK1_FORMULA)
        self.assertEqual(f.atoms, ["red", "green", "blue"])
        self.assertEqual(f.features, ["dist_red", "dist_green", "dist_blue"])
        self.assertEqual(f.predicates, PREDICATES)
        self.assertFalse(f.is_state_formula)
        self.assertTrue(agrl.parse("a & !b").is_state_formula)
        self.assertEqual(agrl.parse("F a"), agrl.parse("F (a)"))
        self.assertEqual(repr(agrl.parse("F a")), "agrl.Formula('F a')")

    def test_error_is_the_caret_diagnostic(self):
        with self.assertRaises(agrl.FormulaError) as c:
            agrl.parse("F (red &\n  green")
        e = c.exception
        self.assertIsInstance(e, ValueError)
        self.assertEqual((e.line, e.column), (2, 8))
        self.assertIn("formula:2:8: error:", str(e))
        self.assertIn("\n  green\n       ^", str(e))

    def test_unknown_predicate_and_bad_predicate(self):
        with self.assertRaises(agrl.FormulaError) as c:
            agrl.parse("F red & F yellow", {"red": "dist_red < 0.05"})
        self.assertIn("yellow", str(c.exception))
        self.assertEqual(c.exception.column, 11)
        with self.assertRaises(agrl.FormulaError) as c:
            agrl.parse("F red", {"red": "dist_red <"})
        self.assertIn("predicate red", str(c.exception))
        with self.assertRaises(agrl.FormulaError):
            agrl.parse("G red")  # outside the co-safe fragment

    def test_types(self):
        with self.assertRaises(TypeError):
            agrl.parse(3)
        with self.assertRaises(TypeError):
            agrl.parse("F a", {"a": 1})


class AutomatonTest(TempDirCase):
    def test_json_equals_cli(self):
        for text in [TASK1_FORMULA, "F red & F green & F blue", "!a U b", "F (a & X b)",
                     "(F a | F b) & !c U d"]:
            a = agrl.Automaton(agrl.parse(text))
            self.assertEqual(a.to_json(), cli("fsa", text, "--json"), text)
            self.assertEqual(agrl.Automaton(text).to_json(), a.to_json())

    def test_json_with_predicates_equals_cli(self):
        path = self.path("preds.yaml")
        with open(path, "w") as f:
            f.write("predicates:\n" + "".join(f"  {k}: {v!r}\n" for k, v in PREDICATES.items()))
        a = agrl.Automaton(agrl.parse(TASK1_FORMULA, PREDICATES))
        self.assertEqual(a.to_json(), cli("fsa", TASK1_FORMULA, "--predicates", path, "--json"))

    def test_states_edges_and_steps(self):
        a = agrl.Automaton(agrl.parse(TASK1_FORMULA, PREDICATES))
        self.assertEqual(a.states, ["q0", "q1", "q2", "qf"])
        self.assertEqual((a.initial, a.final, a.trap), (0, 3, None))
        self.assertEqual(a.atoms, ["red", "green", "blue"])
        self.assertEqual([a.reward_guard(q) for q in range(4)], ["red", "green", "blue", "false"])
        self.assertIn((0, 1, "red & !green"), a.edges)
        self.assertEqual(a.step(0, {"red": True}), 1)
        self.assertEqual(a.step(0, [True, True, True]), 3)
        self.assertEqual(a.step(1, 0b010), 2)
        self.assertEqual(a.step(2, {"green": True}), 2)
        with self.assertRaises(KeyError):
            a.step(0, {"yellow": True})
        with self.assertRaises(ValueError):
            a.step(0, [True])
        with self.assertRaises(IndexError):
            a.step(7, 0)
        self.assertTrue(a.to_dot().startswith("digraph"))
        trap = agrl.Automaton("!a U b")
        self.assertIsNotNone(trap.trap)
        self.assertEqual(trap.state_name(trap.trap), "trap")

    def test_too_many_states(self):
        with self.assertRaises(agrl.Error) as c:
            agrl.Automaton(" & ".join(f"F a{i}" for i in range(8)), max_states=10)
        self.assertIn("10", str(c.exception))


def random_trace(steps, seed=1):
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, steps)[:, None]
    base = np.abs(np.sin(6 * t + rng.uniform(0, 3, size=(1, 3)))) * 0.3
    return base + rng.normal(0, 0.01, size=(steps, 3))


class Robustness(TempDirCase):
    names = ["dist_red", "dist_green", "dist_blue"]
    formula = "F (dist_red < 0.05 & F (dist_green < 0.05 & F dist_blue < 0.05))"

    def write_csv(self, trace):
        path = self.path("trace.csv")
        with open(path, "w") as f:
            f.write(",".join(self.names) + "\n")
            for row in trace:
                f.write(",".join(repr(float(v)) for v in row) + "\n")
        return path

    def test_equals_cli(self):
        for seed in range(4):
            trace = random_trace(300, seed)
            out = cli_json("robustness", self.formula, "--trace", self.write_csv(trace), "--json")
            self.assertEqual(agrl.robustness(self.formula, trace, self.names), out["robustness"])
            self.assertEqual(agrl.satisfied(self.formula, trace, self.names), out["satisfied"])
            r = agrl.run(agrl.Automaton(self.formula), trace, self.names)
            self.assertEqual(r["steps_to_accept"], out["steps_to_accept"])
            self.assertEqual(r["accepted"], out["accepted"])
            self.assertEqual(r["q"].shape, (300,))
            out1 = cli_json("robustness", self.formula, "--trace", self.write_csv(trace), "--json",
                            "--rho-max", "1")
            self.assertEqual(agrl.robustness(self.formula, trace, self.names, rho_max=1.0),
                             out1["robustness"])

    def test_layouts_give_the_same_value(self):
        trace = random_trace(500)
        expected = agrl.robustness(self.formula, trace, self.names)
        wide = np.concatenate([trace, np.zeros((500, 2))], axis=1)
        for view in [np.asfortranarray(trace), wide[:, :3], trace[::1], trace.astype(np.float32),
                     trace.tolist()]:
            rho = agrl.robustness(self.formula, view, self.names)
            if isinstance(view, np.ndarray) and view.dtype == np.float32:
                self.assertAlmostEqual(rho, expected, places=6)
            else:
                self.assertEqual(rho, expected)
        # Every other step: a view with a row stride of 2 rows.
        self.assertEqual(agrl.robustness(self.formula, trace[::2], self.names),
                         agrl.robustness(self.formula, np.ascontiguousarray(trace[::2]), self.names))

    def test_returned_arrays_own_their_memory(self):
        trace = random_trace(50)
        r = agrl.run(agrl.Automaton(self.formula), trace, self.names)
        q = r["q"]
        expected = q.copy()
        del r, trace
        gc.collect()
        agrl.run(agrl.Automaton(self.formula), random_trace(50, 9), self.names)
        self.assertTrue(q.flags.owndata)
        np.testing.assert_array_equal(q, expected)

    def test_errors(self):
        trace = random_trace(10)
        with self.assertRaises(ValueError):
            agrl.robustness(self.formula, trace, self.names[:2])
        with self.assertRaises(ValueError):
            agrl.robustness(self.formula, trace[0], self.names)
        with self.assertRaises(ValueError):
            agrl.robustness(self.formula, np.zeros((0, 3)), self.names)
        with self.assertRaises(TypeError):
            agrl.robustness(self.formula, "abc", self.names)
        with self.assertRaises(agrl.FormulaError) as c:
            agrl.robustness("F dist_yellow < 0.1", trace, self.names)
        self.assertIn("dist_yellow", str(c.exception))
        with self.assertRaises(agrl.FormulaError) as c:
            agrl.robustness("F red", trace, self.names)
        self.assertIn("no definition", str(c.exception))
        f = agrl.parse("F red", {"red": "dist_red < 0.05"})
        self.assertEqual(agrl.robustness(f, trace, self.names),
                         agrl.robustness("F dist_red < 0.05", trace, self.names))

    def test_robustness_of_a_rollout_equals_cli(self):
        csv = self.path("rollout.csv")
        cli("rollout", "--task", TASK1, "--env", "point", "--policy", "random", "--seed", 4,
            "--csv", csv)
        with open(csv) as f:
            header = f.readline().strip().split(",")
            rows = [line.strip().split(",") for line in f]
        names = header[1:-1]
        trace = np.array([[float(v) for v in r[1:-1]] for r in rows])
        only = self.path("features.csv")
        with open(only, "w") as f:
            f.write(",".join(names) + "\n")
            for r in rows:
                f.write(",".join(r[1:-1]) + "\n")
        preds = self.path("preds.yaml")
        with open(preds, "w") as f:
            f.write("predicates:\n" + "".join(f"  {k}: {v!r}\n" for k, v in PREDICATES.items()))
        out = cli_json("robustness", TASK1_FORMULA, "--trace", only, "--predicates", preds, "--json")
        phi = agrl.parse(TASK1_FORMULA, PREDICATES)
        self.assertEqual(agrl.robustness(phi, trace, names), out["robustness"])
        r = agrl.run(agrl.Automaton(phi), trace, names)
        a = agrl.Automaton(phi)
        self.assertEqual([a.state_name(q) for q in r["q"]], [row[-1] for row in rows])


if __name__ == "__main__":
    unittest.main()
