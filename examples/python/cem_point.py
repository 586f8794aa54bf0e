#!/usr/bin/env python3
"""A NumPy-only learner on agrl's product MDP: the cross-entropy method over
linear policies, on the point world, for the task F red (reach the red
disk). The reward is the automaton's (rho(s', D_q)); a population of
policies runs at once in agrl.VectorEnv's C++ threads.

    PYTHONPATH=build/python python3 examples/python/cem_point.py

--check exits 1 unless the final policy succeeds in at least 90 % of 50
seeded episodes (the test suite runs it so).
"""

import argparse
import os
import sys
import time

import numpy as np

import agrl

HERE = os.path.dirname(os.path.abspath(__file__))


def returns(vec, thetas, episodes, seed, horizon):
    """The mean return of each policy theta_i over `episodes` episodes, all
    at once: environment i * episodes + j runs policy i. a = limit tanh(W obs + b)."""
    # The same episodes for every candidate (common random numbers): only
    # the policies differ.
    obs, _ = vec.reset(seed=[seed + j for _ in range(len(thetas)) for j in range(episodes)])
    n, obs_size = obs.shape
    na = vec.single_action_space.shape[0]
    per_env = np.repeat(thetas, episodes, axis=0)
    w, b = per_env[:, :na * obs_size].reshape(n, na, obs_size), per_env[:, na * obs_size:]
    total = np.zeros(n)
    steps = 0
    alive = np.ones(n, dtype=bool)
    success = np.zeros(n, dtype=bool)
    limit = vec.single_action_space.high
    for _ in range(horizon):
        actions = limit * np.tanh(np.einsum("nao,no->na", w, obs) + b)
        obs, reward, terminated, truncated, info = vec.step(actions)
        steps += int(alive.sum())
        total += np.where(alive, reward, 0.0)
        success |= alive & info["success"]
        alive &= ~(terminated | truncated)
        if not alive.any():
            break
    return total.reshape(-1, episodes).mean(axis=1), success.mean(), steps


def evaluate(task, theta, episodes, seed):
    """Success rate and mean steps of one policy over seeded episodes."""
    env = agrl.make(task)
    na, no = env.action_space.shape[0], env.observation_space.shape[0]
    w, b = theta[:na * no].reshape(na, no), theta[na * no:]
    successes, steps = 0, []
    for e in range(episodes):
        obs, info = env.reset(seed=seed + e)
        while True:
            obs, _, terminated, truncated, info = env.step(
                env.action_space.high * np.tanh(w @ obs + b))
            if terminated or truncated:
                break
        successes += info["success"]
        if info["success"]:
            steps.append(info["steps"])
    return successes / episodes, (float(np.mean(steps)) if steps else float("nan"))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default=os.path.join(HERE, "reach_red.yaml"))
    p.add_argument("--population", type=int, default=100)
    p.add_argument("--elite", type=int, default=10)
    p.add_argument("--episodes", type=int, default=4, help="episodes per candidate policy")
    p.add_argument("--iterations", type=int, default=100)
    p.add_argument("--std", type=float, default=0.5, help="initial standard deviation")
    p.add_argument("--extra-std", type=float, default=0.2,
                   help="added to the elite's deviation each iteration (keeps exploring)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--check", action="store_true", help="exit 1 below 90 %% success")
    args = p.parse_args(argv)

    start = time.time()
    vec = agrl.VectorEnv(args.task, args.population * args.episodes)
    na = vec.single_action_space.shape[0]
    no = vec.single_observation_space.shape[0]
    dim = na * no + na
    rng = np.random.default_rng(args.seed)
    mean, std = np.zeros(dim), np.full(dim, args.std)
    steps = 0
    for it in range(args.iterations):
        thetas = mean + std * rng.standard_normal((args.population, dim))
        total, success, n = returns(vec, thetas, args.episodes, seed=10000 * it, horizon=100)
        steps += n
        elite = thetas[np.argsort(total)[-args.elite:]]
        mean, std = elite.mean(axis=0), elite.std(axis=0) + args.extra_std
        if it % 10 == 9 or it == 0:
            print(f"iteration {it + 1:3d}: return mean {total.mean():8.2f}  best {total.max():7.2f}  "
                  f"success {success:4.0%}")
    rate, mean_steps = evaluate(args.task, mean, episodes=50, seed=123456)
    print(f"final policy: {rate:.0%} success over 50 seeded episodes, {mean_steps:.1f} steps to "
          f"finish; {time.time() - start:.1f} s, {steps} env steps")
    if args.check and rate < 0.9:
        print("below 90 % success", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
