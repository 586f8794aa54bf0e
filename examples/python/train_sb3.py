#!/usr/bin/env python3
"""Stable-Baselines3 on an agrl task: SAC (or TD3) on the product MDP of
agrl's world and the task's automaton, then its success over seeded
episodes, as `agrl eval` counts it.

Not run by the test suite: Stable-Baselines3 and gymnasium are not Debian
packages. Where they are installed (pip install stable-baselines3):

    PYTHONPATH=build/python python3 examples/python/train_sb3.py --task task1 --env point \\
        --steps 100000

The two lines that make an agrl environment a gymnasium.Env, which SB3
checks for, are:

    import agrl
    env = agrl.to_gymnasium(agrl.make("task1"))
"""

import argparse
import sys

import numpy as np

import agrl


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="task1")
    p.add_argument("--env", default="point", help="arm or point")
    p.add_argument("--algo", default="sac", choices=["sac", "td3"])
    p.add_argument("--steps", type=int, default=100_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--episodes", type=int, default=50)
    p.add_argument("--save", default=None, help="save the SB3 model here (.zip)")
    args = p.parse_args(argv)

    try:
        import stable_baselines3 as sb3
    except ImportError:
        print("train_sb3.py needs stable-baselines3 (pip install stable-baselines3); agrl itself "
              "does not", file=sys.stderr)
        return 2

    env = agrl.to_gymnasium(agrl.make(args.task, env=args.env))
    algo = {"sac": sb3.SAC, "td3": sb3.TD3}[args.algo]
    model = algo("MlpPolicy", env, seed=args.seed, verbose=1)
    model.learn(total_timesteps=args.steps)
    if args.save:
        model.save(args.save)

    # Success over seeded episodes from q0, as `agrl eval` counts it.
    test = agrl.make(args.task, env=args.env)
    successes, steps = 0, []
    for e in range(args.episodes):
        obs, info = test.reset(seed=700000 + e)
        while True:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = test.step(action)
            if terminated or truncated:
                break
        if info["success"]:
            successes += 1
            steps.append(info["steps"])
    print(f"{args.algo} on {args.task} ({args.env}), {args.steps} steps: "
          f"{successes / args.episodes:.0%} success over {args.episodes} seeded episodes, "
          f"{np.mean(steps) if steps else float('nan'):.1f} steps to finish")
    return 0


if __name__ == "__main__":
    sys.exit(main())
