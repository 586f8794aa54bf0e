"""agrl's worlds with Gymnasium's API (reset, step, render, spaces), n of
them stepped in C++ threads (VectorEnv), and trained policies (Policy)."""

import os
import warnings

import numpy as np

from . import _agrl
from .spaces import Box

_PRODUCT_OPTIONS = ("rho_max", "success_bonus", "failure_penalty", "progress_bonus", "gamma",
                    "absorbing")


def task_path(task):
    """A task file: a path, or the name of one of agrl's own tasks ("task1",
    "task2", ...: the files in agrl.data_dir()'s tasks/), resolved as the
    command line resolves --task. agrl.FileError when it is neither."""
    # A path's reader names why it cannot be read (a loop, a directory).
    return os.path.abspath(_agrl._resolve_task(os.fspath(task)))


def _product(options):
    unknown = set(options) - set(_PRODUCT_OPTIONS)
    if unknown:
        raise TypeError(f"unknown option(s) {sorted(unknown)}; the product's options are "
                        f"{', '.join(_PRODUCT_OPTIONS)}")
    return dict(options)


class _Seeds:
    """Gymnasium's seeding: reset(seed=s) starts the episode from s and
    seeds the sequence that later reset() calls draw from."""

    def __init__(self):
        self._rng = None

    def next(self, seed):
        if seed is not None:
            seed = int(seed)
            if seed < 0:
                raise ValueError(f"seed {seed}: expected a non-negative integer")
            self._rng = np.random.default_rng(seed)
            return seed
        if self._rng is None:
            self._rng = np.random.default_rng()
        return int(self._rng.integers(0, 2**63 - 1))


class Env:
    """One agrl task in its world, with Gymnasium's API.

    Observations are float64: with reward="fsa" the world's observation
    followed by one-hot(q), the product MDP's; with "shaped", the world's
    alone; with "shaped-plus", the world's followed by one 0/1 per shaped
    region reached (its reward adds the product's success and progress
    bonuses). Actions are joint (or point) velocities, clipped to
    action_space. An episode is terminated at qf, the trap or the world's
    own end (the gripper at the table), truncated at the horizon.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, task=None, reward="fsa", render_mode=None, env=None, horizon=None,
                 width=960, height=480, camera="iso", run_dir=None, **product):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: expected None or 'rgb_array'")
        if reward not in ("fsa", "shaped", "shaped-plus"):
            raise ValueError(f"reward {reward!r}: expected 'fsa', 'shaped' or 'shaped-plus'")
        path = "" if run_dir is not None else task_path(task)
        self._core = _agrl._Env(path, reward, env or "", -1 if horizon is None else int(horizon),
                                int(width), int(height), camera, _product(product),
                                os.fspath(run_dir) if run_dir is not None else "")
        self.render_mode = render_mode
        self.reward_kind = reward
        limit = self._core.action_limit
        self.action_space = Box(-limit, limit, (self._core.action_size,))
        self.observation_space = Box(-np.inf, np.inf, (self._core.observation_size,))
        self.metadata = dict(Env.metadata, render_fps=round(1.0 / 0.05))
        self.spec = None
        self._seeds = _Seeds()
        self._formula = None
        self._automaton = None

    # Gymnasium's API.
    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns (observation, info). The same seed gives
        the same episode as `agrl rollout --seed` and `agrl eval`."""
        if options:
            raise ValueError(f"reset(options={options!r}): agrl's envs take no options")
        return self._core.reset(self._seeds.next(seed))

    def step(self, action):
        """Returns (observation, reward, terminated, truncated, info). info
        holds q and its name ("state"), D_q as text ("reward_guard"), each
        atom's robustness, the robustness of the episode so far, "success"
        and "steps"."""
        return self._core.step(action)

    def render(self, overlay=True):
        """The world now as an H x W x 3 uint8 frame, rendered offscreen; with
        the automaton and the overlay unless overlay=False."""
        if self.render_mode is None:
            warnings.warn("render() without render_mode='rgb_array' returns None", stacklevel=2)
            return None
        return self._core.render(bool(overlay))

    def close(self):
        pass

    @property
    def unwrapped(self):
        return self

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    # What agrl adds.
    def features(self):
        """The world's features now (feature_names order): what predicates read."""
        return self._core.features()

    @property
    def feature_names(self):
        return self._core.feature_names

    @property
    def observation_names(self):
        return self._core.observation_names

    @property
    def horizon(self):
        return self._core.horizon

    @property
    def world(self):
        """"arm" (a URDF robot) or "point"."""
        return self._core.world

    @property
    def task_path(self):
        return self._core.task_path

    @property
    def formula(self):
        """The task's formula (agrl.Formula, with the task's predicates)."""
        if self._formula is None:
            self._formula = _agrl.parse(self._core.formula_text, self._core.predicates)
        return self._formula

    @property
    def automaton(self):
        if self._automaton is None:
            self._automaton = _agrl.Automaton(self.formula)
        return self._automaton

    def __repr__(self):
        return f"<agrl.Env {os.path.basename(self.task_path)} {self.world} reward={self.reward_kind}>"


def make(task, reward="fsa", render_mode=None, **kwargs):
    """An agrl task as a Gymnasium-style environment.

    task: a task file, or the name of one of agrl's ("task1").
    reward: "fsa" (the automaton's product reward), "shaped" (the paper's baseline) or
    "shaped-plus" (the baseline with the bonuses and the regions reached observed).
    render_mode: None or "rgb_array".
    Keywords: env ("arm" or "point": the task file's by default), horizon,
    width, height, camera (render), and the product's options rho_max,
    success_bonus, failure_penalty, progress_bonus, gamma, absorbing.
    """
    return Env(task, reward=reward, render_mode=render_mode, **kwargs)


class VectorEnv:
    """n copies of a task stepped in C++ threads, with the GIL released:
    batched arrays in and out, in the style of Gymnasium's vector API and
    envpool. An environment whose episode ends is reset at once (its next
    seed comes from its own sequence); the observation it ended with is in
    info["final_observation"] (rows where terminated | truncated)."""

    def __init__(self, task, n, threads=None, reward="fsa", env=None, horizon=None, **product):
        if threads is None:
            threads = min(int(n), os.cpu_count() or 1)
        self._core = _agrl._VectorEnv(task_path(task), int(n), int(threads), reward, env or "",
                                      -1 if horizon is None else int(horizon), _product(product))
        self.num_envs = self._core.num_envs
        self.threads = self._core.threads
        limit = self._core.action_limit
        na, no = self._core.action_size, self._core.observation_size
        self.single_action_space = Box(-limit, limit, (na,))
        self.single_observation_space = Box(-np.inf, np.inf, (no,))
        self.action_space = Box(-limit, limit, (self.num_envs, na))
        self.observation_space = Box(-np.inf, np.inf, (self.num_envs, no))
        self._seeds = _Seeds()

    def reset(self, *, seed=None, options=None):
        """Resets every environment; returns (observations, info). seed: an
        int s (environment i starts from s + i, as in Gymnasium), a list of
        one seed per environment, or None (the next of the sequence the
        last seed started)."""
        if options:
            raise ValueError(f"reset(options={options!r}): agrl's envs take no options")
        if seed is not None and not isinstance(seed, (int, np.integer)):
            seeds = [int(s) for s in seed]
            if any(s < 0 for s in seeds):
                raise ValueError(f"seed {seeds}: expected non-negative integers")
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: expected {self.num_envs} seeds (one per environment), "
                                 f"got {len(seeds)}")
            self._seeds.next(seeds[0])
        else:
            base = self._seeds.next(seed)
            seeds = [base + i for i in range(self.num_envs)]
        return self._core.reset(seeds), {}

    def step(self, actions):
        """actions: (num_envs, action size). Returns (observations, rewards,
        terminated, truncated, info) as arrays with one row per environment."""
        return self._core.step(actions)

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class Policy:
    """The final policy of an `agrl train` run directory (with its
    observation normaliser): act(obs) gives the action the CLI's
    evaluation takes."""

    def __init__(self, run_dir):
        self.run_dir = os.fspath(run_dir)
        self._core = _agrl._Policy(self.run_dir)
        limit = self._core.action_limit
        self.action_space = Box(-limit, limit, (self._core.action_size,))

    def act(self, observation):
        """The action for one observation (shape (obs,)) or a batch (n, obs)."""
        return self._core.act(observation)

    __call__ = act

    def make_env(self, render_mode=None, **kwargs):
        """The environment the run was trained in (its task, robot, reward and
        recorded scene)."""
        return Env(run_dir=self.run_dir, reward=self._core.reward, render_mode=render_mode,
                   **kwargs)

    def evaluate(self, episodes=10, seed=0, eval_seed=None):
        """`agrl eval RUN --episodes N --seed S` in Python: the same seeded
        episodes from q0 (the tuning scenes; with eval_seed, `--eval-seed S`'s
        held-out scenes, those agrl experiment reports); returns
        success_rate, steps_to_finish_mean and the robustness mean and std
        over episodes."""
        env = self.make_env()
        successes, steps_sum, rhos = 0, 0, []
        held_out = eval_seed is not None
        stream = eval_seed if held_out else seed
        for e in range(episodes):
            obs, info = env.reset(seed=_agrl._eval_seed(stream, e, held_out))
            while True:
                obs, _, terminated, truncated, info = env.step(self.act(obs))
                if terminated or truncated:
                    break
            rhos.append(info["robustness"])
            if info["success"]:
                successes += 1
                steps_sum += info["steps"]
        # Summed in episode order, as the CLI does, so the numbers are equal.
        total = total2 = 0.0
        for r in rhos:
            total += r
            total2 += r * r
        n = max(1, episodes)
        mean = total / n
        return {
            "episodes": episodes,
            "success_rate": successes / n,
            "steps_to_finish_mean": steps_sum / successes if successes else float(env.horizon),
            "robustness_mean": mean,
            "robustness_std": float(np.sqrt(max(0.0, total2 / n - mean * mean))),
        }

    def __repr__(self):
        return f"<agrl.Policy {self.run_dir}>"
