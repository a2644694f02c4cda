"""sabench from Python (docs/python.md).

    import sabench
    r = sabench.run("grasp", {"mode": "modulation", "task.objects": 1, "run.trials": 1})
    r.metrics["completed"], r.cycles            # the metrics dict, the per-cycle record

- run(experiment, config, seed): one run of an experiment, as `sabench EXPERIMENT` runs it;
- GraspEnv(seat, config): an episode with Gymnasium's conventions, from the operator's seat
  (the action is the gamepad's velocity and grip) or the arbiter's (the action is u_t);
- SprayEnv(seat, config): a spraying job one cycle a step, from the arbiter's seat;
- register_arbiter(name, fn): an arbiter written in Python, a value of `mode` like a C++ one;
- load(path): a sweep's runs.csv and summaries.

Config dicts take the keys a TOML config or `--set` takes ({"task.objects": 1} or
{"task": {"objects": 1}}); a bad key or value raises InputError (a ValueError) naming the key.
"""
import os
import pathlib


def _data_dir():
    """Where sabench's scenes are for this copy of the package (util/data_dir.hpp's rules are for
    the sabench binary, whose directory is not the interpreter's): a build tree's checkout, or an
    install prefix's share/sabench."""
    here = pathlib.Path(__file__).resolve().parent
    for d in here.parents:  # build tree: build/python/sabench, the build directory names its checkout
        f = d / "sabench-source-dir"
        if f.is_file():
            return f.read_text().strip()
    for d in here.parents:  # PREFIX/lib/python3/site-packages/sabench
        if (d / "share" / "sabench" / "scenes").is_dir():
            return str(d / "share" / "sabench")
    return None


if not os.environ.get("SABENCH_DATA_DIR") and _data_dir():
    os.environ["SABENCH_DATA_DIR"] = _data_dir()

from . import _sabench  # noqa: E402
from ._sabench import ArbiterInput, InputError, RunError  # noqa: E402,F401
from .run import Run, run, experiments, schema  # noqa: E402,F401
from .run import name_str as _name_str  # noqa: E402
from .env import Box, GraspEnv, SprayEnv  # noqa: E402,F401
from .results import Sweep, load  # noqa: E402,F401
from . import pilots  # noqa: E402,F401

__version__ = _sabench.version()


def register_arbiter(name, fn, meaning="", policy=(), assists=True):
    """Registers fn as arbiter `name`: a value of `mode` in run() and GraspEnv, as a C++ arbiter's.

    fn(x: ArbiterInput) -> u_t, three numbers (m this cycle), is called every cycle with x.phi
    (phi_t), x.h (h_t), x.g_H (alpha_H (h_t - phi_t), direct control's u_t), x.dt and, when policy
    names them, the task's policy: "point" gives x.policy_step, x.policy_point, x.confidence and
    x.goal. The orientation goal is the operator's; g_A is recorded as u_t - g_H. assists: whether
    it changes the operator's command (what a simulated operator told "arbiter" is told). Do not
    keep x: it is the same object every cycle. Registering a name again replaces its function.
    """
    _name_str(name, "register_arbiter: name")
    if not callable(fn):
        raise InputError(f"register_arbiter: fn {fn!r:.80}: expected a function of ArbiterInput returning u_t")
    _sabench.register_arbiter(name, fn, meaning, list(policy), assists)


def arbiters():
    """Every arbiter's name: the values of `mode`."""
    return _sabench.arbiters()
