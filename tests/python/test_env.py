"""agrl.make: Gymnasium's API, the CLI's trajectories, rendering, misuse."""

import gc
import tempfile
import unittest
import warnings

import numpy as np

import agrl
from support import TASK1, TASK2, TempDirCase, cli, read_csv


class Api(unittest.TestCase):
    def test_task_names_resolve_as_the_command_line_resolves_them(self):
        own = agrl.task_path("task1")
        self.assertTrue(own.endswith("/tasks/task1.yaml"), own)
        self.assertEqual(agrl.task_path("task1.yaml"), own)
        self.assertEqual(agrl.task_path(TASK1), TASK1)
        with self.assertRaises(agrl.FileError) as e:
            agrl.task_path("no_such_task")
        self.assertIn("'no_such_task' not found (a path, or one of agrl's tasks: ", str(e.exception))
        self.assertIn("task1, task2", str(e.exception))
        with tempfile.TemporaryDirectory() as d:  # the CLI takes the name too
            cli("rollout", "--task", "task1", "--env", "point", "--csv", d + "/r.csv")
            self.assertTrue(read_csv(d + "/r.csv"))

    def test_spaces_reset_step_info(self):
        env = agrl.make("task1")
        self.assertEqual(env.world, "arm")
        self.assertEqual(env.observation_space.shape, (20,))  # 16 + one-hot over 4 states
        self.assertEqual(env.action_space.shape, (7,))
        self.assertEqual(env.action_space.dtype, np.float64)
        np.testing.assert_array_equal(env.action_space.high, np.ones(7))
        self.assertEqual(len(env.observation_names), 20)
        obs, info = env.reset(seed=1)
        self.assertEqual(obs.shape, (20,))
        self.assertEqual(obs.dtype, np.float64)
        self.assertEqual(obs[16:].tolist(), [1, 0, 0, 0])
        self.assertEqual(set(info), {"q", "state", "reward_guard", "atom_robustness",
                                     "robustness", "success", "steps"})
        self.assertEqual((info["q"], info["state"], info["reward_guard"]), (0, "q0", "red"))
        self.assertEqual(list(info["atom_robustness"]), ["red", "green", "blue"])
        obs, reward, terminated, truncated, info = env.step(np.zeros(7))
        self.assertIsInstance(reward, float)
        self.assertIsInstance(terminated, bool)
        self.assertEqual(info["steps"], 1)
#The product 's reward in q0 is rho(s', red) = 0.05 - dist_red.
        self.assertAlmostEqual(reward, info["atom_robustness"]["red"], places=12)
        self.assertEqual(str(env.formula), "F (red & F (green & F blue))")
        self.assertEqual(env.automaton.states, ["q0", "q1", "q2", "qf"])
        self.assertIn("dist_red", env.feature_names)

    def test_an_episode_ends_by_the_horizon(self):
        env = agrl.make(TASK1, env="point", horizon=30)
        env.reset(seed=0)
        for t in range(30):
            _, _, terminated, truncated, info = env.step(np.zeros(3))
            self.assertFalse(terminated)
            self.assertEqual(truncated, t == 29)
        self.assertEqual(info["steps"], 30)
        with self.assertRaises(agrl.UsageError):
            env.step(np.zeros(3))

    def test_success_terminates_with_the_bonus(self):
        env = agrl.make(TASK1, env="point", success_bonus=7.0)
        obs, info = env.reset(seed=2)
        names = env.feature_names
        for _ in range(400):
            f = dict(zip(names, env.features()))
            region = {"q0": "red", "q1": "green", "q2": "blue"}[info["state"]]
            direction = np.array([f[f"{region}_x"], f[f"{region}_y"], f[f"{region}_z"]])
            action = np.clip(direction / max(np.linalg.norm(direction), 1e-9) * 0.5, -1, 1)
            obs, reward, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        self.assertTrue(terminated and info["success"], info)
        self.assertEqual(info["state"], "qf")
        self.assertGreater(reward, 6.0)
        self.assertGreater(info["robustness"], 0)

    def test_shaped_reward(self):
        env = agrl.make(TASK1, reward="shaped", env="point")
        obs, _ = env.reset(seed=0)
        self.assertEqual(obs.shape, (12,))  # the world's observation only
        _, reward, _, _, info = env.step(np.zeros(3))
        self.assertIn("q", info)
        # shaped-plus: one 0/1 per region reached after the world's observation.
        plus = agrl.make(TASK1, reward="shaped-plus", env="point")
        obs, _ = plus.reset(seed=0)
        self.assertEqual(obs.shape, (15,))
        np.testing.assert_array_equal(obs[12:], np.zeros(3))
        with self.assertRaises(ValueError):
            agrl.make(TASK1, reward="shaped-minus", env="point")

    def test_misuse(self):
        env = agrl.make(TASK1, env="point")
        with self.assertRaises(agrl.UsageError):
            env.step(np.zeros(3))
        env.reset(seed=0)
        with self.assertRaises(ValueError):
            env.step(np.zeros(4))
        with self.assertRaises(agrl.UsageError) as c:
            env.step([0.0, float("nan"), 0.0])
        self.assertIn("action[1]", str(c.exception))
        with self.assertRaises(TypeError):
            env.step("left")
        with self.assertRaises(ValueError):
            env.reset(seed=-1)
        with self.assertRaises(ValueError):
            env.reset(options={"q": 1})
        with self.assertRaises(ValueError):
            agrl.make(TASK1, reward="dense")
        with self.assertRaises(ValueError):
            agrl.make(TASK1, render_mode="human")
        with self.assertRaises(TypeError):
            agrl.make(TASK1, success_bonnus=3)
        with self.assertRaises(agrl.Error) as c:
            agrl.make("no_such_task")
        self.assertIn("task1", str(c.exception))

    def test_bad_task_file_is_located(self):
        path = "/tmp/agrl_py_bad_task.yaml"
        with open(path, "w") as f:
            f.write("env: point\nformula: F (red &\n")
        with self.assertRaises(agrl.Error) as c:
            agrl.make(path)
        self.assertIn(path + ":2:", str(c.exception))

    def test_returned_arrays_are_not_overwritten(self):
        env = agrl.make(TASK1, env="point")
        obs0, _ = env.reset(seed=3)
        keep = obs0.copy()
        f0 = env.features()
        keep_f = f0.copy()
        for _ in range(5):
            env.step(np.ones(3))
        gc.collect()
        np.testing.assert_array_equal(obs0, keep)
        np.testing.assert_array_equal(f0, keep_f)


class Determinism(TempDirCase):
    def rollout(self, task, env_name, seed):
        csv = self.path(f"{env_name}{seed}.csv")
        cli("rollout", "--task", task, "--env", env_name, "--policy", "zero", "--seed", seed,
            "--csv", csv)
        return read_csv(csv)

    def test_same_trajectory_as_cli_rollout(self):
        for task, env_name, seed, action_size in [(TASK1, "point", 5, 3), (TASK2, "arm", 11, 7)]:
            header, rows = self.rollout(task, env_name, seed)
            env = agrl.make(task, env=env_name)
            self.assertEqual(header[1:-1], env.feature_names)
            obs, info = env.reset(seed=seed)
            for t, row in enumerate(rows):
                if t > 0:
                    obs, _, terminated, truncated, info = env.step(np.zeros(action_size))
                self.assertEqual(env.features().tolist(), [float(v) for v in row[1:-1]], (task, t))
                self.assertEqual(info["state"], row[-1])
            self.assertTrue(terminated or truncated)

    def test_same_seed_same_episode_and_seed_sequence(self):
        a, b = agrl.make(TASK1), agrl.make(TASK1)
        rng = np.random.default_rng(0)
        actions = rng.uniform(-1, 1, size=(40, 7))
        oa, _ = a.reset(seed=9)
        ob, _ = b.reset(seed=9)
        for act in actions:
            ra = a.step(act)
            rb = b.step(act)
            np.testing.assert_array_equal(ra[0], rb[0])
            self.assertEqual(ra[1], rb[1])
#reset() without a seed continues the sequence reset(seed = 9) started.
        np.testing.assert_array_equal(a.reset()[0], b.reset()[0])
        self.assertFalse(np.array_equal(a.reset()[0], a.reset(seed=9)[0]))


class Render(unittest.TestCase):
    def test_frames(self):
        env = agrl.make(TASK1, env="point", render_mode="rgb_array", width=320, height=160)
        env.reset(seed=0)
        frame = env.render()
        self.assertEqual(frame.shape, (160, 320, 3))
        self.assertEqual(frame.dtype, np.uint8)
        view = env.render(overlay=False)
        self.assertEqual(view.ndim, 3)
        self.assertEqual(view.shape[0], 160)
        self.assertGreater(frame.std(), 5)  # a picture, not a blank frame
        keep = frame.copy()
        env.step(np.ones(3))
        env.render()
        np.testing.assert_array_equal(frame, keep)

    def test_no_render_mode(self):
        env = agrl.make(TASK1, env="point")
        env.reset(seed=0)
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            self.assertIsNone(env.render())
        self.assertEqual(len(w), 1)


if __name__ == "__main__":
    unittest.main()
