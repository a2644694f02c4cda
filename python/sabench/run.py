"""sabench.run: one run of an experiment."""
import collections.abc
import json
import operator
import os
import tempfile

from . import _sabench
from ._table import table


class Run:
    """A run's results.

    metrics   the run's metrics.json as a dict (cycles_digest, config, per_trial, ...)
    cycles    the first trial's per-cycle record (the columns of cycles.csv / trial_1.csv,
              docs/fields.md): a pandas DataFrame, or a dict of NumPy arrays without pandas
    trials    every trial's record, in order
    failure   why the results are not whole (an unstable simulation), "" if they are
    out       the output directory, or None when run() wrote into a temporary one
    """

    def __init__(self, metrics, records, failure, out):
        self.metrics = metrics
        self.trials = [table(r) for r in records]
        self.cycles = self.trials[0] if self.trials else None
        self.failure = failure
        self.out = out

    def __repr__(self):
        return f"Run({self.metrics.get('experiment')!r}, mode={self.metrics.get('mode')!r}, " \
               f"digest={self.metrics.get('cycles_digest')!r})"


def config_dict(config):
    """The config as a dict of keys (None: none); InputError for anything but a mapping, e.g. a file name."""
    if config is None:
        return {}
    if not isinstance(config, collections.abc.Mapping):
        raise _sabench.InputError(f"config {config!r:.80}: expected a dict of config keys, e.g. "
                                  "{'task.psi': 0.3} (a TOML file is the command line's --config)")
    return dict(config)


def name_str(value, what, names=None):
    """value as a name: InputError for anything but a str (pybind11 would dump its signatures)."""
    if not isinstance(value, str):
        # SprayEnv({...}): the config given where the seat goes.
        hint = f"; a {type(value).__name__} is a config: give it as config=..." if isinstance(value, dict) else ""
        raise _sabench.InputError(f"{what} {value!r:.80}: expected its name"
                                  + (f", one of {', '.join(names)}" if names else " (a str)") + hint)
    return value


def out_path(out):
    """out as --out takes it: a str, bytes or os.PathLike; InputError naming it otherwise."""
    try:
        return os.fspath(out)
    except TypeError:
        raise _sabench.InputError(f"out {out!r:.80}: expected a path (str, bytes or pathlib.Path), "
                                  "as the command line's --out") from None


def seed_int(seed):
    """seed as the command line's --seed takes it: an integer from 0 to 2^64 - 1 (1.5 is no seed)."""
    try:
        s = None if isinstance(seed, bool) else operator.index(seed)
    except TypeError:
        s = None
    if s is None or not 0 <= s < 2**64:
        raise _sabench.InputError(f"seed {seed!r:.80}: expected an integer from 0 to 18446744073709551615 (2^64 - 1)")
    return s


def run(experiment, config=None, seed=1, out=None, progress=False):
    """Runs `experiment` ("grasp", "spray") with the config dict, as `sabench EXPERIMENT --set ...
    --seed SEED --out OUT` does, and returns a Run.

    The records are taken in memory as each trial ends. The run's files (metrics.json, the CSVs,
    scene.png) are written into `out` if given (a new directory, all or nothing, as the command
    line's --out), else into a temporary directory that is removed. InputError (a ValueError)
    for a bad key or value, naming it; nothing is written then.
    """
    name_str(experiment, "experiment", _sabench.experiments())
    config, seed = config_dict(config), seed_int(seed)
    if out is not None:
        out = out_path(out)
        m, records, failure = _sabench.run(experiment, config, seed, out, progress)
        return Run(json.loads(m), records, failure, out)
    with tempfile.TemporaryDirectory(prefix="sabench-") as tmp:
        m, records, failure = _sabench.run(experiment, config, seed, os.path.join(tmp, "run"), progress)
    return Run(json.loads(m), records, failure, None)


def experiments():
    """The registered experiments' names."""
    return _sabench.experiments()


def schema(experiment):
    """Every key of `experiment`, with its default, type, range, unit and meaning (sabench config)."""
    return json.loads(_sabench.schema(experiment))
