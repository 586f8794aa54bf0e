#!/usr/bin/env python3
"""One episode of random actions in an agrl world, with Gymnasium's API:
what each step returns, and the last frame as a PNG (--png).

    PYTHONPATH=build/python python3 examples/python/random_rollout.py --task task1
"""

import argparse
import sys

import numpy as np

import agrl


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="task1", help="a task file, or one of agrl's (task1)")
    p.add_argument("--env", default=None, help="arm or point (default: the task's)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--png", default=None, help="write the last frame here (PNG)")
    args = p.parse_args(argv)

    env = agrl.make(args.task, env=args.env, render_mode="rgb_array" if args.png else None)
    env.action_space.seed(args.seed)
    print(f"{env}: observation {env.observation_space.shape}, action {env.action_space.shape}")
    print(f"formula {env.formula}, automaton states {env.automaton.states}")
    obs, info = env.reset(seed=args.seed)
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        if info["steps"] % 20 == 0 or terminated or truncated:
            atoms = ", ".join(f"{k} {v:+.3f}" for k, v in info["atom_robustness"].items())
            print(f"step {info['steps']:3d}  q {info['state']:5s}  D_q {info['reward_guard']:12s}"
                  f"  reward {reward:+.3f}  atoms {atoms}")
        if terminated or truncated:
            break
    end = "terminated" if terminated else "truncated"
    print(f"{end} after {info['steps']} steps in {info['state']}: return {total:.3f}, "
          f"robustness {info['robustness']:.3f}, success {info['success']}")
    if args.png:
        frame = env.render()
        write_png(args.png, frame)
        print(f"wrote {args.png} ({frame.shape[1]}x{frame.shape[0]})")
    return 0


def write_png(path, rgb):
    """A PNG with the standard library only (zlib)."""
    import struct
    import zlib

    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


if __name__ == "__main__":
    sys.exit(main())
