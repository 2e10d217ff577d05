"""y6sim.gym.Y6Env: the step API (y6sim.Sim) as a Gymnasium environment.

It subclasses gymnasium.Env, with Box spaces, when gymnasium is importable; without it, it is
the same class on `object` (no spaces), so code written against it runs either way.
"""
import math

import numpy as np

from . import Sim, load, Scenario

try:
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
    _Base = _gym.Env
except ImportError:  # Gymnasium is not packaged by Debian: the same class without it
    _gym = None
    _spaces = None
    _Base = object


class Y6Env(_Base):
    """Y6Env(scenario, seed=None, action="acceleration", observation="estimate", control_hz=None,
    tilt_max_deg=50.0, reward=None): the arguments of y6sim.Sim (a path is loaded)."""

    metadata = {"render_modes": []}

    def __init__(self, scenario, seed=None, action="acceleration", observation="estimate", control_hz=None,
                 tilt_max_deg=50.0, reward=None):
        if not isinstance(scenario, Scenario):
            scenario = load(scenario)
        self.scenario = scenario
        self.sim = Sim(scenario, seed=seed, action=action, observation=observation, control_hz=control_hz,
                       tilt_max_deg=tilt_max_deg, reward=reward)
        self.sim.reset()  # the action bounds need a flight's context
        lo, hi = self.sim.action_bounds
        self.action_low = np.asarray(lo, dtype=np.float64)
        self.action_high = np.asarray(hi, dtype=np.float64)
        self.observation_names = list(self.sim.observation_names)
        if _spaces is not None:
            self.action_space = _spaces.Box(self.action_low, self.action_high, dtype=np.float64)
            n = len(self.observation_names)
            self.observation_space = _spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64)

    def reset(self, *, seed=None, options=None):
        if _gym is not None:
            super().reset(seed=seed)
        return self.sim.reset(seed)

    def step(self, action):
        return self.sim.step(np.asarray(action, dtype=np.float64))

    def close(self):
        pass
