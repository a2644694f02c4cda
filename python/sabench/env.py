"""The grasping environment with Gymnasium's conventions, in two seats (docs/python.md).

No gymnasium import is needed: the spaces are Box objects with shape, low, high, dtype, sample()
and contains(), as gymnasium.spaces.Box has them.
"""
import json

import numpy as np

from . import _sabench
from ._table import table


class Box:
    """A box in R^n: low <= x <= high (either may be infinite)."""

    def __init__(self, low, high, seed=None):
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        self.shape = self.low.shape
        self.dtype = np.dtype(np.float64)
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform where both bounds are finite, else a normal (shifted where one is), as gymnasium's."""
        lo, hi = self.low, self.high
        x = self.np_random.normal(size=self.shape)
        both = np.isfinite(lo) & np.isfinite(hi)
        x[both] = self.np_random.uniform(lo[both], hi[both])
        only_lo = np.isfinite(lo) & ~np.isfinite(hi)
        x[only_lo] = lo[only_lo] + self.np_random.exponential(size=int(only_lo.sum()))
        only_hi = ~np.isfinite(lo) & np.isfinite(hi)
        x[only_hi] = hi[only_hi] - self.np_random.exponential(size=int(only_hi.sum()))
        return x

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box(shape={self.shape})"


def _xyz(name):
    return [f"{name}_x", f"{name}_y", f"{name}_z"]


class GraspEnv:
    """The grasping task (clear the table into the bin) one 50 Hz control cycle a step.

    seat="operator": the action is the operator's gamepad, [v_x, v_y, v_z, grip] (m/s, world frame;
      grip > 0.5 closes the gripper); h_t = phi_t + operator.gain v dt, and the arbiter of the
      config's mode (default direct control) makes u_t of it.
    seat="arbiter": the action is u_t (m this cycle, |u_t| <= task.u_max), given h_t of the
      simulated operator (operator.profile, ...), phi_t and the task's policy in the observation.

    observation_names names the observation's entries. reward: +1 for each object placed in the
    bin, -1 for each collision's onset (the task's counts, docs/grasping.md), summed over the
    step's cycle. terminated: every object placed; truncated: run.time_limit reached (or the
    simulation became unstable: info["stop_reason"] says). config: the grasp experiment's keys
    (sabench config grasp), e.g. {"task.objects": 1, "run.time_limit": 30}.
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, seat="operator", config=None):
        self._core = _sabench.GraspSeat(dict(config or {}), seat)
        self.seat = seat
        self.observation_space = Box(self._core.observation_low, self._core.observation_high)
        self.action_space = Box(self._core.action_low, self._core.action_high)
        self.dt = self._core.dt
        self.order = list(self._core.order)  # the objects to clear (indices of obj<k>), in task.order
        self._seed = None
        if seat == "operator":
            n = (len(self._core.observation_low) - 9) // 4
            names = _xyz("phi") + ["held", "clearance_m", "protective_stop"]
            for k in range(n):
                names += _xyz(f"obj{k}") + [f"obj{k}_placed"]
            self.observation_names = names + ["bin_x", "bin_y", "bin_rim_z"]
            self.action_names = ["v_x", "v_y", "v_z", "grip"]
        else:
            self.observation_names = (_xyz("phi") + _xyz("h") + _xyz("policy_step") + _xyz("policy_point")
                                      + ["confidence", "goal", "held"])
            self.action_names = ["u_x", "u_y", "u_z"]

    @property
    def unwrapped(self):
        return self

    def reset(self, *, seed=None, options=None):
        """A new episode from the home posture; seed: the trial's seed (the simulated operator's),
        default the last one plus 1 (1 at first). Returns (observation, info)."""
        if seed is None:
            seed = 1 if self._seed is None else self._seed + 1
        self._seed = int(seed)
        self.action_space.seed(self._seed)
        return self._core.reset(self._seed)

    def step(self, action):
        """One control cycle. Returns (observation, reward, terminated, truncated, info). The action
        is clipped into action_space's bounds."""
        return self._core.step(np.asarray(action, dtype=np.float64).reshape(-1))

    def record(self):
        """The episode's per-cycle record so far (trial_<n>.csv's columns, docs/fields.md)."""
        return table(self._core.record())

    def result(self):
        """Once the episode ended: its results (completed, completion_time_s, objects_placed,
        collisions, ...), as the run's metrics.json has them per trial; {} before."""
        r = dict(self._core.result())
        for k in ("solver", "activity"):  # activity_summary and solver_summary, as JSON
            if k in r:
                r[k] = json.loads(r[k])
        return r

    def close(self):
        self._core.close()
