"""The spraying sections of REPORT.md and their figures, from the sweep outputs (scripts/make-figures
calls sections()): Fig. 6 with every mode, Fig. 7 in the acting regime (setup, solve and iterations
against the points, both backends), the trade-off fronts of bench/spray_tradeoff.toml and the
comparison at matched overlap, and the beyond-the-paper sweeps (walls, g_a_eval, history).

Every result stands beside the activity of its mechanism (metrics.json "activity": constraint rows
active, g_A non-zero, alpha non-zero, the path's deflection from the operator's input); a comparison
whose mechanism did not act says so instead of giving a verdict. Times are thread CPU time (robust
to the load of the shared cores) unless a column says wall; the paper's mean-variance is given on
both clocks.
"""
import base64
import bisect
import csv
import json
import math
import os
import statistics
import tomllib
import zlib

import numpy as np

from figure_style import log_axis, plt, save, series, US
from report_common import NOT_TESTABLE, fmt, input_error, mean_std, num, rows, sweep_section
from report_common import method as run_method

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER = tomllib.load(open(os.path.join(HERE, "..", "bench", "paper.toml"), "rb"))

COV = [("coverage.coverage", "coverage"), ("coverage.overlap_thickness", "overlap (> h*)"),
       ("coverage.overlap_passes", "overlap (2+ passes)"), ("coverage.thickness_cv", "thickness CV"),
       ("coverage.overspray", "overspray")]
OVERLAP, OVERSPRAY, COVERAGE = "coverage.overlap_thickness", "coverage.overspray", "coverage.coverage"
# The claim on the variance of a phase is testable only when the work it attributes the variance to
# is this many times the timing noise (see setup_variance_rule).
NOISE_FACTOR = 3.0


def sections(rep, figdir):
    fig6(rep, figdir)
    fig7(rep, figdir)
    tradeoff(rep, figdir)
    beyond(rep)


# ---------------------------------------------------------------- runs, methods, activity
_config_cache = {}


# --- What the figures need beyond runs.csv, kept in the sweep's figure_data.json so that the
# committed reference (tables only, no runs/) rebuilds every figure: the config keys the figures
# read, and for the timing figures the per-point medians of timing.csv.
FIGURE_DATA = "figure_data.json"
FIGURE_KEYS = ("modulation.beta", "blending.arbitration", "solver.backend", "task.avoid_screening", "modulation.eval",
               "task.avoid_radius", "modulation.beta_0", "blending.alpha_max", "modulation.sigma")
TIMING_SWEEPS = ("fig7", "history")  # the sweeps whose figures plot timing.csv
HISTORY_ROWS = 500  # rows of timing_by_points kept per run of the history sweep
# Fig. 6's maps: the thickness grid of each setting's first seed (record.thickness), averaged into
# cells of about MAP_CELL m and kept as micrometres, uint16 little-endian, zlib, base64 (a few kB a map).
MAP_CELL = 0.01
_data_cache = {}


def figure_data(sweep_dir):
    """The sweep's figure_data.json ({"runs": {id: {"config": {...}, "timing_by_points": [...]}}}), {} if none."""
    if sweep_dir not in _data_cache:
        path = os.path.join(sweep_dir, FIGURE_DATA)
        try:
            with open(path) as f:
                _data_cache[sweep_dir] = json.load(f)
        except FileNotFoundError:
            _data_cache[sweep_dir] = {}
        except ValueError as e:  # the figures were drawn without it, and the report said nothing
            input_error(f"{path}: not JSON ({e}): make-figures writes it from the runs' files; "
                        "restore it (the reference's is committed)")
        if not isinstance(_data_cache[sweep_dir], dict) or not isinstance(_data_cache[sweep_dir].get("runs", {}), dict):
            input_error(f"{path}: expected an object with \"runs\": {{run id: ...}}; restore it")
    return _data_cache[sweep_dir].get("runs", {})


def write_figure_data(sweep_dir, rs):
    """figure_data.json from the runs' own files (a reproduce or scripts/run output); nothing when the
    runs' files are not there (the reference: its figure_data.json is what it has)."""
    if not rs or not os.path.isdir(os.path.join(sweep_dir, "runs")):
        return
    out = {}
    timing = os.path.basename(os.path.normpath(sweep_dir)) in TIMING_SWEEPS
    first_seed = min(int(x["seed"]) for x in rs)  # the seed whose thickness maps Fig. 6 shows
    for r in rs:
        run_dir = os.path.join(sweep_dir, "runs", r["run"])
        if not os.path.exists(os.path.join(run_dir, "metrics.json")):
            return  # not the runs' files: keep what is there
        e = {"config": {k: config(sweep_dir, r, k) for k in FIGURE_KEYS if config(sweep_dir, r, k) is not None}}
        if timing and os.path.exists(os.path.join(run_dir, "timing.csv")):
            n, su, so, it = timing_by_points(run_dir)
            # Full precision: a median between two samples is off a round decimal by an ulp, and the
            # report's rounding of it must come out as from timing.csv.
            rows = [[int(a), float(b), float(c), float(d)] for a, b, c, d in zip(n, su, so, it)]
            # The history sweep's runs reach 10^4 points, one row each: the reference keeps at most
            # HISTORY_ROWS of them, evenly spaced (its figures redrawn from them; figures and numbers
            # from a run's own files use every row). fig7 (469 points) keeps every row.
            step = max(1, -(-len(rows) // HISTORY_ROWS)) if os.path.basename(os.path.normpath(sweep_dir)) == "history" else 1
            e["timing_by_points"] = rows[::step] if step == 1 or rows[-1] in rows[::step] else rows[::step] + [rows[-1]]
            # The medians the tables print, over every row: kept beside the thinned rows, so that a
            # table rebuilt from the reference is the run's number for number.
            e["timing_medians"] = timing_medians_of(su, so)
        if int(r["seed"]) == first_seed and os.path.exists(os.path.join(run_dir, "thickness.csv")):
            e["thickness"] = thickness_map(os.path.join(run_dir, "thickness.csv"))
        out[r["run"]] = e
    path = os.path.join(sweep_dir, FIGURE_DATA)
    tmp = f"{path}.tmp-{os.getpid()}"  # whole or not at all: the next make-figures reads it
    try:
        with open(tmp, "w") as f:
            json.dump({"about": "what scripts/make-figures needs beyond runs.csv (figures_spray.py FIGURE_KEYS, "
                                "TIMING_SWEEPS)", "runs": out}, f, sort_keys=True)
            f.write("\n")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    _data_cache.pop(sweep_dir, None)


def read_thickness_csv(path):
    """thickness.csv (record.thickness): the grid's geometry, the target rectangle and h in mm, [v][u]."""
    geo = {}
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            words = line[1:].split()
            if words and words[0] in ("grid", "target"):
                geo.update({k: float(v) for k, v in (w.split("=") for w in words[1:])})
    h = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    return geo, h


def thickness_map(path):
    """A run's thickness grid averaged into blocks of about MAP_CELL, for figure_data.json."""
    geo, h = read_thickness_csv(path)
    k = max(1, round(MAP_CELL / geo["du"]))
    nv, nu = h.shape[0] // k, h.shape[1] // k
    blocks = h[:nv * k, :nu * k].reshape(nv, k, nu, k).mean(axis=(1, 3))
    um = np.clip(np.rint(blocks * 1e3), 0, 65535).astype("<u2")
    return {"nu": nu, "nv": nv, "u0": geo["u0"], "v0": geo["v0"], "du": geo["du"] * k, "dv": geo["dv"] * k,
            "target": [geo["u_min"], geo["u_max"], geo["v_min"], geo["v_max"]],
            "h_um_u16_zlib_b64": base64.b64encode(zlib.compress(um.tobytes(), 9)).decode("ascii")}


def map_of(m):
    """A figure_data thickness map as (h in mm [v][u], extent, target)."""
    h = np.frombuffer(zlib.decompress(base64.b64decode(m["h_um_u16_zlib_b64"])), dtype="<u2").reshape(m["nv"], m["nu"])
    h = h / 1e3
    extent = [m["u0"], m["u0"] + m["nu"] * m["du"], m["v0"], m["v0"] + m["nv"] * m["dv"]]
    return h, extent, m["target"]


def config(sweep_dir, r, dotted, default=None):
    """A key of the run's effective config (its metrics.json, else the sweep's figure_data.json), for
    keys the sweep did not vary."""
    path = os.path.join(sweep_dir, "runs", r["run"], "metrics.json")
    if path not in _config_cache:
        try:
            _config_cache[path] = json.load(open(path)).get("config", {})
        except (OSError, ValueError):
            _config_cache[path] = None
    v = _config_cache[path]
    if v is None:
        return figure_data(sweep_dir).get(r["run"], {}).get("config", {}).get(dotted, default)
    for part in dotted.split("."):
        if not isinstance(v, dict) or part not in v:
            return default
        v = v[part]
    return v


def method(sweep_dir, r):
    """The run's method as the binary recorded it (report_common.method): e.g. "modulation (kernel beta)"."""
    return run_method(r)


def backend(sweep_dir, r):
    return r.get("solver.backend") or config(sweep_dir, r, "solver.backend", "ipopt")


def acted(r):
    """Whether the run's own mechanism acted in some cycle: the signal its arbiter declares
    (activity.acted_cycles_fraction, `sabench config --modes`); None for a mode without one (direct
    control)."""
    has = num(r, "activity.has_mechanism")
    return None if has == 0 else num(r, "activity.acted_cycles_fraction") > 0


# How the report says what a mechanism's signal measured (the activity_summary field its arbiter
# declares, recorded as metrics.json "acts"), with the size that goes with it: keyed by the signal, not
# the mode, so a new arbiter with one of these signals is described without a change here.
SIGNALS = {"constraint_active_cycles_fraction": ("rows active", "constraint_active_per_cycle_mean", "{:.1f} a cycle"),
           "gA_nonzero_cycles_fraction": ("g_A non-zero", "gA_norm_mean_when_nonzero_mm", "{:.1f} mm"),
           "alpha_nonzero_cycles_fraction": ("alpha > 0", "alpha_mean", "mean {:.2f}")}


def activity_text(rs):
    """The mechanism's activity over runs rs of one method (means): what acted, how often, how much."""
    r = rs[0]
    mean = lambda k: mean_std([num(x, k) for x in rs])[0]  # noqa: E731
    defl = f"deflection {mean('activity.path_deflection_mean_mm'):.1f} mm (max {mean('activity.path_deflection_max_mm'):.0f})"
    signal = r.get("acts") or ""
    if not signal:  # a mode without a mechanism of its own (direct control)
        return defl
    what, size, size_text = SIGNALS.get(signal, (f"{signal} > 0", None, None))
    text = f"{what} in {100 * mean('activity.acted_cycles_fraction'):.0f} % of cycles"
    if size:
        text += ", " + size_text.format(mean("activity." + size))
    return f"{text}; {defl}"


def group(rs, key):
    out = {}
    for r in rs:
        out.setdefault(key(r), []).append(r)
    return out


def cells(rs, keys):
    return [fmt(*mean_std([num(r, k) for r in rs])[:2]) for k in keys]


# ---------------------------------------------------------------- Fig. 6
def fig6(rep, figdir):
    d, rs = sweep_section(rep, "fig6", "## Fig. 6: spraying under every mode")
    if not rs:
        return
    rep.add("Mean ± std over seeds (operator jitter differs per seed), every mode at its defaults (docs/spraying.md \"The acting "
            "regime\"). The paper reports this figure qualitatively for direct control and modulation: direct control "
            "gives high overlap and low coverage, modulation more coverage and less overlap.", "",
            "| method | " + " | ".join(n for _, n in COV) + " | activity | runs |", "|---|" + "---|" * (len(COV) + 2))
    by = group(rs, lambda r: method(d, r))
    for m, v in by.items():
        rep.add(f"| {m} | " + " | ".join(cells(v, [k for k, _ in COV])) + f" | {activity_text(v)} | {len(v)} |")
    rep.add("")
    base = by.get("direct")
    mod = by.get("modulation (constant beta)")
    if base and mod:
        cd, cm = (mean_std([num(r, COVERAGE) for r in g])[0] for g in (base, mod))
        od, om = (mean_std([num(r, OVERLAP) for r in g])[0] for g in (base, mod))
        if not any(acted(r) for r in mod):
            rep.claim("Modulation gives more coverage and less overlap than direct control", NOT_TESTABLE,
                      "g_A was 0 in every cycle: the mechanism did not act")
        else:
            seeds = sorted({r["seed"] for r in rs})
            per_seed = 0
            for s in seeds:
                a = [r for r in base if r["seed"] == s]
                b = [r for r in mod if r["seed"] == s]
                if a and b and num(b[0], COVERAGE) > num(a[0], COVERAGE) and num(b[0], OVERLAP) < num(a[0], OVERLAP):
                    per_seed += 1
            rep.claim("Modulation gives more coverage and less overlap than direct control", cm > cd and om < od,
                      f"coverage {cd:.3f} -> {cm:.3f}, overlap {od:.3f} -> {om:.3f}; in {per_seed} of {len(seeds)} seeds both; "
                      f"{activity_text(mod)}")
    if base:
        od = mean_std([num(r, OVERLAP) for r in base])[0]
        for m, v in by.items():
            if m == "direct" or (m == "modulation (constant beta)"):
                continue
            if not any(acted(r) for r in v):
                rep.add(f"- {m} against direct control: no comparison, its mechanism did not act.")
                continue
            om = mean_std([num(r, OVERLAP) for r in v])[0]
            rep.add(f"- {m} against direct control: overlap {od:.3f} -> {om:.3f} ({100 * (om / od - 1):+.0f} %), "
                    f"overspray {mean_std([num(r, OVERSPRAY) for r in base])[0]:.3f} -> "
                    f"{mean_std([num(r, OVERSPRAY) for r in v])[0]:.3f}; {activity_text(v)}.")
    rep.add("")
    fig6_maps(d, by, figdir)


def fig6_maps(d, by, figdir):
    """Each method's thickness map (its first seed) on one colour scale, then each method minus direct
    control at the same seed (the same operator jitter) on one diverging scale: where the methods
    differ, which six near-identical maps would not show."""
    fd = figure_data(d)
    shown = []
    for m, v in by.items():
        r = min(v, key=lambda r: int(r["seed"]))
        mp = fd.get(r["run"], {}).get("thickness")
        shown.append((m, r, map_of(mp) if mp else None))
    base = next((x for x in shown if x[0] == "direct" and x[2] is not None), None)
    diffs = [x for x in shown if base and x is not base and x[2] is not None and x[2][0].shape == base[2][0].shape]
    cols = min(3, len(shown))
    rows_t, rows_d = math.ceil(len(shown) / cols), math.ceil(len(diffs) / cols)
    fig, axes = plt.subplots(rows_t + rows_d, cols, figsize=(6 * cols, 4.4 * (rows_t + rows_d)), squeeze=False,
                             layout="constrained")
    for ax in axes.flat:
        ax.axis("off")
    h_max = max((x[2][0].max() for x in shown if x[2] is not None), default=1.0)
    d_max = max((np.abs(x[2][0] - base[2][0]).max() for x in diffs), default=1.0) or 1.0

    def outline(ax, target):
        u0, u1, v0, v1 = target
        ax.plot([u0, u1, u1, u0, u0], [v0, v0, v1, v1, v0], color="k", lw=0.8, ls="--")

    im_t = im_d = None
    for ax, (m, r, mp) in zip(axes.flat, shown):
        act = "" if acted(r) is None else (" (acted)" if acted(r) else " (did not act)")
        title = (f"{m}{act}, seed {r['seed']}\ncoverage {num(r, COVERAGE):.3f}, overlap {num(r, OVERLAP):.3f}, "
                 f"overspray {num(r, OVERSPRAY):.3f}")
        ax.set_title(title, fontsize=9)
        if mp is None:
            ax.text(0.5, 0.5, "no thickness map: the sweep ran without\nrecord.thickness (the run's coverage.png has it)",
                    ha="center", va="center", transform=ax.transAxes, fontsize=9)
            continue
        h, extent, target = mp
        ax.axis("on")
        im_t = ax.imshow(h, origin="lower", extent=extent, cmap="viridis", vmin=0, vmax=h_max)
        outline(ax, target)
        ax.set_xlabel("u (m)", fontsize=8)
        ax.set_ylabel("v (m)", fontsize=8)
    for ax, (m, r, mp) in zip(axes.flat[rows_t * cols:], diffs):
        h, extent, target = mp
        ax.axis("on")
        im_d = ax.imshow(h - base[2][0], origin="lower", extent=extent, cmap="RdBu_r", vmin=-d_max, vmax=d_max)
        outline(ax, target)
        ax.set_title(f"{m} minus direct control, seed {r['seed']}", fontsize=9)
        ax.set_xlabel("u (m)", fontsize=8)
        ax.set_ylabel("v (m)", fontsize=8)
    if im_t is not None:
        fig.colorbar(im_t, ax=list(axes[:rows_t].flat), shrink=0.6, label="thickness h (mm)")
    if im_d is not None:
        fig.colorbar(im_d, ax=list(axes[rows_t:].flat), shrink=0.6, label="difference to direct control (mm)")
    fig.suptitle("Fig. 6: sprayed thickness under every mode (one scale; dashed: the target), and each mode minus "
                 "direct control (one diverging scale)")
    save(fig, os.path.join(figdir, "fig6.png"), dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------- Fig. 7
def timing_by_points(run_dir):
    """Per number of points: the median over repetitions of setup and solve time (thread CPU, s) and
    of the iterations."""
    path = os.path.join(run_dir, "timing.csv")
    if not os.path.exists(path):  # the reference: the medians kept in figure_data.json
        sweep_dir, run = os.path.dirname(os.path.dirname(run_dir)), os.path.basename(run_dir)
        rows_ = figure_data(sweep_dir).get(run, {}).get("timing_by_points", [])
        cols = list(zip(*rows_)) if rows_ else [[], [], [], []]
        return tuple(np.array(c, dtype=int if i == 0 else float) for i, c in enumerate(cols))
    by = {}
    with open(path, newline="") as f:
        for t in csv.DictReader(f):
            by.setdefault(int(t["n_points"]), []).append(
                (float(t.get("setup_cpu_s") or t["setup_wall_s"]), float(t.get("solve_cpu_s") or t["solve_wall_s"]),
                 float(t["iterations"])))
    n = np.array(sorted(by))
    med = lambda i: np.array([statistics.median(x[i] for x in by[k]) for k in n])  # noqa: E731
    return n, med(0), med(1), med(2)


def timing_medians_of(su, so):
    """{setup, setup_tail (the last 10 % of cycles), solve}: medians of the per-point setup and solve times (s)."""
    return {"setup": float(np.median(su)), "setup_tail": float(np.median(su[int(0.9 * len(su)):])),
            "solve": float(np.median(so))}


def timing_medians(run_dir):
    """A run's timing_medians_of, as figure_data.json keeps them (every row's), else from its timing rows."""
    sweep_dir, run = os.path.dirname(os.path.dirname(run_dir)), os.path.basename(run_dir)
    kept = figure_data(sweep_dir).get(run, {}).get("timing_medians")
    if kept:
        return kept
    _, su, so, _ = timing_by_points(run_dir)
    return timing_medians_of(su, so)


def growth(n, y):
    """(slope of a least-squares line through (n, y), median of y over the last fifth of the range of
    points divided by the median over the first fifth, minus 1)."""
    if len(n) < 2:
        return math.nan, math.nan
    slope = np.polyfit(n, y, 1)[0]
    lo, hi = n.min() + 0.2 * (n.max() - n.min()), n.max() - 0.2 * (n.max() - n.min())
    return slope, float(np.median(y[n >= hi]) / np.median(y[n <= lo]) - 1)


def fifths(n, y):
    """Medians of y over the first and the last fifth of the range of points."""
    lo, hi = n.min() + 0.2 * (n.max() - n.min()), n.max() - 0.2 * (n.max() - n.min())
    return float(np.median(y[n <= lo])), float(np.median(y[n >= hi]))


BACKEND_NAMES = {"ipopt": "Ipopt", "slsqp": "SLSQP"}


# Keys that choose how the same result is computed (no variant of a method: `sabench config --modes`),
# and how a label says their value where a sweep sets them.
COMPUTE_AXES = (("task.avoid_screening", {"full": "full, the paper's", "working_set": "working set"}.get),
                ("modulation.eval", "{} g_A".format))


def fig7_label(sweep_dir, r):
    """The run's method with the values of the compute axes its sweep set for it, e.g. "constraint (full,
    the paper's)", "modulation (constant beta, direct g_A)"."""
    extra = [word(r[k]) or r[k] for k, word in COMPUTE_AXES if r.get(k)]
    m = method(sweep_dir, r)
    if not extra:
        return m
    return f"{m[:-1]}, {', '.join(extra)})" if m.endswith(")") else f"{m} ({', '.join(extra)})"


def fig7_pick(sel, mode, key, value):
    """The label in sel of the paper's run of mode with key = value (the paper's claims are about its two
    modes), or None."""
    return next((lab for lab, v in sel.items() if v[0]["mode"] == mode and v[0].get(key) == value), None)


def at_points(n, y, k):
    i = bisect.bisect_left(list(n), k)
    return y[i] if i < len(n) and n[i] == k else math.nan


def setup_variance_rule(runs_, mod, con):
    """The rule for the Fig. 7a claim on setup variance (modulation's larger than the constraint
    mode's). A variance of timed setups says something about the setup's work only when that work
    stands out of the timer and OS noise. The noise: sigma_0, the square root of the constraint
    mode's setup mean-variance (thread CPU), the spread of timing the same steps without the sum
    over the points. The work the claim puts the variance down to: modulation's setup median over
    the last fifth of the points minus the constraint mode's (the paper's direct sum over ~460
    points). Testable when that extra work is at least NOISE_FACTOR sigma_0."""
    (_, n_m, su_m, _, _), (rc, n_c, su_c, _, _) = runs_[mod], runs_[con]
    sigma0 = math.sqrt(max(num(rc, "timing.setup_cpu_mean_variance_s2"), 0.0))
    extra = fifths(n_m, su_m)[1] - fifths(n_c, su_c)[1]
    return extra >= NOISE_FACTOR * sigma0, extra, sigma0


def fig7(rep, figdir):
    d, rs = sweep_section(rep, "fig7", "## Fig. 7: setup and solve time against the points in the scene")
    if not rs:
        return
    runs_ = {}
    for r in rs:
        n, su, so, it = timing_by_points(os.path.join(d, "runs", r["run"]))
        runs_[(fig7_label(d, r), backend(d, r))] = (r, n, su, so, it)
    reps = {int(num(r, "timing.repetitions")) for r in rs if not math.isnan(num(r, "timing.repetitions"))}
    rep.add(f"Per cycle, the median over {'/'.join(map(str, sorted(reps)))} repetitions of the same job, thread CPU time "
            "(setup: task.observe, policy, arbiter, set_goal with problem.prepare(); solve: the backend's solve, screening "
            "included, since screening is a way of solving the full set); growth = the median over the last fifth of the "
            "range of points against the median over the first fifth. Mean-variance (the paper's: the variance over "
            "repetitions of each cycle's time, averaged over cycles) on both clocks. Iterations count every working-set "
            "round. Over-period: cycles whose setup + solve CPU exceeded the 20 ms period.", "")
    for b in sorted({k[1] for k in runs_}):
        sel = {lab: v for (lab, bb), v in runs_.items() if bb == b}
        last = max(int(v[1].max()) for v in sel.values() if len(v[1]))
        pts = [p for p in (0, 100, 200, last) if p <= last]
        # Narrow tables, one subject each: the counts and growth, the times at given points, the
        # mean-variances against the paper's.
        rep.add(f"### Backend {b}", "",
                "| run | iterations (mean ± std) | paper | setup growth | solve growth | over-period | failed |",
                "|---|---|---|---|---|---|---|")
        for lab, (r, n, su, so, it) in sel.items():
            p_it = PAPER["fig7"]["iterations"].get(r["mode"])  # the paper's two modes
            paper_it = f"{p_it['mean']} ± {p_it['std']}" if p_it else "-"
            rep.add(f"| {lab} | {fmt(num(r, 'timing.iterations_mean'), num(r, 'timing.iterations_std'))} | {paper_it} | {100 * growth(n, su)[1]:+.0f} % | {100 * growth(n, so)[1]:+.0f} % | "
                    f"{fmt(num(r, 'solver.over_period_cycles'))} | {fmt(num(r, 'solver.failures'))} |")
        rep.add("", f"Times at {'/'.join(map(str, pts))} points ({US}, thread CPU) and what each mechanism did:", "",
                "| run | setup | solve | activity |", "|---|---|---|---|")
        for lab, (r, n, su, so, it) in sel.items():
            rep.add(f"| {lab} | {' / '.join(fmt(1e6 * at_points(n, su, k)) for k in pts)} | "
                    f"{' / '.join(fmt(1e6 * at_points(n, so, k), digits=4) for k in pts)} | {activity_text([r])} |")
        rep.add("", "Mean-variance (s^2), thread CPU / wall clock, against the paper's:", "",
                "| run | setup | paper | solve | paper |", "|---|---|---|---|---|")
        for lab, (r, n, su, so, it) in sel.items():
            paper = {k: PAPER["fig7"][k].get(r["mode"]) for k in ("setup_mean_variance", "solve_mean_variance")}
            paper = {k: "-" if v is None else fmt(v) for k, v in paper.items()}
            rep.add(f"| {lab} | {fmt(num(r, 'timing.setup_cpu_mean_variance_s2'))} / "
                    f"{fmt(num(r, 'timing.setup_wall_mean_variance_s2'))} | {paper['setup_mean_variance']} | "
                    f"{fmt(num(r, 'timing.solve_cpu_mean_variance_s2'))} / {fmt(num(r, 'timing.solve_wall_mean_variance_s2'))} | "
                    f"{paper['solve_mean_variance']} |")
        rep.add("", "Robust spread over the cycles of the first repetition (`solver_summary`), both clocks:", "",
                f"| run | setup CPU median / MAD / p99 ({US}) | setup wall median / MAD / p99 ({US}) | "
                f"solve CPU median / MAD / p99 ({US}) | solve wall median / MAD / p99 ({US}) |", "|---|---|---|---|---|")
        for lab, (r, *_) in sel.items():
            spread = lambda k: " / ".join(fmt(1e6 * num(r, f'solver.{k}.{q}')) for q in ("median", "mad", "p99"))  # noqa: E731
            rep.add(f"| {lab} | {spread('setup_cpu_s')} | {spread('setup_wall_s')} | {spread('solve_cpu_s')} | "
                    f"{spread('solve_wall_s')} |")
        rep.add("")
        fig7_claims(rep, sel, b)
        rep.add("")
    for name, idx, what, unit in (("fig7a", 2, "setup time", US), ("fig7b", 3, "solve time", US),
                                  ("fig7c", 4, "iterations", "count")):
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
        labels = sorted({k[0] for k in runs_})
        for (lab, b), (r, n, *ys) in sorted(runs_.items()):
            y = ys[idx - 2] * (1e6 if idx < 4 else 1)
            st = series(labels.index(lab), linestyle="-" if b == "ipopt" else "--")
            if len(n) < 2:
                continue
            # The backend in the legend entry itself: solid line and filled marker Ipopt, dashed and open SLSQP.
            face = st["color"] if b == "ipopt" else "white"
            # Per-cycle medians as faint markers, every 10th; a running median over 25 points as the line.
            ax.plot(n[::10], y[::10], linestyle="none", marker=st["marker"], ms=3, color=st["color"], mfc=face, alpha=0.35)
            k = 25
            smooth = np.array([np.median(y[max(0, i - k):i + k + 1]) for i in range(len(y))])
            ax.plot(n, smooth, color=st["color"], linestyle=st["linestyle"], lw=1.6, marker=st["marker"], ms=6,
                    mfc=face, markevery=[len(n) - 1], label=f"{lab}: {BACKEND_NAMES.get(b, b)}")
        ax.set_xlabel("points in the scene (count)")
        ax.set_ylabel(f"{what} ({unit}{', thread CPU' if idx < 4 else ''}; median over repetitions)")
        ax.set_title(f"Fig. 7{'abc'[idx - 2]}: {what} vs points (markers: every 10th cycle; lines: running median; "
                     "Ipopt solid, filled; SLSQP dashed, open)", fontsize=8)
        if idx in (2, 3):
            log_axis(ax, "y")
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        save(fig, os.path.join(figdir, f"{name}.png"))
        plt.close(fig)


def fig7_claims(rep, sel, b):
    lab_direct, lab_fast = (fig7_pick(sel, "modulation", "modulation.eval", e) for e in ("direct", "fast"))
    mod_direct, mod_fast = sel.get(lab_direct), sel.get(lab_fast)
    mod = lab_direct or lab_fast
    con = fig7_pick(sel, "constraint", "task.avoid_screening", "full")
    tag = f" [{b}]"
    if mod_direct:
        sg = growth(mod_direct[1], mod_direct[2])
        rep.claim("Fig. 7a: modulation's setup time grows with the points (paper's direct sum)" + tag,
                  sg[0] > 0 and sg[1] > 0.05,
                  f"slope {fmt(1e12 * sg[0])} ps per point, last fifth {100 * sg[1]:+.0f} % against the first; threshold: > +5 %")
    if mod_fast and mod_direct:
        rep.add(f"- With the fast g_A (running sums, O(1) per cycle) modulation's setup growth is "
                f"{100 * growth(mod_fast[1], mod_fast[2])[1]:+.0f} % (direct sum: {100 * growth(mod_direct[1], mod_direct[2])[1]:+.0f} %).")
    if not (mod and con):
        return
    rc = sel[con][0]
    bound = num(rc, "activity.constraint_active_cycles_fraction") > 0
    why_not = "the constraint's rows were never active: its cost is that of rows that never bind"
    c_su, c_so = np.median(sel[con][2]), np.median(sel[con][3])
    rep.claim("Fig. 7a: the constraint mode's setup time is negligible next to its solve time" + tag, c_su < 0.01 * c_so,
              f"median setup {fmt(1e6 * c_su)} {US} vs solve {fmt(1e6 * c_so, digits=4)} {US}; threshold: < 1 %")
    cs, ms_ = growth(sel[con][1], sel[con][3]), growth(sel[mod][1], sel[mod][3])
    rep.claim("Fig. 7b: the solve time grows faster with the points in the constraint mode than with modulation" + tag,
              (cs[1] > ms_[1] + 0.1) if bound else NOT_TESTABLE,
              (f"last fifth of the points against the first: constraint {100 * cs[1]:+.0f} %, modulation {100 * ms_[1]:+.0f} %; "
               f"slopes {fmt(1e9 * cs[0])} and {fmt(1e9 * ms_[0])} ns per point; threshold: 10 points of percentage more; "
               f"rows active in {100 * num(rc, 'activity.constraint_active_cycles_fraction'):.0f} % of cycles") if bound else why_not)
    ic, im = num(rc, "timing.iterations_mean"), num(sel[mod][0], "timing.iterations_mean")
    rep.claim("Iterations are about the same in both modes (paper 12.73 vs 12.82)" + tag,
              (abs(ic - im) < 0.15 * max(ic, im)) if bound else NOT_TESTABLE,
              f"ours {ic:.2f} vs {im:.2f}; threshold: within 15 %" if bound else why_not)
    ok, extra, sigma0 = setup_variance_rule(sel, mod, con)
    vs_c, vs_m = num(rc, "timing.setup_cpu_mean_variance_s2"), num(sel[mod][0], "timing.setup_cpu_mean_variance_s2")
    rep.claim("Mean-variance: modulation's setup time varies more than the constraint mode's" + tag,
              (vs_m > vs_c) if ok else NOT_TESTABLE,
              (f"ours {fmt(vs_m)} vs {fmt(vs_c)} s^2 thread CPU (paper 6.11e-8 vs 5.58e-12)" if ok else
               f"over the last fifth of the points modulation's setup median minus the constraint mode's is "
               f"{1e6 * extra:+.2g} {US}, less than {NOISE_FACTOR:g} x the timing noise sigma_0 = {fmt(1e6 * sigma0, digits=2)} {US} "
               "(the spread over repetitions of a setup without the sum): the two variances measure the same timer "
               "and OS noise"))
    vo_c, vo_m = num(rc, "timing.solve_cpu_mean_variance_s2"), num(sel[mod][0], "timing.solve_cpu_mean_variance_s2")
    rep.claim("Mean-variance: the constraint mode's solve time varies more than modulation's" + tag,
              (vo_c > vo_m) if bound else NOT_TESTABLE,
              f"ours {fmt(vo_c)} vs {fmt(vo_m)} s^2 thread CPU (paper 3.57e-6 vs 5.84e-7)" if bound else why_not)
    # The paper's constraint method computed another way (its screening): the same solution, other costs.
    for other in [lab for lab, v in sel.items() if lab != con and method(None, v[0]) == method(None, rc)]:
        so = sel[other]
        rep.add(f"- Beyond the paper, {other}: solve grows {100 * growth(so[1], so[3])[1]:+.0f} % over the points "
                f"(full: {100 * cs[1]:+.0f} %), median {fmt(1e6 * np.median(so[3]), digits=4)} {US} (full: {fmt(1e6 * c_so, digits=4)} {US}), "
                f"iterations {num(so[0], 'timing.iterations_mean'):.2f} (full {ic:.2f}), same solution "
                f"(overlap {num(so[0], OVERLAP):.4f} vs {num(rc, OVERLAP):.4f}).")


# ---------------------------------------------------------------- trade-off fronts
def strength(r):
    """The swept strength of a run's method, as the binary records it (metrics "strength": the magnitude
    of its arbiter's strength key, 0 for direct control, the start of every front)."""
    v = r.get("strength")
    return float(v) if v not in (None, "") else 0.0


def family(sweep_dir, r):
    """A front: the method, for the kernel with its width."""
    m = method(sweep_dir, r)
    if m == "modulation (kernel beta)":
        return f"modulation (kernel, sigma {fmt(100 * float(config(sweep_dir, r, 'modulation.sigma')), digits=2)} cm)"
    return m


def fronts(sweep_dir, rs):
    """{(scene, backend): {family: [run, ...] by strength, direct control first}}."""
    out = {}
    for (scene, b), v in group(rs, lambda r: (r["scene"], backend(sweep_dir, r))).items():
        direct = [r for r in v if r["mode"] == "direct"]
        fam = group([r for r in v if r["mode"] != "direct"], lambda r: family(sweep_dir, r))
        out[(scene, b)] = {f: direct + sorted(x, key=lambda r: strength(r)) for f, x in fam.items()}
    return out


def at_overlap(front, target, key):
    """key interpolated along a front (in its order of strength) at the first crossing of the target
    overlap between two runs whose mechanism acted (direct control counts), or None."""
    for a, b in zip(front, front[1:]):
        if acted(a) is False or acted(b) is False:
            continue
        oa, ob = num(a, OVERLAP), num(b, OVERLAP)
        if min(oa, ob) <= target <= max(oa, ob) and oa != ob:
            w = (target - oa) / (ob - oa)
            return (1 - w) * num(a, key) + w * num(b, key), a, b
    return None


def draw_fronts(ax, fronts_, families, y):
    """Each front of fronts_ ({family: runs}) as a line through (overlap, y(run)), a marker per run,
    hollow where the run's mechanism never acted."""
    for f, front in fronts_.items():
        st = series(families.index(f))
        xs, ys = [num(r, OVERLAP) for r in front], [y(r) for r in front]
        ax.plot(xs, ys, color=st["color"], linestyle=st["linestyle"], lw=1.3, label=f)
        for r, xx, yy in zip(front, xs, ys):
            ax.plot([xx], [yy], marker=st["marker"], color=st["color"], ms=6, linestyle="none", mec=st["color"],
                    mfc=st["color"] if acted(r) is not False else "white")
    ax.set_xlabel("overlap (share of sprayed cells above h*)")


def panel_grid(path, scenes, cols, draw):
    """A figure of a row of panels per scene, one per col: draw(ax, scene, col); a legend in the first."""
    fig, axes = plt.subplots(len(scenes), len(cols), figsize=(6 * len(cols), 4.6 * len(scenes)), squeeze=False)
    for row, scene in enumerate(scenes):
        for i, col in enumerate(cols):
            draw(axes[row][i], scene, col)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, path)
    plt.close(fig)


def tradeoff(rep, figdir):
    d, rs = sweep_section(rep, "spray_tradeoff", "## Beyond the paper: the methods at equal effect (trade-off fronts)")
    if not rs:
        return
    fr = fronts(d, rs)
    scenes = sorted({k[0] for k in fr})
    backends = sorted({k[1] for k in fr})
    shown_b = "slsqp" if "slsqp" in backends else backends[0]
    rep.add("Each method's strength swept (`bench/spray_tradeoff.toml`: the constraint's radius r, modulation's beta_0 with "
            "constant beta and with the kernel at three widths, blending's largest weight alpha_max in both variants), "
            "every front starting at direct control. Hollow markers: runs whose mechanism never acted. Figures: "
            f"`figures/tradeoff.png` (the fronts, {shown_b}), `figures/tradeoff_compute.png` (solve time against overlap, "
            "both backends).", "")
    families = sorted({f for v in fr.values() for f in v})
    # The fronts, and compute against overlap.
    def fronts_panel(ax, scene, col):
        key, name = col
        draw_fronts(ax, fr.get((scene, shown_b), {}), families, lambda r: num(r, key))
        ax.set_ylabel(name)
        ax.set_title(f"{scene}: overlap against {key.split('.')[-1]} ({shown_b})", fontsize=9)

    def compute_panel(ax, scene, b):
        solve = lambda r: 1e6 * num(r, "solver.solve_cpu_s.median")  # noqa: E731
        draw_fronts(ax, fr.get((scene, b), {}), families, solve)
        ax.set_ylabel(f"solve time, median ({US}, thread CPU)")
        ys = [solve(r) for v in fr.get((scene, b), {}).values() for r in v if solve(r) > 0]
        if ys and max(ys) > 4 * min(ys):  # a log axis where the times span more than a factor 4
            log_axis(ax, "y")
        ax.set_title(f"{scene}, {b}: solve time against overlap", fontsize=9)

    panel_grid(os.path.join(figdir, "tradeoff.png"), scenes, [(OVERSPRAY, "overspray (share of material off the target)"),
                                                                (COVERAGE, "coverage (share of target cells)")], fronts_panel)
    panel_grid(os.path.join(figdir, "tradeoff_compute.png"), scenes, backends, compute_panel)
    # The runs.
    rep.add("| wall | method | strength | acted | coverage | overlap | overspray | deflection mean (mm) | failed solves "
            f"{' / '.join(backends)} | solve median {' / '.join(backends)} ({US}) |", "|---|---|---|---|---|---|---|---|---|---|")
    for scene in scenes:
        for f in families:
            runs_b = {b: fr.get((scene, b), {}).get(f, [])[1:] for b in backends}
            for i, r in enumerate(runs_b[backends[0]]):
                other = [runs_b[b][i] if i < len(runs_b[b]) else None for b in backends]
                flag = "-" if acted(r) is None else ("yes" if acted(r) else "**no**")
                rep.add(f"| {scene} | {f} | {fmt(strength(r))} | {flag} | {num(r, COVERAGE):.3f} | {num(r, OVERLAP):.3f} | "
                        f"{num(r, OVERSPRAY):.3f} | {num(r, 'activity.path_deflection_mean_mm'):.1f} | "
                        + " / ".join(fmt(num(o, 'solver.failures')) if o else "-" for o in other) + " | "
                        + " / ".join(f"{fmt(1e6 * num(o, 'solver.solve_cpu_s.median'), digits=4)}" if o else "-" for o in other) + " |")
    rep.add("")
    # Matched overlap.
    targets = (0.05, 0.10, 0.15, 0.20, 0.30)
    rep.add("### At matched overlap", "",
            "Each front interpolated linearly (in its order of strength) at the first crossing of the overlap, between runs "
            f"whose mechanism acted; overspray and coverage from the {shown_b} runs, solve medians (thread CPU) per backend; "
            "'-': the front does not reach that overlap.", "",
            f"| wall | overlap | method | overspray | coverage | solve median {' / '.join(backends)} ({US}) | least overspray |",
            "|---|---|---|---|---|---|---|")
    summary = {}
    for scene in scenes:
        for t in targets:
            res = {}
            for f in families:
                front = fr.get((scene, shown_b), {}).get(f, [])
                osp = at_overlap(front, t, OVERSPRAY)
                if osp is None:
                    continue
                cov = at_overlap(front, t, COVERAGE)
                solve = []
                for b in backends:
                    s = at_overlap(fr.get((scene, b), {}).get(f, []), t, "solver.solve_cpu_s.median")
                    solve.append(f"{fmt(1e6 * s[0], digits=4)}" if s else "-")
                res[f] = (osp[0], cov[0], solve)
            if not res:
                continue
            best = min(res, key=lambda f: res[f][0])
            summary[(scene, t)] = (best, res)
            for f, (o, c, s) in res.items():
                rep.add(f"| {scene} | {t:.2f} | {f} | {o:.3f} | {c:.3f} | {' / '.join(s)} | {'**yes**' if f == best else ''} |")
    rep.add("")
    for scene in scenes:
        got = [(t, summary[(scene, t)]) for t in targets if (scene, t) in summary]
        if got:
            rep.add(f"- {scene}: least overspray at matched overlap: " + "; ".join(
                f"{t:.2f}: {best} ({res[best][0]:.3f}, solve {' / '.join(res[best][2])} {US})" for t, (best, res) in got) + ".")
    rep.add("")


# ---------------------------------------------------------------- beyond the paper
def beyond(rep):
    rep.add("## Beyond the paper", "")
    d = os.path.join(rep.root, "walls")
    rs = rows(d)
    if rs:
        rep.add("### Both walls, every mode at its defaults (the paper's future work: non-planar surfaces)", "",
                "| wall | method | backend | coverage | overlap | overspray | activity | iterations (mean ± std) | solve median "
                f"({US}, CPU) | failed solves | over-period |", "|---|---|---|---|---|---|---|---|---|---|---|")
        by = group(rs, lambda r: (r["scene"], method(d, r), backend(d, r)))
        for (scene, m, b), v in sorted(by.items()):
            r = v[0]
            rep.add(f"| {scene} | {m} | {b} | {num(r, COVERAGE):.3f} | {num(r, OVERLAP):.3f} | {num(r, OVERSPRAY):.3f} | "
                    f"{activity_text(v)} | {fmt(num(r, 'solver.iterations_mean'), num(r, 'solver.iterations_std'))} | "
                    f"{fmt(1e6 * num(r, 'solver.solve_cpu_s.median'), digits=4)} | {fmt(num(r, 'solver.failures'))} | "
                    f"{fmt(num(r, 'solver.over_period_cycles'))} |")
        rep.add("")
        for scene in sorted({k[0] for k in by}):
            for b in sorted({k[2] for k in by}):
                a, c = by.get((scene, "direct", b)), by.get((scene, "modulation (constant beta)", b))
                if not (a and c):
                    continue
                text = f"Fig. 6's claim on the {'curved' if 'curved' in scene else 'planar'} wall [{b}]"
                if not acted(c[0]):
                    rep.claim(text, NOT_TESTABLE, "g_A was 0 in every cycle: the mechanism did not act")
                    continue
                rep.claim(text, num(c[0], COVERAGE) > num(a[0], COVERAGE) and num(c[0], OVERLAP) < num(a[0], OVERLAP),
                          f"coverage {num(a[0], COVERAGE):.3f} -> {num(c[0], COVERAGE):.3f}, overlap {num(a[0], OVERLAP):.3f} -> "
                          f"{num(c[0], OVERLAP):.3f}; {activity_text(c)}")
        rep.add("")
    d = os.path.join(rep.root, "g_a_eval")
    rs = rows(d)
    if rs:
        rep.add("### Both evaluations of g_A", "",
                f"| beta | eval | coverage | overlap | activity | setup median ({US}, CPU) | solve median ({US}, CPU) |",
                "|---|---|---|---|---|---|---|")
        by = {}
        for r in rs:
            beta, ev = config(d, r, "modulation.beta", "constant"), config(d, r, "modulation.eval", "fast")
            by[(beta, ev)] = r
            rep.add(f"| {beta} | {ev} | {num(r, COVERAGE):.4f} | {num(r, OVERLAP):.4f} | {activity_text([r])} | "
                    f"{fmt(1e6 * num(r, 'solver.setup_cpu_s.median'))} | {fmt(1e6 * num(r, 'solver.solve_cpu_s.median'), digits=4)} |")
        rep.add("")
        for beta in ("constant", "kernel"):
            a, b = by.get((beta, "direct")), by.get((beta, "fast"))
            if a and b:
                diff = max(abs(num(a, k) - num(b, k)) for k, _ in COV)
                rep.claim(f"The fast g_A gives the direct sum's results ({beta} beta)",
                          diff < 1e-6 if acted(a) else NOT_TESTABLE,
                          f"largest difference of the coverage metrics {fmt(diff, digits=2)}" if acted(a) else
                          "g_A was 0 in every cycle: both sums add nothing")
        rep.add("")
    d = os.path.join(rep.root, "history")
    rs = rows(d)
    if rs:
        rep.add("### History sizes", "", f"| points | method | backend | setup median ({US}, CPU) | setup at the last 10 % of "
                f"cycles ({US}) | solve median ({US}, CPU) | working-set rows (mean) | activity | failed | run (s) |",
                "|---|---|---|---|---|---|---|---|---|---|")
        key = lambda r: (int(num(r, "cycles")), r["mode"], config(d, r, "modulation.eval", ""), backend(d, r))  # noqa: E731
        for r in sorted(rs, key=key):
            med = timing_medians(os.path.join(d, "runs", r["run"]))
            lab = fig7_label(d, r)
            rows_mean = num(r, "activity.constraint_rows_mean")
            rep.add(f"| {int(num(r, 'cycles'))} | {lab} | {backend(d, r)} | {fmt(1e6 * med['setup'])} | {fmt(1e6 * med['setup_tail'])} | "
                    f"{fmt(1e6 * med['solve'], digits=4)} | {f'{rows_mean:.1f}' if rows_mean > 0 else '-'} | "
                    f"{activity_text([r])} | {fmt(num(r, 'solver.failures'))} | {num(r, 'wall_s'):.0f} |")
        rep.add("")
