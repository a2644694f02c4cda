"""The environments with Gymnasium's conventions: GraspEnv in two seats, SprayEnv in the arbiter's
(docs/python.md).

No gymnasium import is needed: the spaces are Box objects with shape, low, high, dtype, sample()
and contains(), as gymnasium.spaces.Box has them.
"""
import json

import numpy as np

from . import _sabench
from ._table import table
from .run import config_dict, name_str, seed_int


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


class _Env:
    """What both environments share: Gymnasium's reset/step over a seat of the C++ core."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, core, seat):
        self._core = core
        self.seat = seat
        self.observation_space = Box(core.observation_low, core.observation_high)
        self.action_space = Box(core.action_low, core.action_high)
        self.dt = core.dt
        self._seed = None

    @property
    def unwrapped(self):
        return self

    def reset(self, *, seed=None, options=None):
        """A new episode from the home posture; seed: the trial's seed, default the last one plus 1
        (1 at first). Returns (observation, info)."""
        # Gymnasium's options are the environment's own: this one has none (its configuration is
        # the constructor's), and options={"task.objects": 2} was ignored in silence.
        if options is not None and not (isinstance(options, dict) and not options):
            raise _sabench.InputError(f"reset: options {str(options)[:60]!r}: this environment takes none (None or "
                                      f"{{}}); its configuration is {type(self).__name__}(seat, config)'s")
        if seed is None:
            seed = 1 if self._seed is None else self._seed + 1
        self._seed = seed_int(seed)
        self.action_space.seed(self._seed)
        return self._core.reset(self._seed)

    def step(self, action):
        """One control cycle. Returns (observation, reward, terminated, truncated, info). The action
        is clipped into action_space's bounds."""
        try:
            if action is None:
                raise TypeError("None")
            raw = np.asarray(action)
            # A complex value lost its imaginary part (a warning only), a (2, 2) array was read flat.
            if np.iscomplexobj(raw) or raw.ndim > 1:
                raise ValueError(f"of {raw.dtype} shape {raw.shape}: expected a flat list or array of real numbers")
            a = np.asarray(raw, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError) as e:  # numpy's own words would not say which call or what
            raise _sabench.InputError(f"step: action {str(action)[:60]!r} is not {len(self.action_space.low)} numbers "
                             f"({e})") from None
        return self._core.step(a)

    def record(self):
        """The episode's per-cycle record so far (the run's CSV columns, docs/fields.md)."""
        return table(self._core.record())

    def close(self):
        self._core.close()

    # The episode is the C++ core's: a shallow copy would be a second object stepping the same
    # episode, a deep copy or a pickle cannot carry it. A new environment with the config is the copy.
    def __copy__(self):
        raise TypeError(f"cannot copy or pickle a {type(self).__name__}: its episode is the C++ core's, which a copy would "
                        "share; make another environment with the same config and seed")

    def __deepcopy__(self, memo):
        self.__copy__()

    def __reduce_ex__(self, protocol):
        self.__copy__()


class GraspEnv(_Env):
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

    def __init__(self, seat="operator", config=None):
        super().__init__(_sabench.GraspSeat(config_dict(config), name_str(seat, "seat")), seat)
        self.order = list(self._core.order)  # the objects to clear (indices of obj<k>), in task.order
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

    def result(self):
        """Once the episode ended: its results (completed, completion_time_s, objects_placed,
        collisions, ..., cycles_digest: a one-trial run's), as the run's metrics.json has them per
        trial; {} before."""
        r = dict(self._core.result())
        for k in ("solver", "activity"):  # activity_summary and solver_summary, as JSON
            if k in r:
                r[k] = json.loads(r[k])
        return r


class SprayEnv(_Env):
    """The spraying job (paper Sec. V-B, VI-B) one 50 Hz control cycle a step, in the arbiter's seat.

    The action is u_t (m this cycle; the target is p_t = phi_t + u_t put back onto the wall), given
    the raster operator's h_t, phi_t, the task's policy (spray_policy: towards the nearest
    under-covered part of the wall within reach) and e_{0:t} near phi_t in the observation;
    history() is all of e_{0:t}. reward: the material laid usefully on the target this cycle
    (thickness up to h*) as a share of what the whole target needs, minus the material that missed
    the target this cycle as a share of the job's (docs/python.md). terminated: the raster sprayed
    to its end; truncated: the simulation became unstable. config: the spray experiment's keys
    (sabench config spray), e.g. {"operator.points": 60, "operator.rows": 2}.
    """

    def __init__(self, seat="arbiter", config=None):
        super().__init__(_sabench.SpraySeat(config_dict(config), name_str(seat, "seat")), seat)
        self.standoff = self._core.standoff            # delta*, m (StandoffDist's target)
        self.avoid_radius = self._core.avoid_radius    # r of the constraint's rows, m
        self.approach_cycles = self._core.approach_cycles
        self.points = self._core.points                # the raster's spraying cycles
        self.observation_names = (_xyz("phi") + _xyz("h") + _xyz("policy_step") + _xyz("policy_point")
                                  + ["confidence", "spray", "standoff_m", "angle_rad", "e_count", "e_near"]
                                  + _xyz("e_nearest"))
        self.action_names = ["u_x", "u_y", "u_z"]

    def history(self):
        """e_{0:t}: the sprayed points the arbiters see (after history.delay), an (n, 3) array."""
        return self._core.history()

    def result(self):
        """Once the episode ended: stop_reason, cycles, coverage (metrics.json's "coverage": coverage,
        overlap, thickness_cv, overspray, ...) and cycles_digest (the run's, for the same job); {} before."""
        r = self._core.result()
        return json.loads(r) if r else {}
