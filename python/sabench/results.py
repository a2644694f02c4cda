"""sabench.load: a sweep's results (docs/sweeps.md "Output")."""
import csv
import io
import json
import pathlib

from ._sabench import InputError
from ._table import table


class Sweep:
    """A sweep's directory, as sabench sweep writes it and results/ keeps it.

    runs            runs.csv: one row a run (its parameters and metrics), DataFrame or dict of arrays
    runs_timing     runs_timing.csv (the clocks), or None
    summary         summary.json as a dict (groups: per parameter set, each metric's mean, std, ...);
                    where the directory has none (the committed reference keeps runs.csv only),
                    rebuilt from runs.csv by the C++ code that writes summary.json
    groups          the summary's groups flattened: one row a group, its parameters and
                    METRIC.mean / METRIC.std / ... columns (DataFrame or dict of arrays)
    summary_timing  summary_timing.json, or None
    sweep           sweep.json (the sweep's definition), or None
    path            the directory
    """

    def __init__(self, path):
        self.path = path
        self.runs = _csv(path / "runs.csv")
        self.runs_timing = _csv(path / "runs_timing.csv")
        self.summary = _json(path / "summary.json") or _summary(path)
        self.summary_timing = _json(path / "summary_timing.json")
        self.sweep = _json(path / "sweep.json")
        self.groups = _groups(self.summary) if self.summary else None

    def __repr__(self):
        n = len(self.summary["groups"]) if self.summary else 0
        return f"Sweep({str(self.path)!r}, {n} groups)"


def _csv(p):
    """The table in p, or None. A table cut off (a row short of the header's cells, a quoted cell
    not closed) is an InputError naming it: pandas filled the row with NaN, or said only
    "Error tokenizing data"."""
    if not p.is_file():
        return None
    text = p.read_text()
    try:
        rows = list(csv.reader(io.StringIO(text), strict=True))
    except csv.Error as e:
        raise InputError(f"{p}: not a whole table ({e}): cut off, or not what sabench writes") from None
    for n, r in enumerate(rows[1:], 2):
        if r and len(r) != len(rows[0]):
            raise InputError(f"{p}: row {n} has {len(r)} of the header's {len(rows[0])} cells: cut off, or not "
                             "what sabench writes")
    return table(text)


def _json(p):
    return json.loads(p.read_text()) if p.is_file() else None


def _summary(path):
    if not (path / "runs.csv").is_file() or not (path / "sweep.json").is_file():
        return None
    from . import _sabench
    return json.loads(_sabench.sweep_summary(str(path)))


def _groups(summary):
    rows = []
    for g in summary.get("groups", []):
        row = {k: v for k, v in g.get("params", {}).items()}
        row["runs"] = g.get("runs")
        row["finished"] = g.get("finished")
        for metric, stats in g.get("metrics", {}).items():
            if isinstance(stats, dict):
                for s, v in stats.items():
                    row[f"{metric}.{s}"] = v
        rows.append(row)
    try:
        import pandas as pd
        return pd.DataFrame(rows)
    except ImportError:  # pragma: no cover
        import numpy as np
        keys = sorted({k for r in rows for k in r})
        return {k: np.array([r.get(k) for r in rows]) for k in keys}


def load(path):
    """The sweep in directory `path` (or the directory of the runs.csv `path` names): works on a
    sweep's output and on the committed reference (results/fig6, ...: no per-run files)."""
    p = pathlib.Path(path)
    if p.is_file():
        p = p.parent
    if not (p / "runs.csv").is_file() and not (p / "summary.json").is_file():
        raise FileNotFoundError(f"{path}: no runs.csv or summary.json (a sweep's output directory)")
    return Sweep(p)
