"""What scripts/make-figures and its section modules (figures_spray.py) share: reading a sweep's
runs.csv, number formatting, and the report with its claims. A claim holds, does not hold, or is not
testable here (its mechanism did not act, or the quantity is below what the timer can resolve)."""
import csv
import json
import math
import os
import statistics
import subprocess
import sys


def input_error(message):
    """A file of ROOT that is not what it should be: one line naming it, exit 2 (main's cleanup runs)."""
    print(f"scripts/make-figures: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def table(path):
    """The rows of a CSV table as dicts; a row with more or fewer cells than the header (a file cut
    off, read with empty cells before) is an input_error naming the file and the row."""
    with open(path, newline="") as f:
        lines = list(csv.reader(f))
    if not lines:
        input_error(f"{path}: empty: expected a header and a row per run (sabench sweep writes it)")
    header = lines[0]
    for i, cells in enumerate(lines[1:], 1):
        if len(cells) != len(header):
            input_error(f"{path}: row {i} has {len(cells)} of the header's {len(header)} cells: cut off or edited; "
                        "rerun the sweep (sabench sweep resumes it) or restore the file")
    return [dict(zip(header, cells)) for cells in lines[1:]]


def rows(sweep_dir):
    """The finished runs of a sweep: runs.csv with its runs_timing.csv (the clock columns) joined."""
    path = os.path.join(sweep_dir, "runs.csv")
    if not os.path.exists(path):
        return None
    runs = [r for r in table(path) if r.get("status") in ("ok", "stopped")]
    tpath = os.path.join(sweep_dir, "runs_timing.csv")
    if os.path.exists(tpath):
        timing = {t["run"]: t for t in table(tpath)}
        for r in runs:
            r.update({k: v for k, v in timing.get(r["run"], {}).items() if k != "run"})
    return runs


def method(r):
    """The run's method as the binary recorded it (metrics.json "method", a column of runs.csv): its
    mode and the resolved values of the keys its arbiter declares as its variant (`sabench config
    --modes`), e.g. "blending (margin)". Results older than that column are refused: rerun the sweep."""
    try:
        return r["method"]
    except KeyError:
        raise SystemExit(f"run {r.get('run', '?')}: runs.csv has no method column (results of a sabench older than "
                         "the recorded method); rerun the sweep") from None


def methods(rs):
    """The methods of runs rs in the order the sweep first ran them (its file's order)."""
    return list(dict.fromkeys(method(r) for r in rs))


def sweep_section(rep, name, heading):
    """Starts a report section on the sweep results ROOT/name: (its directory, its rows), the rows
    None (and the section saying so) when there are none."""
    d = os.path.join(rep.root, name)
    rs = rows(d)
    rep.add(heading, "")
    if not rs:
        rep.add(f"No results in `{name}/` (run `sabench sweep bench/{name}.toml`).", "")
    return d, rs


def num(r, key):
    try:
        return float(r[key])
    except (KeyError, ValueError, TypeError):
        return math.nan


def mean_std(v):
    v = [x for x in v if not math.isnan(x)]
    if not v:
        return math.nan, math.nan, 0
    return statistics.fmean(v), (statistics.stdev(v) if len(v) > 1 else 0.0), len(v)


def sig(v, digits=3):
    """v to `digits` significant digits in plain decimals (11870, 0.0523, 65.0), with an exponent only
    outside 1e-4 .. 1e7: the report's one number format."""
    if v is None or (isinstance(v, float) and (math.isnan(v) or math.isinf(v))):
        return "-" if v is None or math.isnan(v) else f"{v}"
    if v == 0:
        return "0"
    k = math.floor(math.log10(abs(v)))
    if not -4 <= k < 7:
        return f"{v:.{digits - 1}e}"
    return f"{v:.{max(0, digits - 1 - k)}f}"


def fmt(m, s=None, n=None, digits=3):
    """The report's one format: a number to `digits` significant digits (sig); with a spread, mean ± std
    with the std to 2 significant digits and the mean to the same decimal place (65.00 ± 0.37)."""
    if m is None or (isinstance(m, float) and math.isnan(m)):
        return "-"
    if s is not None and s > 0 and math.isfinite(s) and math.isfinite(m) and -6 <= math.floor(math.log10(s)) < 7:
        dec = max(0, 1 - math.floor(math.log10(s)))
        out = f"{m:.{dec}f} ± {s:.{dec}f}"
    else:
        out = sig(m, digits) + ("" if s is None else f" ± {sig(s, 2)}")
    if n is not None:
        out += f" (n={n})"
    return out


NOT_TESTABLE = None  # a claim's flag when it cannot be tested here


def holds(flag):
    if flag is NOT_TESTABLE:
        return "**not testable here**"
    return "**holds**" if flag else "**does not hold**"


def context_line(sweep_dir):
    """Where the sweep's runs ran (each machine and build, as the runs recorded it)."""
    try:
        s = json.load(open(os.path.join(sweep_dir, "summary_timing.json")))
    except OSError:
        return ""
    lines = []
    for e in s.get("contexts", []):
        c = e["machine"]
        lines.append(f"{c.get('cpu', '?')}, {c.get('cores', '?')} cores, host {c.get('host', '?')}, "
                     f"{c.get('compiler', '?')}, MuJoCo {c.get('mujoco', '?')}, Ipopt {c.get('ipopt', '?')}, "
                     f"NLopt {c.get('nlopt', '?')}, sabench {c.get('sabench', '?')} "
                     f"git {str(c.get('git_revision', '?'))[:12]}{' (source tree with local changes)' if c.get('git_dirty') else ''}"
                     f" ({len(e['runs'])} runs)")
    return "; ".join(lines)


def contexts(sweep_dir):
    """The machine contexts the sweep's runs recorded (summary_timing.json), [] if none."""
    try:
        return [e["machine"] for e in json.load(open(os.path.join(sweep_dir, "summary_timing.json"))).get("contexts", [])]
    except (OSError, ValueError, KeyError):
        return []


def revision_line(root, repo):
    """Which revision and machine the results were made on, against the checkout's HEAD now: a
    reference committed at an older revision says so."""
    made = {}
    for name in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        for c in contexts(os.path.join(root, name)):
            key = (c.get("git_revision", "unknown"), bool(c.get("git_dirty")))
            made.setdefault(key, c)
    if not made:
        return ""
    try:
        head = subprocess.run(["git", "-C", repo, "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        head = "unknown"
    parts = []
    for (rev, dirty), c in made.items():
        text = (f"made at sabench {c.get('sabench', '?')} git {rev[:12]}{' with local changes' if dirty else ''} "
                f"on host {c.get('host', '?')}")
        if head == "unknown" or rev == "unknown":
            text += "; the checkout's HEAD is unknown" if head == "unknown" else ""
        elif head == rev:
            text += ", the checkout's HEAD when this report was written"
        else:
            n = subprocess.run(["git", "-C", repo, "rev-list", "--count", f"{rev}..{head}"], capture_output=True,
                               text=True, timeout=10).stdout.strip()
            text += (f"; the checkout's HEAD when this report was written was {head[:12]}"
                     + (f", {n} commit{'' if n == '1' else 's'} later" if n else " (not a descendant)"))
        parts.append(text)
    return "Results " + "; ".join(parts) + "."


def welch_t(a, b):
    """Welch's t of mean(a) - mean(b) from (mean, std, n) pairs; NOT_TESTABLE when a group has
    fewer than 2 values: without a spread there is nothing to compare the difference with."""
    (ma, sa, na), (mb, sb, nb) = a, b
    if na < 2 or nb < 2:
        return NOT_TESTABLE
    se = math.sqrt(sa * sa / na + sb * sb / nb)
    return (ma - mb) / se if se > 0 else (math.inf if ma > mb else 0.0)


def is_quick(root):
    """Whether ROOT holds --quick results (reproduce.json, or any sweep.json, says so)."""
    paths = [os.path.join(root, "reproduce.json")] + [os.path.join(root, d, "sweep.json") for d in
                                                      (os.listdir(root) if os.path.isdir(root) else [])]
    for path in paths:
        try:
            if json.load(open(path)).get("quick"):
                return True
        except (OSError, ValueError, AttributeError):
            pass
    return False


class Verdicts(list):
    """The report's (claim, flag) pairs; each remembers the section ("## " heading) it was made in and
    its detail (the numbers), for the findings at the top of the report."""

    def __init__(self, report):
        super().__init__()
        self.report = report
        self.where = []  # (section, detail) per verdict

    def append(self, item, detail=""):
        super().append(item)
        self.where.append((self.report.section, detail))


def anchor(heading):
    """GitHub's anchor of a Markdown heading: lower case, punctuation but '-' and '_' dropped,
    spaces as '-'."""
    text = heading.lstrip("#").strip().lower()
    return "".join(c for c in text if c.isalnum() or c in " -_").replace(" ", "-")


class Report:
    def __init__(self, root):
        self.root = root
        self.quick = is_quick(root)  # small sweeps: every verdict is indicative only
        self.lines = []
        self.section = ""  # the last "## " heading added
        self.verdicts = Verdicts(self)

    def add(self, *lines):
        for line in lines:
            if line.startswith("## "):
                self.section = line[3:].strip()
        self.lines.extend(lines)

    def claim(self, text, flag, detail):
        """flag: True (holds), False (does not hold) or NOT_TESTABLE; detail says why."""
        if self.quick and flag is not NOT_TESTABLE:
            detail += "; indicative only: --quick"
        self.verdicts.append((text, flag), detail)
        self.add(f"- {text}: {holds(flag)} ({detail}).")

    def contents(self):
        """The table of contents: a link to every "## " section."""
        return [f"- [{h[3:].strip()}](#{anchor(h)})" for h in self.lines if h.startswith("## ")]

    def findings(self):
        """A paragraph per section with claims, generated from its verdicts and their numbers: how many
        hold, then each claim that does not hold or cannot be tested here with its numbers, then those
        that hold."""
        by = {}
        for (text, flag), (section, detail) in zip(self.verdicts, self.verdicts.where):
            by.setdefault(section, []).append((text, flag, detail))
        out = []
        for section, vs in by.items():
            untestable = [v for v in vs if v[1] is NOT_TESTABLE]
            held = [v for v in vs if v[1] is not NOT_TESTABLE and v[1]]
            failed = [v for v in vs if v[1] is not NOT_TESTABLE and not v[1]]
            parts = [f"**[{section}](#{anchor('## ' + section)})**: {len(held)} of {len(vs)} claims hold"
                     + (f", {len(untestable)} not testable here" if untestable else "") + "."]
            for label, group in (("Does not hold", failed), ("Not testable here", untestable), ("Holds", held)):
                for text, _, detail in group:
                    parts.append(f"{label}: {text}" + (f" ({detail})" if detail else "") + ".")
            out += [" ".join(parts), ""]
        return out
