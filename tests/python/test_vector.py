"""agrl.VectorEnv: the same as n single envs, in threads, thread-safe."""

import threading
import unittest

import numpy as np

import agrl
from support import TASK1



class VectorTest(unittest.TestCase):
    def test_matches_single_envs_and_thread_counts(self):
        n, steps = 5, 60
        rng = np.random.default_rng(3)
        actions = rng.uniform(-1, 1, size=(steps, n, 7))
        results = {}
        for threads in (1, 2, 3):
            v = agrl.VectorEnv(TASK1, n, threads=threads)
            self.assertEqual(v.threads, threads)
            obs, info = v.reset(seed=100)
            self.assertEqual(obs.shape, (n, 20))
            rows = [obs]
            for a in actions:
                o, r, term, trunc, info = v.step(a)
                rows.append((o, r, term, trunc, info["q"], info["final_observation"]))
            results[threads] = rows
        for threads in (2, 3):
            np.testing.assert_array_equal(results[threads][0], results[1][0])
            for a, b in zip(results[threads][1:], results[1][1:]):
                for x, y in zip(a, b):
                    np.testing.assert_array_equal(x, y)
        singles = [agrl.make(TASK1) for _ in range(n)]
        first = np.stack([singles[i].reset(seed=100 + i)[0] for i in range(n)])
        np.testing.assert_array_equal(first, results[1][0])
        alive, ended = [True] * n, 0
        for t in range(steps):
            for i in range(n):
                if not alive[i]:
                    continue  # reset from the vector's own seed sequence
                o, r, term, trunc, info = singles[i].step(actions[t, i])
                vo, vr, vterm, vtrunc, vq, vfinal = results[1][t + 1]
                self.assertEqual(r, vr[i])
                self.assertEqual((term, trunc), (bool(vterm[i]), bool(vtrunc[i])))
                self.assertEqual(info["q"], vq[i])
                if term or trunc:
                    np.testing.assert_array_equal(o, vfinal[i])
                    alive[i] = False
                    ended += 1
                else:
                    np.testing.assert_array_equal(o, vo[i])
        self.assertGreater(ended, 0)  # random arm actions hit the table: autoresets were checked

    def test_autoreset_keeps_the_final_observation(self):
        v = agrl.VectorEnv(TASK1, 3, threads=2, env="point", horizon=10)
        single = agrl.make(TASK1, env="point", horizon=10)
        v.reset(seed=7)
        single.reset(seed=7)
        for t in range(10):
            o, r, term, trunc, info = v.step(np.zeros((3, 3)))
            so, *_ = single.step(np.zeros(3))
        self.assertTrue(trunc.all())
        np.testing.assert_array_equal(info["final_observation"][0], so)
        self.assertFalse(np.array_equal(o[0], so))  # env 0 was reset at once
        o2, *_ = v.step(np.zeros((3, 3)))  # and steps on without a reset() call
        self.assertEqual(o2.shape, (3, 16))

    def test_a_seed_per_environment(self):
        v = agrl.VectorEnv(TASK1, 3, env="point")
        obs, _ = v.reset(seed=[5, 9, 5])
        single = agrl.make(TASK1, env="point")
        np.testing.assert_array_equal(obs[1], single.reset(seed=9)[0])
        np.testing.assert_array_equal(obs[0], obs[2])
        np.testing.assert_array_equal(v.reset(seed=4)[0][2], single.reset(seed=6)[0])
        with self.assertRaises(ValueError):
            v.reset(seed=[1, 2])
        with self.assertRaises(ValueError):
            v.reset(seed=[1, -2, 3])

    def test_spaces_and_errors(self):
        v = agrl.VectorEnv(TASK1, 2, env="point")
        self.assertEqual(v.action_space.shape, (2, 3))
        self.assertEqual(v.single_observation_space.shape, (16,))
        with self.assertRaises(agrl.UsageError):
            v.step(np.zeros((2, 3)))  # before reset
        v.reset(seed=0)
        with self.assertRaises(ValueError):
            v.step(np.zeros((3, 3)))
        before, *_ = v.step(np.zeros((2, 3)))
        bad = np.zeros((2, 3))
        bad[1, 2] = np.nan
        with self.assertRaises(agrl.UsageError) as c:
            v.step(bad)
        self.assertIn("actions[1][2]", str(c.exception))
        # Nothing moved: the next step is the one the refused step would have been.
        single = agrl.make(TASK1, env="point")
        single.reset(seed=1)
        single.step(np.zeros(3))
        after, *_ = v.step(np.zeros((2, 3)))
        np.testing.assert_array_equal(after[1], single.step(np.zeros(3))[0])
        with self.assertRaises(agrl.Error):
            agrl.VectorEnv(TASK1, 0)
        with self.assertRaises(agrl.Error):
            agrl.VectorEnv(TASK1, 2, threads=0)

    def test_python_threads(self):
        """Several Python threads stepping their own and a shared VectorEnv:
        the GIL is released while stepping, and the results are those of
        stepping alone."""
        rng = np.random.default_rng(5)
        actions = rng.uniform(-1, 1, size=(40, 2, 7))

        def run(v, out):
            v.reset(seed=1)
            acc = []
            for a in actions:
                acc.append(v.step(a)[0])
            out.append(np.stack(acc))

        alone = []
        run(agrl.VectorEnv(TASK1, 2, threads=2), alone)
        outs = []
        threads = [threading.Thread(target=run, args=(agrl.VectorEnv(TASK1, 2, threads=2), outs))
                   for _ in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(len(outs), 3)
        for o in outs:
            np.testing.assert_array_equal(o, alone[0])
        # One env shared by two threads: each step is whole (no torn batch).
        shared = agrl.VectorEnv(TASK1, 2, threads=2)
        shared.reset(seed=1)
        errors = []

        def hammer():
            try:
                for _ in range(50):
                    o, r, *_ = shared.step(np.zeros((2, 7)))
                    assert o.shape == (2, 20) and np.isfinite(o).all()
            except Exception as e:  # noqa: BLE001 (reported below)
                errors.append(e)

        hs = [threading.Thread(target=hammer) for _ in range(2)]
        for h in hs:
            h.start()
        for h in hs:
            h.join()
        self.assertEqual(errors, [])


if __name__ == "__main__":
    unittest.main()
