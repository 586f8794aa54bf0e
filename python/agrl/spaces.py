"""Box spaces with Gymnasium's attributes (low, high, shape, dtype, sample),
without a dependency on gymnasium."""

import numpy as np


class Box:
    """A box [low, high] of float64 vectors, like gymnasium.spaces.Box."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low)
        self.shape = tuple(int(s) for s in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low must not exceed high")
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        """Seeds sample(); returns [seed] as Gymnasium's spaces do."""
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """A uniform sample (bounded dimensions); normal where a bound is infinite."""
        low, high = self.low, self.high
        bounded = np.isfinite(low) & np.isfinite(high)
        out = self._rng.standard_normal(self.shape)
        u = self._rng.uniform(np.where(bounded, low, 0.0), np.where(bounded, high, 1.0))
        out = np.where(bounded, u, out)
        return out.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __contains__(self, x):
        return self.contains(x)

    def __repr__(self):
        lo = float(self.low.min()) if self.low.size else 0.0
        hi = float(self.high.max()) if self.high.size else 0.0
        return f"Box({lo}, {hi}, {self.shape}, {self.dtype})"
