"""The product MDP around a user's own environment (ProductWrapper), and
agrl's environments as gymnasium.Env for libraries that check the type
(Stable-Baselines3)."""

import numpy as np

from . import _agrl
from .spaces import Box


class ProductWrapper:
    """A user's environment (Gymnasium API) on the product with a task's
    automaton, as agrl trains: the observation gets one-hot(q) appended, and
    the reward becomes rho(s', D_q) plus the product's bonuses
    (success_bonus at qf, -failure_penalty at the trap or when the inner
    environment terminates, progress_bonus per automaton step).

    formula: text or agrl.Formula; predicates: {name: state formula over
    the features} when formula is text. feature_fn(obs) -> the features of
    an observation, as a sequence in feature_names order or as a dict
    {name: value} (then feature_names may be omitted).

    With counterfactual=True, info["counterfactual"] holds the transition of
    every non-final, non-trap automaton state for the same env step (after
    reward machines' CRM): (q, q_next, reward, terminal) arrays;
    counterfactual_observations() gives their observations.
    """

    def __init__(self, env, formula, feature_fn, feature_names=None, predicates=None,
                 counterfactual=False, **options):
        self.env = env
        if isinstance(formula, str):
            formula = _agrl.parse(formula, predicates)
        self.formula = formula
        self.automaton = _agrl.Automaton(formula)
        self.feature_fn = feature_fn
        self.feature_names = list(feature_names) if feature_names is not None else None
        self.counterfactual = counterfactual
        self._options = dict(options)
        self._product = None
        self._n = self.automaton.num_states
        inner = env.observation_space
        low = np.concatenate([np.asarray(inner.low, dtype=np.float64).ravel(), np.zeros(self._n)])
        high = np.concatenate([np.asarray(inner.high, dtype=np.float64).ravel(), np.ones(self._n)])
        self.observation_space = Box(low, high)
        self.action_space = env.action_space
        self.render_mode = getattr(env, "render_mode", None)
        self.metadata = getattr(env, "metadata", {})

    def _features(self, obs):
        f = self.feature_fn(obs)
        if isinstance(f, dict):
            if self.feature_names is None:
                self.feature_names = list(f)
            f = [f[name] for name in self.feature_names]
        elif self.feature_names is None:
            raise ValueError("ProductWrapper: feature_fn returned a sequence; pass feature_names")
        return np.asarray(f, dtype=np.float64)

    def _observation(self, obs, q):
        onehot = np.zeros(self._n)
        onehot[q] = 1.0
        return np.concatenate([np.asarray(obs, dtype=np.float64).ravel(), onehot])

    def counterfactual_observations(self, obs):
        """The product observations (obs, q) of every counterfactual start
        state q, one row each, in info["counterfactual"]'s order."""
        rows = [self._observation(obs, q) for q in self._product.active]
        return np.stack(rows) if rows else np.zeros((0, self.observation_space.shape[0]))

    def _info(self, info, q):
        info = dict(info)
        info["q"] = q
        info["state"] = self.automaton.state_name(q)
        info["reward_guard"] = self.automaton.reward_guard(q)
        info["success"] = q == self.automaton.final
        return info

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        f = self._features(obs)
        if self._product is None:
            self._product = _agrl._Product(self.automaton, self.feature_names, self._options)
        q = self._product.reset(f)
        return self._observation(obs, q), self._info(info, q)

    def step(self, action):
        obs, inner_reward, terminated, truncated, info = self.env.step(action)
        q, reward, product_terminal, _ = self._product.step(self._features(obs), bool(terminated))
        info = self._info(info, q)
        info["inner_reward"] = inner_reward
        if self.counterfactual:
            info["counterfactual"] = self._product.counterfactual()
        return (self._observation(obs, q), reward, bool(terminated or product_terminal),
                bool(truncated), info)

    def render(self, *args, **kwargs):
        return self.env.render(*args, **kwargs)

    def close(self):
        return self.env.close()

    @property
    def unwrapped(self):
        return getattr(self.env, "unwrapped", self.env)


def to_gymnasium(env):
    """An agrl environment (or a ProductWrapper) as a gymnasium.Env with
    gymnasium.spaces.Box spaces, for libraries that check the type:

        import agrl
        env = agrl.to_gymnasium(agrl.make("task1"))

    Needs gymnasium (pip install gymnasium); agrl itself does not.
    """
    import gymnasium

    class GymnasiumEnv(gymnasium.Env):
        metadata = dict(getattr(env, "metadata", {}))

        def __init__(self):
            self.agrl_env = env
            self.render_mode = getattr(env, "render_mode", None)
            for name in ("observation_space", "action_space"):
                box = getattr(env, name)
                setattr(self, name, gymnasium.spaces.Box(low=box.low, high=box.high,
                                                         shape=box.shape, dtype=box.dtype))

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            return self.agrl_env.reset(seed=seed, options=options)

        def step(self, action):
            return self.agrl_env.step(action)

        def render(self):
            return self.agrl_env.render()

        def close(self):
            return self.agrl_env.close()

    return GymnasiumEnv()
