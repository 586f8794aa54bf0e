"""agrl.ProductWrapper around a user's environment: the product agrl
trains on, and its counterfactual transitions."""

import unittest

import numpy as np

import agrl
from support import TASK1

PREDICATES = {"red": "dist_red < 0.05", "green": "dist_green < 0.05", "blue": "dist_blue < 0.05"}


class Line:
    """A user's own environment (no agrl): a point on a line, a region at
    x = 1 and one at x = 2, Gymnasium's API."""

    def __init__(self):
        self.observation_space = agrl.Box(-10, 10, (1,))
        self.action_space = agrl.Box(-0.5, 0.5, (1,))

    def reset(self, *, seed=None, options=None):
        self.x = 0.0
        self.t = 0
        return np.array([self.x]), {"inner": True}

    def step(self, action):
        self.x += float(np.clip(action[0], -0.5, 0.5))
        self.t += 1
        return np.array([self.x]), -1.0, self.x < -1, self.t >= 20, {}


def line_features(obs):
    return {"d1": abs(obs[0] - 1.0), "d2": abs(obs[0] - 2.0)}


class WrapperTest(unittest.TestCase):
    def test_equals_agrl_own_product(self):
        """Around agrl's own world with reward="fsa", the wrapper's reward, q
        and ends equal the product's."""
        inner = agrl.make(TASK1, env="point")
        env = agrl.ProductWrapper(agrl.make(TASK1, env="point", reward="shaped"),
                                  "F (red & F (green & F blue))",
                                  feature_fn=None, predicates=PREDICATES)
        shaped = env.env
        env.feature_fn = lambda obs: shaped.features()
        env.feature_names = shaped.feature_names
        rng = np.random.default_rng(2)
        for seed in range(3):
            o_ref, i_ref = inner.reset(seed=seed)
            o, i = env.reset(seed=seed)
            np.testing.assert_array_equal(o, o_ref)
            self.assertEqual(i["q"], i_ref["q"])
            for _ in range(100):
                a = rng.uniform(-1, 1, 3)
                ref = inner.step(a)
                got = env.step(a)
                np.testing.assert_array_equal(got[0], ref[0])
                self.assertEqual(got[1], ref[1])
                self.assertEqual(got[2:4], ref[2:4])
                self.assertEqual(got[4]["q"], ref[4]["q"])
                if ref[2] or ref[3]:
                    break

    def test_users_environment_and_counterfactuals(self):
        env = agrl.ProductWrapper(Line(), "F (near1 & F near2)", line_features,
                                  predicates={"near1": "d1 < 0.1", "near2": "d2 < 0.1"},
                                  counterfactual=True, success_bonus=5.0)
        self.assertEqual(env.observation_space.shape, (4,))  # x, one-hot over q0 q1 qf
        obs, info = env.reset(seed=0)
        self.assertEqual(obs.tolist(), [0.0, 1.0, 0.0, 0.0])
        self.assertTrue(info["inner"])
        self.assertEqual(info["reward_guard"], "near1")
        obs, r, term, trunc, info = env.step([0.5])
        self.assertAlmostEqual(r, 0.1 - 0.5)  # rho(x = 0.5, near1) = 0.1 - |0.5 - 1|
        q_from, q_next, rewards, terminal = info["counterfactual"]
        self.assertEqual(q_from.tolist(), [0, 1])
        self.assertEqual(q_next.tolist(), [0, 1])
        self.assertAlmostEqual(rewards[0], r)
        # In q1 the reward is rho(near2), clipped to [-rho_max, rho_max] (rho_max 1).
        self.assertAlmostEqual(rewards[1], max(-1.0, 0.1 - 1.5))
        self.assertEqual(env.counterfactual_observations(np.array([0.5])).shape, (2, 4))
        obs, r, term, trunc, info = env.step([0.5])  # x = 1: near1
        self.assertEqual(info["state"], "q1")
        self.assertAlmostEqual(r, 0.1)
        q_from, q_next, rewards, terminal = info["counterfactual"]
        self.assertEqual(q_next.tolist(), [1, 1])
        env.step([0.5])
        obs, r, term, trunc, info = env.step([0.5])  # x = 2: near2, qf
        self.assertTrue(term and info["success"])
        self.assertAlmostEqual(r, 0.1 + 5.0)
        self.assertEqual(obs[1:].tolist(), [0, 0, 1])

    def test_inner_termination_is_a_failure(self):
        env = agrl.ProductWrapper(Line(), "F near1", line_features,
                                  predicates={"near1": "d1 < 0.1"}, failure_penalty=3.0)
        env.reset()
        env.step([-0.5])
        env.step([-0.5])
        _, r, term, _, _ = env.step([-0.5])
        self.assertTrue(term)
        self.assertAlmostEqual(r, max(-1.0, 0.1 - 2.5) - 3.0)

    def test_errors(self):
        with self.assertRaises(agrl.FormulaError):
            agrl.ProductWrapper(Line(), "F near1 &", line_features)
        env = agrl.ProductWrapper(Line(), "F near3", line_features,
                                  predicates={"near3": "d3 < 0.1"})
        with self.assertRaises(agrl.FormulaError) as c:
            env.reset()
        self.assertIn("d3", str(c.exception))
        seq = agrl.ProductWrapper(Line(), "F near1", lambda o: [abs(o[0] - 1)],
                                  predicates={"near1": "d1 < 0.1"})
        with self.assertRaises(ValueError):
            seq.reset()
        with self.assertRaises(TypeError):
            agrl.ProductWrapper(Line(), "F near1", line_features,
                                predicates={"near1": "d1 < 0.1"}, bonus=1).reset()


class Gymnasium(unittest.TestCase):
    def test_to_gymnasium_with_a_stand_in(self):
        """to_gymnasium against a minimal stand-in for gymnasium (not a Debian
        package): the class, the spaces, and the calls it forwards."""
        import sys
        import types
        fake = types.ModuleType("gymnasium")

        class Env:
            def reset(self, *, seed=None, options=None):
                self.seeded = seed

        class Box:
            def __init__(self, low, high, shape, dtype):
                self.low, self.high, self.shape, self.dtype = low, high, shape, dtype

        fake.Env = Env
        fake.spaces = types.SimpleNamespace(Box=Box)
        sys.modules["gymnasium"] = fake
        try:
            env = agrl.to_gymnasium(agrl.make(TASK1, env="point"))
        finally:
            del sys.modules["gymnasium"]
        self.assertIsInstance(env, Env)
        self.assertEqual(env.action_space.shape, (3,))
        obs, info = env.reset(seed=4)
        self.assertEqual(env.seeded, 4)
        self.assertEqual(len(env.step(np.zeros(3))), 5)


if __name__ == "__main__":
    unittest.main()
