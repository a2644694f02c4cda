"""Fig. 4 across operators and its sensitivity to the operator model (issue 14): the report sections
and figures from ROOT/grasp_profiles, ROOT/grasp_rotated and ROOT/grasp_sensitivity (bench/grasp_profiles.toml,
bench/grasp_rotated.toml, bench/grasp_sensitivity.toml). Called by scripts/make-figures: add(rep, figdir); the shared helpers are
scripts/report_common.py's."""
import math
import os

import numpy as np

from figure_style import plt, save, series
from report_common import NOT_TESTABLE, fmt, method, methods, num, sweep_section, welch_t

PROFILES = ("expert", "novice", "noisy", "laggy")
CLASSES = ("obstacles", "bin", "objects", "table")
PHASES = ("approach", "descend", "close", "lift", "carry", "release", "done", "stopped")  # the operator's
PAPER_RATIO = 1.8  # direct / modulation completion time, Fig. 4 (bench/paper.toml)
# What shows that a mode's own mechanism acted in a run (mean over its trials): the signal its
# arbiter declares (activity.acted_cycles_fraction, `sabench config --modes`), or the whole arm's
# clearance cost at or past a bound (the task's, on by default in modulation); direct control has
# none (activity.has_mechanism 0).
ACTS = ("activity.acted_cycles_fraction.mean", "activity.clearance_acting_cycles_fraction.mean")


def welch(a, b):
    """Welch's t of the completion times of two runs (their mean, std and n over the trials); nan
    with fewer than 2 trials in either (report_common.welch_t: no verdict then)."""
    t = welch_t(*(tuple(num(r, "completion_time_s." + k) for k in ("mean", "std", "n")) for r in (a, b)))
    return math.nan if t is NOT_TESTABLE else t


def activity(r, mode=None):
    """The share of cycles the run's mechanism acted in (the largest of its signs), None without one
    (direct control), nan where the results do not say."""
    has = num(r, "activity.has_mechanism.mean")
    if math.isnan(has):
        return math.nan
    return None if has == 0 else max(num(r, k) for k in ACTS)


def verdict(t, ratio, acted):
    if acted is not None and math.isnan(acted):
        return "not testable (its activity is not in the results)"
    if acted is not None and not acted > 0:
        return "not testable (its mechanism never acted)"
    if math.isnan(t):
        return "not testable (fewer than 2 trials a group)"
    if t > 2:
        return "faster than direct" + (f", the paper's {PAPER_RATIO}x reached" if ratio >= PAPER_RATIO else "")
    if t < -2:
        return "slower than direct"
    return "no difference beyond the spread (|t| <= 2)"


def completes_nine_in_ten(r):
    """The acceptance of issues 21 and 22: at least 9 of every 10 trials of the run completed."""
    return num(r, "completed") >= 0.9 * num(r, "completion_time_s.n")


def contacts(r):
    """Obstacle and table contacts a trial (the baselines' acceptance, issue 22)."""
    return num(r, "collisions_obstacles.mean") + num(r, "collisions_table.mean")


def onsets_where(r):
    """Where a run's obstacle and table contacts were, over its trials: "table in close 16, ..."
    (collisions_<class>_<phase>), None where the results do not say."""
    n = num(r, "completion_time_s.n")
    parts = []
    for c in ("obstacles", "table"):
        for ph in PHASES:
            v = num(r, f"collisions_{c}_{ph}.mean") * n
            if math.isnan(v):
                return None
            if round(v) > 0:
                parts.append(f"{c} in {ph} {round(v)}")
    return ", ".join(parts) or "none"


def onsets_total(r, key):
    """Over the run's trials, the obstacle and table contacts counted by collisions_<class>_<key>."""
    n = num(r, "completion_time_s.n")
    return round(n * sum(num(r, f"collisions_{c}_{key}.mean") for c in ("obstacles", "table")))


def losses(rep, by, modes, where):
    """Issue 22: for each profile and method with more obstacle and table contacts a trial than
    direct control, or fewer trials completed, by how much and where, from the runs' cycles."""
    rows = []
    for p in PROFILES:
        d = by.get(("direct", p))
        if d is None:
            continue
        for m in modes:
            r = by.get((m, p))
            if m == "direct" or r is None:
                continue
            more = contacts(r) - contacts(d)
            fewer = num(d, "completed") - num(r, "completed")
            if not (more > 1e-9 or fewer > 0):
                continue
            w, wd = onsets_where(r), onsets_where(d)
            total = round(num(r, "completion_time_s.n") * contacts(r))
            rows.append(
                f"| {p} | {m} | {int(num(r, 'completed'))}/{int(num(r, 'completion_time_s.n'))} "
                f"({int(num(d, 'completed'))}/{int(num(d, 'completion_time_s.n'))}) | "
                f"{fmt(contacts(r))} ({fmt(contacts(d))}) | {fmt(more) if more > 1e-9 else '-'} | "
                f"{w or 'not in these results'} | {wd or 'not in these results'} | "
                + (f"{onsets_total(r, 'goal_wrong')} / {onsets_total(r, 'assisted')} of {total}" if w else "-")
                + f" | {fmt(num(r, 'reliance_final.mean'), digits=2)} | "
                f"{fmt(1e3 * num(r, 'margin_kept_m.mean'))} ({fmt(1e3 * num(d, 'margin_kept_m.mean'))}) | "
                f"{fmt(100 * num(r, 'step_lengthened_cycles_fraction.mean'))} |")
    if not rows:
        return
    rep.add(f"Where a method has more obstacle and table contacts a trial than direct control, or completes fewer "
            f"trials{where}, from its runs' cycles (docs/baselines.md \"Where a method loses to direct control\"): "
            "the contact onsets over the run's trials by class and the operator's phase, the method's and direct "
            "control's; of the method's, how many came while the operator went for an object the top predicted goal "
            "was not, and how many in a cycle whose position command the method's assistance changed (g_A non-zero); "
            "the operator's reliance on the assistance at the end of a trial (mean; it keeps (1 - rho) of its own "
            "margin where the probe saw the assistance keep one, m_A > 0, all of it otherwise, docs/grasping.md) and the margin it kept near solids in "
            "transport (median whole-arm clearance, mm), the method's and direct control's; and in what share of the "
            "operator's moving cycles the method's assistance made the position step over 10 % longer than the "
            "operator's own (%): the robot then moves faster than the operator commands, and an operator bounded by "
            "its reaction closes late.", "",
            "| profile | method | completed (direct) | obstacle + table contacts a trial (direct) | more by | where: method "
            "| where: direct | top goal wrong / assistance acting | rho at the end | margin kept (direct) "
            "| step lengthened |",
            "|---|---|---|---|---|---|---|---|---|---|---|", *rows, "")


def operator_alone(rep, direct, where):
    """The model of a person checked on its own first (issue 21 item 2), in direct control, before any
    mode is compared: with every profile at least 9 of 10 trials complete, at most 0.5 obstacle
    contacts a trial, and no phase of a trial longer than 3 times its median over the trials."""
    if not direct:
        return
    rep.add(f"The simulated operator on its own{where}, in direct control (the properties it must have before "
            "any mode is compared): trials completed, obstacle contacts a trial, and the longest time a trial "
            "spent in a phase over that phase's median over the trials (a stall: over 3).", "",
            "| profile | completed | obstacle contacts a trial | longest phase / its median |", "|---|---|---|---|")
    for p, r in direct:
        rep.add(f"| {p} | {int(num(r, 'completed'))}/{int(num(r, 'completion_time_s.n'))} | "
                f"{fmt(num(r, 'collisions_obstacles.mean'), digits=3)} | "
                f"{fmt(num(r, 'phase_stall.ratio'))} ({r.get('phase_stall.phase') or '-'}) |")
    rep.add("")
    for what, ok in (
            ("completes at least 9 of 10 trials", completes_nine_in_ten),
            ("makes at most 0.5 obstacle contacts a trial", lambda r: num(r, "collisions_obstacles.mean") <= 0.5),
            ("never stalls (no phase of a trial over 3 times its median)", lambda r: num(r, "phase_stall.ratio") <= 3)):
        bad = [p for p, r in direct if not ok(r)]
        rep.verdicts.append((f"The simulated operator {what} in direct control with every profile{where}"
                             + (f" (not: {', '.join(bad)})" if bad else ""), not bad))


def profiles(rep, figdir, sweep="grasp_profiles", heading="### Fig. 4 across operators", where="", png="grasp_profiles.png"):
    """Fig. 4 across operators from one sweep (bench/grasp_profiles.toml; bench/grasp_rotated.toml: the
    rotated scene with the yaw stick, `where` naming it in the verdicts and the figure)."""
    _, rs = sweep_section(rep, sweep, heading)
    if not rs:
        return
    by = {(method(r), r["operator.profile"]): r for r in rs}
    # The methods in the sweep's order (blending's arbitration variants beside each other in
    # bench/grasp_profiles.toml), each with its mode: the paper's claims are the modes'.
    modes = methods(rs)
    mode_of = {method(r): r["mode"] for r in rs}
    operator_alone(rep, [(p, by[("direct", p)]) for p in PROFILES if ("direct", p) in by], where)
    rep.add("The clearing task (3 objects a trial) in every mode with every simulated operator "
            "(docs/grasping.md \"Operator profiles\"). Completion time in s of simulated time (a trial that does not "
            "finish counts with the time limit), mean ± std over the run's trials; Welch t of direct minus "
            "the mode (t > 2: faster beyond the spread); collisions per trial per class (contact onsets; "
            "fingertips on the table at the target while closing are not collisions, shown apart); the "
            "smallest whole-arm clearance of a trial (negative: penetration), mean over trials; m_A and R_c "
            "as the assistance probe measured them for the mode; rho: the operator's reliance at the end of a "
            "trial (mean); acted: the share of cycles its mechanism acted in (blending: alpha > 0 where it changed the "
            "position command; hindsight: its assistance non-zero, mean size in mm); top goal right: the share of cycles, "
            "while the operator goes for an object, whose predicted goal is its true target, for the closest rule / the "
            "MaxEnt predictor, and the cycles the MaxEnt prediction takes to follow a turn to a new object.", "",
            "| profile | mode | completion (s) | completed | direct / mode | Welch t | collisions obst / bin / obj / table "
            "| fingers at target | min clearance (mm) | m_A (mm) | R_c (mm) | rho at the end | acted | top goal right closest / maxent "
            "| maxent follows a turn (cycles) | verdict |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p in PROFILES:
        d = by.get(("direct", p))
        for m in modes:
            r = by.get((m, p))
            if r is None:
                continue
            n = int(num(r, "completion_time_s.n"))
            ratio = t = math.nan
            text = "reference"
            acted = activity(r, m)
            if m != "direct" and d is not None:
                ratio = num(d, "completion_time_s.mean") / num(r, "completion_time_s.mean")
                t = welch(d, r)
                text = verdict(t, ratio, acted)
                if mode_of[m] == "modulation" and (acted or 0) > 0 and not math.isnan(t):
                    rep.verdicts.append((f"Input modulation completes the task faster than direct control "
                                         f"with the {p} operator{where} (Welch t > 2)", t > 2))
            size = f" ({fmt(num(r, 'activity.gA_norm_mean_when_nonzero_mm.mean'))} mm)" if mode_of[m] == "hindsight" else ""
            coll = " / ".join(fmt(num(r, f"collisions_{c}.mean"), digits=3) for c in CLASSES)
            rep.add(f"| {p} | {m} | {fmt(num(r, 'completion_time_s.mean'), num(r, 'completion_time_s.std'))} | "
                    f"{int(num(r, 'completed'))}/{n} | {fmt(ratio)} | {fmt(t)} | {coll} | "
                    f"{fmt(num(r, 'target_table_onsets.mean'), digits=2)} | "
                    f"{fmt(1e3 * num(r, 'min_clearance_m.mean'))} | {fmt(1e3 * num(r, 'assistance.margin_m'))} | "
                    f"{fmt(1e3 * num(r, 'assistance.capture_m'))} | {fmt(num(r, 'reliance_final.mean'), digits=2)} | "
                    f"{'-' if acted is None or math.isnan(acted) else f'{100 * acted:.1f} %'}"
                    f"{size} | "
                    f"{fmt(100 * num(r, 'activity.prediction_closest_correct_cycles_fraction.mean'))} / "
                    f"{fmt(100 * num(r, 'activity.prediction_maxent_correct_cycles_fraction.mean'))} % | "
                    f"{fmt(num(r, 'activity.prediction_maxent_follow_cycles_mean.mean'))} | {text} |")
    rep.add("")
    # The baselines' acceptance (issue 22): at least 9 of 10 trials with every operator, and no more
    # obstacle and table contacts a trial than direct control.
    for m in ("blending (margin)", "hindsight"):
        pairs = [(p, by[(m, p)], by[("direct", p)]) for p in PROFILES if (m, p) in by and ("direct", p) in by]
        if not pairs:
            continue
        short = [f"{p}: {int(num(r, 'completed'))}/{int(num(r, 'completion_time_s.n'))} trials, obstacle + table "
                 f"contacts {fmt(contacts(r))} a trial against direct's {fmt(contacts(d))}"
                 for p, r, d in pairs if not completes_nine_in_ten(r) or contacts(r) > contacts(d)]
        rep.verdicts.append((f"{m} completes at least 9 of 10 trials with every operator{where}, with no more obstacle "
                             "and table contacts a trial than direct control", not short))
        if short:
            rep.add(f"{m} falls short of the baselines' acceptance with: " + "; ".join(short) + ".", "")
    losses(rep, by, modes, where)
    # Which mechanism would have to act for the paper's speed-up, from what was measured.
    paper = next((m for m in modes if mode_of[m] == "modulation"), None)  # the first modulation run: the paper's
    mod = [(p, by[(paper, p)], by[("direct", p)]) for p in PROFILES if (paper, p) in by and ("direct", p) in by]
    if mod and not any(welch(d, r) > 2 for _, r, d in mod):
        ma = max(num(r, "assistance.margin_m") for _, r, _ in mod)
        rc = max(num(r, "assistance.capture_m") for _, r, _ in mod)
        rho = max(num(r, "reliance_final.mean") for _, r, _ in mod)
        obst = [(num(d, "collisions_obstacles.mean"), num(r, "collisions_obstacles.mean")) for _, r, d in mod]
        rep.add(f"Input modulation is faster than direct control beyond the spread with none of the operators. Its "
                f"mechanisms act (g_A and the clearance cost in {fmt(100 * min(activity(r, 'modulation') for _, r, _ in mod))}"
                f"-{fmt(100 * max(activity(r, 'modulation') for _, r, _ in mod))} % of cycles) and keep the arm "
                f"clear (obstacle collisions per trial {', '.join(f'{fmt(a, digits=2)} -> {fmt(b, digits=2)}' for a, b in obst)} for "
                f"{', '.join(p for p, _, _ in mod)}), but what they give the operator to go faster is small: the "
                f"margin the probe measured, m_A = {fmt(1e3 * ma)} mm, lowers the margin the operator keeps by "
                f"rho m_A with rho at most {fmt(rho)} at the end of a trial, and the capture radius is "
                f"R_c = {fmt(1e3 * rc)} mm (nothing pulls the tool onto the object, so Fitts' W does not widen). "
                "The missing mechanism for a speed-up is one that shortens the operator's own work (travel at the "
                "stick's speed, the fine alignment, the waits), not one that only keeps the arm clear.", "")

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    x = np.arange(len(PROFILES))
    w = 0.8 / len(modes)
    for i, m in enumerate(modes):
        s = series(i)
        pick = [by.get((m, p)) for p in PROFILES]
        if not any(pick):  # a sweep without this mode
            continue
        val = lambda key: [num(r, key) if r else math.nan for r in pick]  # noqa: E731
        off = x - 0.4 + (i + 0.5) * w
        axes[0].bar(off, val("completion_time_s.mean"), w, yerr=val("completion_time_s.std"), capsize=3,
                    color=s["color"], label=m)
        mean, std = val("collisions.mean"), val("collisions.std")
        axes[1].bar(off, mean, w, yerr=[np.minimum(std, mean), std], capsize=3, color=s["color"], label=m)
        axes[2].plot(off, [1e3 * v for v in val("min_clearance_m.mean")], linestyle="none", marker=s["marker"],
                     color=s["color"], label=m)
    for ax, label in zip(axes, ("completion time (s of simulated time)", "collisions per trial (all classes)",
                                "smallest whole-arm clearance (mm)")):
        ax.set_xticks(x, PROFILES)
        ax.set_xlabel("operator profile")
        ax.set_ylabel(label)
        ax.grid(False, axis="x")
    axes[1].set_yscale("symlog", linthresh=1)  # 0-2 for the clearance modes, up to 100 elsewhere
    axes[2].axhline(0, color="black", linewidth=0.8)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(modes), fontsize=9)  # seven methods: below the axes
    fig.suptitle(f"Fig. 4 across operators{where}: mean ± std over the trials of each mode and profile", x=0.3)
    fig.tight_layout(rect=(0, 0.07, 1, 0.93))
    save(fig, os.path.join(figdir, png))
    plt.close(fig)
    rep.add(f"![Fig. 4 across operators{where}](figures/{png})", "")


def axes(rs):
    """The parameters a sweep varies one at a time: its case keys (the columns of runs.csv between
    status and seed, in the sweep file's order) other than the mode and the profile."""
    cols = list(rs[0])
    keys = cols[cols.index("status") + 1:cols.index("seed")]
    return tuple(k for k in keys if k not in ("mode", "operator.profile"))


def sensitivity(rep, figdir):
    """The verdict's sensitivity (bench/grasp_sensitivity.toml): the expert, then each assumed
    parameter the sweep varies at a low and a high value with the others at the expert's, both modes."""
    _, rs = sweep_section(rep, "grasp_sensitivity", "### Where the verdict flips: the operator model's assumed parameters")
    if not rs:
        return
    params = axes(rs)
    cells = {}  # (axis or None, value) -> {mode: run}
    for r in rs:
        set_ = [(a, r[a]) for a in params if r.get(a) not in (None, "")]
        cells.setdefault(set_[0] if set_ else (None, ""), {})[r["mode"]] = r

    def cell(key):
        c = cells.get(key, {})
        if "direct" not in c or "modulation" not in c:
            return None
        d, m = c["direct"], c["modulation"]
        ratio = num(d, "completion_time_s.mean") / num(m, "completion_time_s.mean")
        t = welch(d, m)
        return ratio, t, verdict(t, ratio, activity(m, "modulation")), d, m

    base = cell((None, ""))
    rows = []  # (axis, value, cell)
    for a in params:
        for v in sorted({k[1] for k in cells if k[0] == a}, key=float):
            rows.append((a, v, cell((a, v))))
    rep.add("Input modulation against direct control with the expert operator, each assumed parameter at a low "
            "and a high value with the others at the expert's (completion time, mean ± std over the cell's "
            "trials; Welch t; the verdict as in Fig. 4 across operators).", "")
    rep.add("| parameter | value | direct (s) | modulation (s) | direct / modulation | Welch t | verdict |",
            "|---|---|---|---|---|---|---|")
    for a, v, c in [("the expert", "", base)] + rows:
        if c is None:
            continue
        ratio, t, text, d, m = c
        rep.add(f"| {a} | {f'{float(v):.3g}' if v != '' else ''} | {fmt(num(d, 'completion_time_s.mean'), num(d, 'completion_time_s.std'))} | "
                f"{fmt(num(m, 'completion_time_s.mean'), num(m, 'completion_time_s.std'))} | {fmt(ratio)} | "
                f"{fmt(t)} | {text} |")
    rep.add("")
    if base is not None:
        flips = [f"{a} = {float(v):.3g} ({c[2]})" for a, v, c in rows if c is not None and c[2] != base[2]]
        rep.add(f"With the expert as it is the verdict is: {base[2]}. "
                + (f"It flips at {'; '.join(flips)}." if flips else "No single parameter's low or high value flips it."), "")
    ok = [c for _, _, c in rows if c is not None] + ([base] if base else [])
    reached = [c for c in ok if c[0] >= PAPER_RATIO and c[1] > 2]
    rep.verdicts.append((f"The paper's {PAPER_RATIO}x speed-up is reached somewhere in the operator model's assumed "
                         "parameter space (one parameter at a time)", bool(reached)))

    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for i, a in enumerate(params):
        mine = [(v, c) for a_, v, c in rows if a_ == a and c is not None]
        for j, (v, c) in enumerate(mine):  # low below, high above the parameter's line
            y = i + (0.18 if j else -0.18)
            mark = "o" if abs(c[1]) <= 2 or math.isnan(c[1]) else ("^" if c[1] > 2 else "v")
            ax.plot(c[0], y, mark, color=f"C{j}", ms=7)
            ax.annotate(f"{float(v):.3g}", (c[0], y), textcoords="offset points", xytext=(7, -3), fontsize=8)
    if base is not None:
        ax.axvline(base[0], color="0.4", lw=1, ls="--", label=f"the expert ({fmt(base[0])})")
    ax.axvline(PAPER_RATIO, color="C3", lw=1, ls=":", label=f"the paper's {PAPER_RATIO}x")
    ax.set_yticks(range(len(params)), [a.split(".")[-1] for a in params])
    ax.set_xlabel("direct / modulation completion time (^ faster, v slower, o no difference beyond the spread)")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("Sensitivity of the Fig. 4 verdict, one parameter at a time")
    fig.tight_layout()
    save(fig, os.path.join(figdir, "grasp_sensitivity.png"))
    plt.close(fig)
    rep.add("![Sensitivity of the speed-up](figures/grasp_sensitivity.png)", "")


def add(rep, figdir):
    rep.add("## Grasping across operators (issue 14)", "")
    profiles(rep, figdir)
    # Issue 21 item 4: the rotated scene, whose bars the home-yaw grasp cannot hold; the operator
    # commands the yaw too (operator.controls = "translation_yaw"), the same in every mode.
    profiles(rep, figdir, "grasp_rotated", "### Fig. 4 across operators on the rotated scene (yaw control)",
             " on the rotated scene", "grasp_rotated.png")
    sensitivity(rep, figdir)
