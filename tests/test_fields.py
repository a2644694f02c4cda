#!/usr/bin/python3
"""docs/fields.md is true to what a run writes (issue 24): a small spray job, grasp trial and spray
sweep are made, and every metrics.json field and CSV column they wrote must be listed on the page,
every name listed must be written, each CSV's columns come in the page's order, and no CSV has a
column twice. Also: every metrics.json carries schema_version, the sabench version and revision and
the effective config, and runs.csv leaves the run's identity out.

  test_fields.py SABENCH
"""
import csv
import itertools
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
PAGE = os.path.join(REPO, "docs", "fields.md")
NAME = "the field reference"  # in messages
EXPAND = {"<class>": ["obstacles", "bin", "objects", "table"], "<stat>": ["median", "mad", "p99", "mean", "max"],
          "<rule>": ["closest", "maxent"]}
failures = []


def fail(msg):
    failures.append(msg)


def expand(name):
    """`a.{b,c}_<stat>` -> every name it stands for."""
    for ph, values in EXPAND.items():
        if ph in name:
            return [n for v in values for n in expand(name.replace(ph, v, 1))]
    m = re.search(r"\{([^{}]*)\}", name)
    if m:
        return [n for v in m.group(1).split(",") for n in expand(name[:m.start()] + v + name[m.end():])]
    return [name]


def tables(text):
    """{section heading: [[names of a table's rows, in order], ...]} for the '## ' and '### ' sections."""
    out, section, current = {}, None, None
    for line in text.splitlines():
        if line.startswith("#"):
            section, current = line.lstrip("#").strip(), None
            out.setdefault(section, [])
            continue
        if not line.startswith("|") or section is None:
            current = None
            continue
        first = line.split("|")[1].strip()
        if first in ("field", "column") or set(first) <= set("-"):
            if current is None:
                current = []
                out[section].append(current)
            continue
        if current is None:
            continue
        for code in re.findall(r"`([^`]+)`", first):
            current.extend(expand(code))
    return out


def leaves(j, prefix=""):
    """Dotted names of a metrics.json's leaves (arrays and the config are leaves)."""
    out = []
    for k, v in j.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict) and name != "config":
            out += leaves(v, name + ".")
        else:
            out.append(name)
    return out


def header(path):
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                return next(csv.reader([line]))
    return []


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise SystemExit(f"test_fields: {' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()[:500]}")


def check_columns(what, got, want):
    dup = sorted({c for c in got if got.count(c) > 1})
    if dup:
        fail(f"{what}: columns given twice: {dup}")
    if got != want:
        missing = [c for c in got if c not in want]
        extra = [c for c in want if c not in got]
        fail(f"{what}: the columns differ from {NAME}: written, not listed {missing}; listed, not written "
             f"{extra}" + ("" if missing or extra else f"; the order differs: written {got}"))


def main(sabench):
    page = tables(open(PAGE).read())
    tmp = tempfile.mkdtemp(prefix="sabench-fields-")
    try:
        small = ["--set", "operator.points=60", "--set", "operator.rows=2", "--quiet"]
        run([sabench, "spray", "--mode", "constraint", *small, "--set", "record.thickness=true", "--out", f"{tmp}/spray"])
        run([sabench, "grasp", "--mode", "modulation", "--trials", "1", "--set", "task.objects=1",
             "--set", "render.enabled=false", "--quiet", "--out", f"{tmp}/grasp"])
        with open(f"{tmp}/tiny.toml", "w") as f:
            f.write('experiment = "spray"\nrepetitions = 1\n[base]\n"operator.points" = 60\n"operator.rows" = 2\n'
                    '"render.enabled" = false\n[grid]\nmode = ["direct"]\n')
        run([sabench, "sweep", f"{tmp}/tiny.toml", "--jobs", "1", "--quiet", "--out", f"{tmp}/sweep"])

        # The CSVs, in the page's order.
        per_cycle = page["cycles.csv (spray) and trial_<n>.csv (grasp): one row per cycle"]
        common, spray_own, grasp_own = per_cycle
        clocks = ["setup_wall_s", "solve_wall_s", "setup_cpu_s", "solve_cpu_s"]
        if common[-4:] != clocks:
            fail(f"{NAME}: the per-cycle table should end with the clocks {clocks}")
        check_columns("cycles.csv", header(f"{tmp}/spray/cycles.csv"), common[:-4] + spray_own + clocks)
        check_columns("trial_1.csv", header(f"{tmp}/grasp/trial_1.csv"), common[:-4] + grasp_own + clocks)
        check_columns("timing.csv", header(f"{tmp}/spray/timing.csv"),
                      page["timing.csv (spray): every repetition's spraying cycles"][0])
        check_columns("commands_1.csv", header(f"{tmp}/grasp/commands_1.csv"),
                      page["commands_<n>.csv (grasp): the operator's commands of trial n"][0])
        with open(f"{tmp}/grasp/commands_1.csv") as f:
            head = [line for line in itertools.islice(f, 4)]
        for tag in ("# sabench given: ", "# sabench config: "):
            line = next((h for h in head if h.startswith(tag)), None)
            if line is None or not isinstance(json.loads(line[len(tag):]), dict):
                fail(f"commands_1.csv: no '{tag.strip()}' line with a JSON object above the header")
        tag = "# sabench scene digest: "
        line = next((h for h in head if h.startswith(tag)), "")
        if not re.fullmatch(r"[0-9a-f]{16}", line[len(tag):].strip()):
            fail(f"commands_1.csv: no '{tag.strip()}' line with 16 hex digits above the header")

        # thickness.csv: the geometry lines, nv rows of nu cells, and its thickness adds up to the
        # volume on the grid the run reports (sum h A).
        with open(f"{tmp}/spray/thickness.csv") as f:
            lines = f.read().splitlines()
        geo = {k: float(v) for line in lines if line.startswith(("# grid ", "# target "))
               for k, v in (w.split("=") for w in line.split()[2:])}
        cells = [line.split(",") for line in lines if not line.startswith("#")]
        if sorted(geo) != sorted(["nu", "nv", "u0", "v0", "du", "dv", "u_min", "u_max", "v_min", "v_max"]):
            fail(f"thickness.csv: the '# grid' and '# target' lines give {sorted(geo)}")
        elif len(cells) != geo["nv"] or any(len(c) != geo["nu"] for c in cells):
            fail(f"thickness.csv: {len(cells)} rows, expected nv = {geo['nv']} rows of nu = {geo['nu']} cells")
        else:
            vol = sum(float(x) for c in cells for x in c) * 1e-3 * geo["du"] * geo["dv"]
            want = json.load(open(f"{tmp}/spray/metrics.json"))["coverage"]["volume_on_grid_m3"]
            if not abs(vol - want) <= 1e-3 * want:
                fail(f"thickness.csv: sum h A = {vol} m^3, metrics.json coverage.volume_on_grid_m3 = {want}")

        # metrics.json: every field listed, every listed one written (a listed object: its fields).
        listed = {n for sec in ("Both experiments", "spray", "grasp") for t in page[sec] for n in t}
        written = set()
        for exp in ("spray", "grasp"):
            m = json.load(open(f"{tmp}/{exp}/metrics.json"))
            if m.get("schema_version") != 1 or not isinstance(m.get("config"), dict) or not m["config"]:
                fail(f"{exp} metrics.json: expected schema_version 1 and the effective config")
            ident = m.get("sabench", {})
            version = subprocess.run([sabench, "--version"], capture_output=True, text=True).stdout.split("\n")
            if f"sabench {ident.get('version')}" != version[0] or f"git revision {ident.get('git_revision')}" not in version[1]:
                fail(f"{exp} metrics.json: sabench {ident} is not what sabench --version says: {version[:2]}")
            names = leaves(m)
            if exp == "grasp":  # F.mean/.std/.n over the trials, and each trial's own fields
                names = [re.sub(r"\.(mean|std|n)$", "", n) for n in names] + leaves(m["per_trial"][0])
            written |= set(names)
        for n in sorted(written - listed):
            fail(f"metrics.json field '{n}' is written but not in {NAME}")
        for n in sorted(listed):
            if n not in written and not any(w.startswith(n + ".") for w in written):
                fail(f"{NAME} lists metrics.json field '{n}', which no run wrote")

        # runs.csv: the run's identity left out; the rest of the scalar metrics in.
        cols = header(f"{tmp}/sweep/runs.csv")
        timing = header(f"{tmp}/sweep/runs_timing.csv")
        for c in cols:
            if c.startswith(("sabench.", "inputs.")) or c in ("schema_version", "config"):
                fail(f"runs.csv has the column '{c}': the run's identity, inputs and config are no metrics")
        if cols[:2] != ["run", "status"] or cols[-1] != "error" or "seed" not in cols:
            fail(f"runs.csv: expected run, status, ..., seed, ..., error: {cols}")
        if timing[0] != "run" or timing[-4:] != page["runs.csv and runs_timing.csv (a sweep)"][0][-4:]:
            fail(f"runs_timing.csv: expected run, the clocks, wall_s, host, date, load_avg_1min: {timing}")
        check_columns("runs.csv", cols, list(dict.fromkeys(cols)))
        run_metrics = json.load(open(f"{tmp}/sweep/runs/0000/metrics.json"))
        scalars = [n for n in leaves(run_metrics) if n.split(".")[0] not in ("config", "sabench", "inputs", "schema_version", "seed")
                   and not isinstance(run_metrics.get(n.split(".")[0]), list)]
        for n in scalars:
            if n not in cols and n not in timing and n != "mode":
                fail(f"runs.csv: metrics.json field '{n}' is in neither runs.csv nor runs_timing.csv")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    # The checker itself finds an unlisted field and a column listed out of order.
    broken = tables(open(PAGE).read().replace("| `off_wall_cycles` |", "| `off_wall_cycles_x` |"))
    assert "off_wall_cycles" not in {n for t in broken["spray"] for n in t}
    assert sorted(expand("a.{b,c}_<rule>")) == ["a.b_closest", "a.b_maxent", "a.c_closest", "a.c_maxent"]
    before = len(failures)
    check_columns("self-test", ["a", "b", "a"], ["b", "a"])
    assert len(failures) == before + 2
    del failures[before:]

    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        print(f"test_fields: {len(failures)} problems")
        return 1
    print(f"test_fields: {NAME} matches every field and column written")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
