#!/usr/bin/env python3
"""The per-cycle overhead of an arbiter written in Python: direct control in C++ (mode "direct")
against the same arbiter in Python (sabench.register_arbiter, u_t = g_H), on the same spraying job,
alternated `--repeats` times. Both must give the same trajectory (cycles_digest); the figure is the
setup phase's time per cycle (where the arbiter runs: the median over the cycles of setup_wall_s
and setup_cpu_s), the two modes' difference (the Python call) and ratio, measured in this one run:
no absolute time is asserted. Usage (from the build tree's package):
    PYTHONPATH=build/python /usr/bin/python3 bench/python_arbiter.py [--points N] [--repeats R]"""
import argparse
import statistics
import sys
import time

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--points", type=int, default=200, help="operator.points of the spraying job (default 200)")
ap.add_argument("--repeats", type=int, default=3, help="runs of each mode, alternated (default 3)")
a = ap.parse_args()

import sabench  # noqa: E402 (after the arguments: --help needs no package)

sabench.register_arbiter("py_direct", lambda x: x.g_H, meaning="direct control, in Python", assists=False)
config = {"operator.points": a.points, "operator.rows": 2, "run.approach_cycles": 5, "render.enabled": False}
per = {"direct": [], "py_direct": []}
digests = {}
for _ in range(a.repeats):
    for mode in per:
        t0 = time.perf_counter()
        r = sabench.run("spray", dict(config, mode=mode))
        c = r.cycles
        per[mode].append((statistics.median(c["setup_wall_s"]), statistics.median(c["setup_cpu_s"]),
                          (time.perf_counter() - t0) / len(c)))
        digests.setdefault(mode, set()).add(r.metrics["cycles_digest"])
same = len(digests["direct"] | digests["py_direct"]) == 1
n = len(c)
print(f"spraying, {n} cycles a run, {a.repeats} runs a mode; same trajectory (cycles_digest): {same}")
print("| arbiter | setup wall / cycle (us) | setup CPU / cycle (us) | whole run / cycle (us) |")
print("|---|---|---|---|")
med = {m: [statistics.median(x[i] for x in v) * 1e6 for i in range(3)] for m, v in per.items()}
for m, (w, cpu, whole) in med.items():
    print(f"| {'C++ direct' if m == 'direct' else 'Python direct'} | {w:.1f} | {cpu:.1f} | {whole:.1f} |")
d, p = med["direct"], med["py_direct"]
print(f"Python arbiter overhead per cycle: setup wall +{p[0] - d[0]:.1f} us (ratio {p[0] / d[0]:.2f}), "
      f"CPU +{p[1] - d[1]:.1f} us (ratio {p[1] / d[1]:.2f}), whole cycle ratio {p[2] / d[2]:.3f}")
sys.exit(0 if same else 1)
