"""A CSV text as a pandas DataFrame where pandas is installed, else a dict of NumPy arrays."""
import csv
import io

import numpy as np

try:
    import pandas as _pd
except ImportError:  # pragma: no cover - Debian's python3-pandas is a dependency, but optional
    _pd = None


def table(text):
    if _pd is not None:
        return _pd.read_csv(io.StringIO(text))
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return {}
    cols = {}
    for j, name in enumerate(rows[0]):
        values = [r[j] if j < len(r) else "" for r in rows[1:]]
        try:
            cols[name] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            cols[name] = np.array(values)
    return cols
