#!/usr/bin/env python3
"""The Python module's overhead, measured beside the C++ it wraps in the
same run: env.step on the arm against sim_bench's BM_TaskEnvStep,
VectorEnv with 1 and 2 threads, and agrl.robustness on a 10^6-step trace
against fsa_bench's BM_Robustness.

    PYTHONPATH=build/python python3 bench/python_bench.py [--build build]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import agrl

TASK1_PREDICATES = {"red": "dist_red < 0.05", "green": "dist_green < 0.05",
                    "blue": "dist_blue < 0.05"}


def google_benchmark(binary, pattern):
    """{name: real time in seconds} of a Google Benchmark binary's matches."""
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run([binary, f"--benchmark_filter={pattern}", f"--benchmark_out={f.name}",
                        "--benchmark_out_format=json", "--benchmark_repetitions=3",
                        "--benchmark_report_aggregates_only=true"],
                       capture_output=True, text=True, check=True)
        out = f.read().decode()
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    times = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            times[b["run_name"]] = b["real_time"] * scale[b["time_unit"]]
    return times


def best_of(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def env_step_seconds(task, env_name, steps):
    env = agrl.make(task, env=env_name)
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, size=(steps, env.action_space.shape[0]))

    def loop():
        env.reset(seed=0)
        episode = 0
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                episode += 1
                env.reset(seed=episode)

    return best_of(loop, 3) / steps


def vector_steps_per_second(task, n, threads, steps):
    v = agrl.VectorEnv(task, n, threads=threads)
    rng = np.random.default_rng(2)
    actions = rng.uniform(-1, 1, size=(steps, n, v.single_action_space.shape[0]))

    def loop():
        v.reset(seed=0)
        for a in actions:
            v.step(a)

    return n * steps / best_of(loop, 3)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "build"))
    p.add_argument("--steps", type=int, default=3000)
    args = p.parse_args()
    task = agrl.task_path("task1")

    # The arm's step time drifts by +-15 % between runs on a shared machine,
    # more than the overhead measured, so each figure is the median of three
    # rounds that alternate C++ and Python; the overhead (Python minus C++)
    # is measured on the point world, whose step is almost free, and stated
    # as a share of the arm's C++ step.
    sim_bench = os.path.join(args.build, "bench", "sim_bench")
    rounds = {"cpp_arm": [], "cpp_arm_bare": [], "cpp_point": [], "py_arm": [], "py_point": []}
    for _ in range(3):
        c = google_benchmark(sim_bench, "TaskEnvStep")
        rounds["cpp_arm"].append(c["BM_TaskEnvStep/arm_info"])
        rounds["cpp_arm_bare"].append(c["BM_TaskEnvStep/arm"])
        rounds["cpp_point"].append(c["BM_TaskEnvStep/point_info"])
        rounds["py_arm"].append(env_step_seconds(task, "arm", args.steps))
        rounds["py_point"].append(env_step_seconds(task, "point", 20 * args.steps))
    med = {k: float(np.median(v)) * 1e6 for k, v in rounds.items()}
    overhead = med["py_point"] - med["cpp_point"]
    print("env.step, one thread, medians of 3 rounds (Python: agrl.make(...).step with info; "
          "C++: sim_bench BM_TaskEnvStep, the same step, observation and info)")
    print(f"  point  Python {med['py_point']:8.2f} us  C++ {med['cpp_point']:8.2f} us  "
          f"Python's overhead {overhead:.2f} us a step")
    print(f"  arm    Python {med['py_arm']:8.2f} us  C++ {med['cpp_arm']:8.2f} us "
          f"(without the info's robustness so far {med['cpp_arm_bare']:.2f} us)")
    print(f"  the overhead is {100 * overhead / med['cpp_arm']:.1f} % of the arm's C++ step "
          f"(directly, arm Python over C++: {100 * (med['py_arm'] / med['cpp_arm'] - 1):+.1f} %)")
    cpp = google_benchmark(os.path.join(args.build, "bench", "fsa_bench"),
                           "BM_Robustness/task1/1000000$")

    print("VectorEnv, 8 arms, steps/s, medians of 3 rounds")
    ratios, ones, twos = [], [], []
    for _ in range(3):  # alternating, medians (see above)
        ones.append(vector_steps_per_second(task, 8, 1, 300))
        twos.append(vector_steps_per_second(task, 8, 2, 300))
        ratios.append(twos[-1] / ones[-1])
    print(f"  1 thread {np.median(ones):8.0f}  2 threads {np.median(twos):8.0f}  speed-up "
          f"{np.median(ratios):.2f}x (rounds: {', '.join(f'{r:.2f}' for r in ratios)}; "
          f"{os.cpu_count()} CPUs)")
    bullet = google_benchmark(sim_bench, "BM_ArmStep/solver_iterations:10")
    one_w = bullet["BM_ArmStep/solver_iterations:10"]
    # Real time per iteration of all threads together: throughput is its inverse.
    two_w = bullet["BM_ArmStep/solver_iterations:10/real_time/threads:2"]
    print(f"  the machine's own scaling now: two Bullet arm worlds in two threads, no Python "
          f"(sim_bench BM_ArmStep): {one_w / two_w:.2f}x")

    print("agrl.robustness, F (red & F (green & F blue)), 10^6 steps x 3 features, medians of 3 "
          "rounds of C++ then Python")
    rng = np.random.default_rng(3)
    trace = rng.uniform(0, 1, size=(1_000_000, 3))
    names = ["dist_red", "dist_green", "dist_blue"]
    phi = agrl.parse("F (red & F (green & F blue))", TASK1_PREDICATES)
    layouts = (("C order (rows contiguous)", trace),
               ("Fortran order (columns contiguous)", np.asfortranarray(trace)))
    cpp_rounds, py_rounds = [], {label: [] for label, _ in layouts}
    for _ in range(3):
        cpp_rounds.append(google_benchmark(os.path.join(args.build, "bench", "fsa_bench"),
                                           "BM_Robustness/task1/1000000$")
                          ["BM_Robustness/task1/1000000"])
        for label, t in layouts:
            agrl.robustness(phi, t, names)
            py_rounds[label].append(best_of(lambda: agrl.robustness(phi, t, names), 5))
    c = float(np.median(cpp_rounds))
    for label, _ in layouts:
        ratios = [cpp / py for cpp, py in zip(cpp_rounds, py_rounds[label])]
        s = float(np.median(py_rounds[label]))
        print(f"  {label:36s} {1 / s:6.1f} M steps/s: {100 * float(np.median(ratios)):5.1f} % of "
              f"C++ ({1 / c:.1f} M steps/s; rounds "
              f"{', '.join(f'{100 * r:.0f} %' for r in ratios)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
