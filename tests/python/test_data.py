"""Demonstration files and trained runs from Python: load_demos, and
agrl.Policy evaluated as `agrl eval` evaluates it."""

import os
import shutil
import tempfile
import unittest

import numpy as np

import agrl
from support import TASK1, cli, cli_json


class Trained(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="agrl_py_run_")
        cls.run_dir = os.path.join(cls.tmp, "run")
        # Behaviour cloning and a short DDPG run on the point world, seeded.
        cli("train", "--task", TASK1, "--env", "point", "--steps", 4000, "--seed", 1,
            "--out", cls.run_dir)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_policy_evaluates_as_the_cli(self):
        policy = agrl.Policy(self.run_dir)
        for episodes, seed in [(10, 0), (6, 3)]:
            expected = cli_json("eval", self.run_dir, "--episodes", episodes, "--seed", seed, "--json")
            got = policy.evaluate(episodes=episodes, seed=seed)
            for key in ("episodes", "success_rate", "steps_to_finish_mean", "robustness_mean",
                        "robustness_std"):
                self.assertEqual(got[key], expected[key], key)
        self.assertGreater(expected["success_rate"], 0)  # the run learnt something to compare
        # The held-out scenes agrl experiment reports: --eval-seed.
        expected = cli_json("eval", self.run_dir, "--episodes", 6, "--eval-seed", 2, "--json")
        self.assertEqual(expected["scenes"], "held-out")
        got = policy.evaluate(episodes=6, eval_seed=2)
        for key in ("success_rate", "steps_to_finish_mean", "robustness_mean", "robustness_std"):
            self.assertEqual(got[key], expected[key], key)
        self.assertNotEqual(got["robustness_mean"], policy.evaluate(episodes=6, seed=2)["robustness_mean"])

    def test_policy_by_hand(self):
        policy = agrl.Policy(self.run_dir)
        env = policy.make_env()
        self.assertEqual(policy.action_space.shape, env.action_space.shape)
        obs, _ = env.reset(seed=700000)
        batch = np.stack([obs, obs])
        single = policy.act(obs)
        self.assertEqual(single.shape, (3,))
        np.testing.assert_array_equal(policy.act(batch), np.stack([single, single]))
        self.assertTrue(np.all(np.abs(single) <= env.action_space.high))
        with self.assertRaises(ValueError):
            policy.act(np.zeros(5))

    def test_bad_run_directories(self):
        with self.assertRaises(agrl.Error) as c:
            agrl.Policy(self.tmp + "/nothing")
        self.assertIn("not a run directory", str(c.exception))
        broken = os.path.join(self.tmp, "broken")
        shutil.copytree(self.run_dir, broken)
        with open(os.path.join(broken, "checkpoints", "final.h5"), "wb") as f:
            f.write(b"not hdf5")
        with self.assertRaises(agrl.Error) as c:
            agrl.Policy(broken)
        self.assertIn("final.h5", str(c.exception))

    def test_load_demos(self):
        path = os.path.join(self.run_dir, "demos.h5")
        info = cli_json("demos", "info", path, "--json")
        d = agrl.load_demos(path)
        self.assertEqual(len(d["demos"]), info["demos"])
        self.assertEqual([len(x["actions"]) for x in d["demos"]], info["lengths"])
        self.assertEqual(d["formula"], info["formula"])
        self.assertEqual(d["env"], "point")
        self.assertEqual(d["predicates"]["red"], "dist_red < 0.05")
        self.assertIn("regions", d["scene"])
        demo = d["demos"][0]
        n = len(demo["actions"])
        self.assertEqual(demo["obs"].shape, (n + 1, 12))
        self.assertEqual(demo["features"].shape, (n + 1, len(d["feature_names"])))
        self.assertEqual(demo["q"].shape, (n + 1,))
        self.assertEqual(demo["rewards"].shape, (n,))
        self.assertEqual(sum(size for _, size in d["obs_keys"]), 12)
        # The recorded run of the automaton is the one agrl.run computes.
        phi = agrl.parse(d["formula"], d["predicates"])
        r = agrl.run(agrl.Automaton(phi), demo["features"], d["feature_names"])
        np.testing.assert_array_equal(r["q"], demo["q"])
        self.assertTrue(r["accepted"])
        self.assertGreater(agrl.robustness(phi, demo["features"], d["feature_names"]), 0)
        obs = demo["obs"]
        del d, demo
        self.assertTrue(np.isfinite(obs).all())  # the arrays outlive the dict

    def test_bad_demo_files(self):
        with self.assertRaises(agrl.Error):
            agrl.load_demos(os.path.join(self.tmp, "missing.h5"))
        bad = os.path.join(self.tmp, "bad.h5")
        with open(bad, "w") as f:
            f.write("hello")
        with self.assertRaises(agrl.Error) as c:
            agrl.load_demos(bad)
        self.assertIn("bad.h5", str(c.exception))


if __name__ == "__main__":
    unittest.main()
