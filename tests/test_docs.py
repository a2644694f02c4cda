#!/usr/bin/python3
"""The docs are true to the binary (issue 20): every config key, option, output file, repository
path and cross-reference named in README.md and docs/*.md exists.

  test_docs.py SABENCH      check the checkout's README.md and docs/, then check that the checker
                            finds a deliberate error of each kind in a temporary copy

What is checked, in the text outside code blocks unless said otherwise:
- config keys (a backticked dotted name whose first part is a config group, optionally `= value`):
  a key of `sabench config --format json` (either experiment), a group of keys (`run.*`, `task.rho`),
  `ipopt.<option>`, or a metrics.json field of a small spray or grasp run. An old name (the
  listing's `renamed`) only where its paragraph or table says it is refused or renamed, and an
  "`old` -> `new`" there must be the listing's new name. A `key=value` is run through
  `sabench spray|grasp --check --set key=value` (one of the two must accept it).
- options: in code blocks and backticked commands, every --option of a sabench subcommand or a
  script against that command's --help; a lone backticked --option against the help of a command its
  paragraph names (any sabench subcommand or script when it names none); a few options of other
  programs (sbatch, ctest, cmake, ...) only where that program is named.
- repository paths (a backticked path under src/ tests/ bench/ scripts/ scenes/ results/ cmake/
  docs/ .ci/, or under a folder of src/; NAME, ID, X as placeholders; a bare *.hpp/.cpp/.xml/.toml/.py
  name somewhere in the tree): exist.
- output files (a backticked *.csv/.json/.png/.mp4/.md/.log name that is no repository path): written
  by a small spray run, grasp run or sweep made here, present in the committed reference results/,
  or one of a few names written by a script (each checked to be named in that script).
- links: the file exists and its #anchor is a heading there (GitHub's anchors).
- quoted headings: README "X", docs/PAGE.md "X", REPORT.md "X" name a heading of that page (REPORT.md:
  results/REPORT.md). The same for the pointers into the docs in src/, scripts/, bench/, tests/ and in
  `sabench config`'s listing; a pointer to the README or a page without a quoted heading is an error.
"""
import copy
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
REPO_DIRS = {"src", "tests", "bench", "scripts", "scenes", "results", "cmake", "docs", ".ci"}
SRC_DIRS = {d for d in os.listdir(os.path.join(REPO, "src")) if os.path.isdir(os.path.join(REPO, "src", d))}
OUTPUT_EXT = ("csv", "json", "png", "mp4", "md", "log")
SOURCE_EXT = ("hpp", "cpp", "xml", "toml", "py", "sh", "txt", "cmake", "h", "sbatch")
FILE_EXT = OUTPUT_EXT + SOURCE_EXT
PLACEHOLDER = re.compile(r"<[^>]+>|(?<![A-Za-z])(?:NAME|ID|X|N|I|MODE|PID|DIR|OUT|ROOT|FILE|F)(?![A-Za-z])|\*|\?")
# A paragraph that lists bad input: a value refused there is what the text says.
BAD_INPUT = re.compile(r"bad input|bad value|error|refused|invalid|exit 2|out of range", re.I)
# Options of other programs, allowed where their program is named in the same paragraph or line.
EXTERNAL = {"--array": "sbatch", "--cpus-per-task": "sbatch", "--joblog": "parallel", "--output-on-failure": "ctest",
            "--enable": "cppcheck", "--prefix": "cmake", "--install": "cmake", "--dry-run": "clang-format",
            "--Werror": "clang-format", "--benchmark_min_time": "microbench", "--benchmark_out": "microbench",
            "--benchmark_out_format": "microbench", "--benchmark_filter": "microbench"}
# Output names written by scripts rather than by the runs made here: (name as the docs write it, the
# script that writes it, the text that names it there).
SCRIPT_OUTPUTS = [("comparison.md", "scripts/run", "comparison.md"), ("spray-MODE.mp4", "scripts/run", "spray-$mode.mp4"),
                  ("grasp-MODE.mp4", "scripts/run", "grasp-$mode.mp4"), ("REPORT.md", "scripts/make-figures", "REPORT.md"),
                  ("figure_data.json", "scripts/figures_spray.py", '"figure_data.json"'),
                  ("grasp_rotated.png", "scripts/figures_grasp.py", '"grasp_rotated.png"'),
                  (".DIR.partial-PID", "src/util/output_dir.cpp", ".partial-"),
                  (".DIR.old-PID", "src/util/output_dir.cpp", ".old-")]
REFUSED = re.compile(r"refused|renamed|old name|earlier version", re.I)
# A paragraph that says the names it shows are no keys.
UNKNOWN = re.compile(r"unknown keys?\b|never keys", re.I)


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


# ---------------------------------------------------------------------------------------------
# What the binary and the scripts say.


class Truth:
    def __init__(self, sabench):
        self.sabench = sabench
        self.build = os.path.dirname(os.path.abspath(sabench))
        self.keys, self.options_keys, self.renamed, self.keys_of = set(), set(), {}, {}
        for exp in ("spray", "grasp"):
            j = json.loads(run([sabench, "config", exp, "--format", "json"], check=True).stdout)
            self.keys_of[exp] = {k["key"] for k in j["keys"]}
            for k in j["keys"]:
                self.keys.add(k["key"])
                if k["type"] == "options":
                    self.options_keys.add(k["key"])
            self.renamed.update(j["renamed"])
        self.groups = {k.split(".")[0] for k in self.keys | set(self.renamed)}
        self.listing = run([sabench, "config"], check=True).stdout
        self.subcommands = ["spray", "grasp", "render", "config", "sweep", "merge", "reproduce", "compare"]
        self.help = {("sabench", None): self.options_of([sabench, "--help"])}
        for s in self.subcommands:
            self.help[("sabench", s)] = self.options_of([sabench, s, "--help"])
        for prog in ("sabench-microbench", "sabench-ratios"):
            path = os.path.join(self.build, prog)
            if os.path.exists(path):
                self.help[(prog, None)] = self.options_of([path, "--help"])
        for path in sorted(glob.glob(os.path.join(REPO, "scripts", "*")) + glob.glob(os.path.join(REPO, "scripts", "cluster", "*"))):
            if os.path.isfile(path) and os.access(path, os.X_OK):
                self.help[(os.path.relpath(path, REPO), None)] = self.options_of([path, "--help"])
        self.outputs, self.metrics, self.value_checked = set(), set(), {}
        self.make_runs()
        for base, _, files in os.walk(os.path.join(REPO, "results")):
            self.outputs.update(files)
        for name, script, text in SCRIPT_OUTPUTS:
            with open(os.path.join(REPO, script)) as f:
                if text in f.read():
                    self.outputs.add(name)

    @staticmethod
    def options_of(cmd):
        p = run(cmd, stdin=subprocess.DEVNULL, timeout=60)
        text = p.stdout + p.stderr
        if p.returncode != 0 and "usage" not in text.lower():
            raise SystemExit(f"test_docs: {' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()[:300]}")
        # A program without --help (sabench-ratios) prints its usage on a bad argument: that usage.
        return set(re.findall(r"(?<![\w-])(--[A-Za-z][\w-]*)", text)) | ({"--help"} if p.returncode == 0 else set())

    def make_runs(self):
        """A small spray job, grasp trial and sweep: the files they write and their metrics' fields."""
        tmp = tempfile.mkdtemp(prefix="sabench-docs-")
        try:
            small = ["--set", "operator.points=60", "--set", "operator.rows=2", "--quiet"]
            jobs = [[self.sabench, "spray", "--mode", "constraint", *small, "--set", "record.thickness=true", "--out", f"{tmp}/spray"],
                    [self.sabench, "grasp", "--mode", "modulation", "--trials", "1", "--set", "task.objects=1",
                     "--set", "render.width=160", "--set", "render.height=120", "--quiet", "--out", f"{tmp}/grasp"]]
            with open(f"{tmp}/tiny.toml", "w") as f:
                f.write('experiment = "spray"\nrepetitions = 1\n[base]\n"operator.points" = 60\n"operator.rows" = 2\n'
                        '"render.enabled" = false\n[grid]\nmode = ["direct"]\n')
            jobs.append([self.sabench, "sweep", f"{tmp}/tiny.toml", "--jobs", "1", "--quiet", "--out", f"{tmp}/sweep"])
            for cmd in jobs:
                p = run(cmd, timeout=600)
                if p.returncode != 0:
                    raise SystemExit(f"test_docs: {' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()[:500]}")
            for base, dirs, files in os.walk(tmp):
                self.outputs.update(files)
                self.outputs.update(d + "/" for d in dirs)
            for exp in ("spray", "grasp"):
                with open(f"{tmp}/{exp}/metrics.json") as f:
                    self.metrics |= set(flatten(json.load(f)))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def check_values(self, pairs):
        """{(key, value): '' if spray or grasp --check accepts --set key=value, else the refusal}. Batched:
        one --check per experiment with a value of each of its keys; a refusal names its key, which
        is taken out and the rest checked again (a process start is the slow part)."""
        result = {}
        for exp in ("spray", "grasp"):
            mine = [kv for kv in pairs if kv not in result or result[kv]]
            mine = [kv for kv in mine if kv[0] in self.keys_of[exp] or kv[0].split(".")[0] in self.options_keys]
            while mine:
                batch, seen = [], set()
                for kv in mine:
                    if kv[0] not in seen:
                        seen.add(kv[0])
                        batch.append(kv)
                args = [a for k, v in batch for a in ("--set", f"{k}={v}")]
                p = run([self.sabench, exp, "--check", *args], timeout=120)
                err = p.stderr.strip()
                if p.returncode == 0:
                    bad = None
                else:
                    bad = next((kv for kv in batch if f"'{kv[0]}'" in err or f"--set {kv[0]}=" in err), None)
                    if bad is None:
                        # Refused for something outside the config (no joystick device here): find the
                        # pair alone; its key and value were taken, so it counts as accepted.
                        for kv in batch:
                            q = run([self.sabench, exp, "--check", "--set", f"{kv[0]}={kv[1]}"], timeout=120)
                            if q.returncode != 0 and q.stderr.strip() == err:
                                bad = kv
                                break
                        if bad is None:
                            raise SystemExit(f"test_docs: {exp} --check refused {args} without naming a key: {err}")
                        result[bad] = ""
                        mine = [kv for kv in mine if kv != bad]
                        continue
                for kv in batch:
                    if kv != bad:
                        result[kv] = ""
                    elif " needs " in err:
                        result[kv] = ""  # accepted, and needing another key (which the text names)
                    else:
                        result[kv] = err
                mine = [kv for kv in mine if kv not in batch]
                if bad is not None:
                    mine += [kv for kv in batch if kv != bad]
        for kv in pairs:
            result.setdefault(kv, f"no experiment knows '{kv[0]}'")
        return result


def flatten(j, prefix=""):
    if isinstance(j, dict):
        for k, v in j.items():
            name = f"{prefix}.{k}" if prefix else k
            yield name
            yield from flatten(v, name)
    elif isinstance(j, list) and j and isinstance(j[0], dict):
        for v in j:
            yield from flatten(v, prefix)


# ---------------------------------------------------------------------------------------------
# Markdown: blocks, code spans, headings, anchors.


def anchor_of(heading):
    h = heading.strip().lower()
    h = re.sub(r"[^\w\- ]", "", h)
    return h.replace(" ", "-")


def headings_of(text):
    """(anchors, plain heading texts) of a markdown text, code blocks left out."""
    anchors, texts, seen, fence = set(), set(), {}, False
    for line in text.splitlines():
        if line.startswith("```"):
            fence = not fence
            continue
        m = re.match(r"^#{1,6} (.+?)\s*#*\s*$", line)
        if m and not fence:
            a = anchor_of(m.group(1))
            n = seen.get(a, 0)
            seen[a] = n + 1
            anchors.add(a if n == 0 else f"{a}-{n}")
            texts.add(norm_heading(m.group(1)))
    return anchors, texts


def norm_heading(h):
    return re.sub(r"\s+", " ", h.replace("`", "")).strip().lower()


def blocks_of(text):
    """Yields (kind, first line number, text): kind 'code' for a fenced block, 'text' for a paragraph,
    list or table (blank lines separate them)."""
    lines = text.splitlines()
    i, cur, start = 0, [], 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("```"):
            if cur:
                yield "text", start, "\n".join(cur)
                cur = []
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            yield "code", i + 2, "\n".join(lines[i + 1:j])
            i = j + 1
            continue
        if not line.strip():
            if cur:
                yield "text", start, "\n".join(cur)
                cur = []
        else:
            if not cur:
                start = i + 1
            cur.append(line)
        i += 1
    if cur:
        yield "text", start, "\n".join(cur)


def spans_of(block):
    return re.findall(r"`([^`\n]+)`", block.replace("\n", " "))


# ---------------------------------------------------------------------------------------------
# The checks.

KEY = re.compile(r"^([a-z][a-z0-9_]*(?:\.(?:[A-Za-z0-9_*]+|<[^>]+>))+)(?:\s*=\s*(.*))?$")
# A command: the program first (after VAR=value assignments), or after ( && || ; |.
PROGRAM = re.compile(r"(?:^|[;(|&]\s*)(?:[A-Z_]+=\S*\s+)*((?:/\S*/)?(?:build/)?sabench(?:-microbench|-ratios)?|"
                     r"(?:/usr/bin/python3\s+)?(?:\S*/)?scripts/[\w./-]+)(?=\s|$)")
NAMED = re.compile(r"sabench ((?:\w+\|)*\w+)|(scripts/[\w/.-]+)|(sabench-microbench|sabench-ratios)")


class Checker:
    def __init__(self, truth, root):
        self.t, self.root, self.problems = truth, root, []
        self.pages = {}
        for rel in ["README.md"] + sorted(os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "docs", "*.md"))):
            with open(os.path.join(root, rel)) as f:
                self.pages[rel] = f.read()
        self.heads = {rel: headings_of(text) for rel, text in self.pages.items()}
        report = os.path.join(REPO, "results", "REPORT.md")
        with open(report) as f:
            self.heads["REPORT.md"] = headings_of(f.read())
        self.values = []  # (where, key, value, in a paragraph about bad input), checked at the end

    def problem(self, where, what):
        self.problems.append(f"{where}: {what}")

    # keys -------------------------------------------------------------------------------------
    def key_matches(self, key):
        if key in self.t.keys or key in self.t.metrics:
            return True
        if key.split(".")[0] in self.t.options_keys and len(key.split(".")) == 2:
            return True  # ipopt.<option>: checked by --check when a value is given
        pattern = "^" + re.escape(key).replace(r"\*", "[^ ]+") + "$"
        pattern = re.sub(r"<[^>]+>|\bX\b", "[^ ]+", pattern.replace(r"\<", "<").replace(r"\>", ">"))
        if any(re.match(pattern, k) for k in self.t.keys):
            return True
        return any(k.startswith(key + ".") for k in self.t.keys)  # a group (task.rho, operator.joystick)

    def renamed_match(self, key):
        pattern = "^" + re.sub(r"<[^>]+>|\bX\b", "[^ ]+", key).replace("*", "[^ ]+") + "$"
        return [o for o in self.t.renamed if re.match(pattern, o)] or [o for o in self.t.renamed if o.startswith(key + ".")]

    def check_key(self, where, span, block):
        m = KEY.match(span.strip())
        if not m:
            return
        key, value = m.group(1), m.group(2)
        parts = key.split(".")
        if parts[0] not in self.t.groups or parts[-1] in FILE_EXT:
            return
        return self.check_key_of(where, key, value, block)

    def is_key(self, span):
        m = KEY.match(span.strip())
        if not m or m.group(1).split(".")[0] not in self.t.groups:
            return False
        key = m.group(1)
        return key in self.t.keys or key in self.t.renamed or key.split(".")[-1] not in FILE_EXT

    def check_key_of(self, where, key, value, block):
        old = self.renamed_match(key)
        if old and not self.key_matches(key):
            if not REFUSED.search(block):
                self.problem(where, f"`{key}` is an old name ({key} -> {self.t.renamed.get(key, '...')}) named where the "
                             "text does not say it is refused")
            for o, n in re.findall(r"`([a-z_.A-Z<>*]+)` -> `([a-z_.A-Z<>*]+)`", block.replace("\n", " ")):
                if o == key and o in self.t.renamed and self.t.renamed[o] != n:
                    self.problem(where, f"`{o}` is renamed to `{self.t.renamed[o]}`, not `{n}`")
            return
        if not self.key_matches(key) and not UNKNOWN.search(block):
            self.problem(where, f"`{key}` is no config key (sabench config), key group or metrics.json field")
            return
        if value and not re.search(r"\||\.\.\.|<|\bvalue\b", value) and "*" not in key and not PLACEHOLDER.search(key):
            self.values.append((where, key, value.strip(), bool(BAD_INPUT.search(block))))

    # options ----------------------------------------------------------------------------------
    def help_of(self, prog, sub):
        base = os.path.basename(prog)
        if base.startswith("sabench-"):
            return self.t.help.get((base, None))
        if base == "sabench":
            if sub is None or sub == "help":  # `sabench help [SUBCOMMAND]` is --help
                return self.t.help[("sabench", None)]
            subs = sub.split("|")
            if all(("sabench", s) in self.t.help for s in subs):
                return set.intersection(*(self.t.help[("sabench", s)] for s in subs))
            return None
        rel = prog[prog.index("scripts/"):] if "scripts/" in prog else prog
        return self.t.help.get((rel, None), "missing")

    def check_command(self, where, line, block):
        """The --options of each command in one line of code (or one backticked command)."""
        code = re.sub(r"(^|\s)#.*$", "", line)
        for segment in re.split(r"\s(?:\|\||&&|;|\|)\s", code):
            m = PROGRAM.search(segment)
            if not m:
                continue
            prog, rest = m.group(1).split()[-1], segment[m.end():].split()
            sub = None
            if os.path.basename(prog) == "sabench" and rest and re.match(r"^[a-z|]+$", rest[0]):
                sub = rest[0]
            elif os.path.basename(prog) == "sabench" and rest and re.match(r"^[A-Z]+$", rest[0]):
                sub = "|".join(s for s in self.t.subcommands if s in ("spray", "grasp"))  # EXPERIMENT
            helps = self.help_of(prog, sub)
            if helps == "missing":
                self.problem(where, f"`{prog}` is not an executable script of the repository")
                continue
            if helps is None:
                self.problem(where, f"`{prog} {sub or ''}` is not a command the binary has")
                continue
            for opt in re.findall(r"(?<![\w-])(--[A-Za-z][\w-]*)", " ".join(rest)):
                if opt not in helps and not self.external_ok(opt, block):
                    self.problem(where, f"`{opt}` is not an option of `{os.path.basename(prog)}{' ' + sub if sub else ''}` (its --help)")

    def external_ok(self, opt, block):
        prog = EXTERNAL.get(opt)
        return prog is not None and prog in block

    def check_lone_option(self, where, span, block):
        m = re.match(r"^(--[A-Za-z][\w-]*)", span)
        if not m:
            return
        opt = m.group(1)
        named = []
        for sub, script, bench in NAMED.findall(block.replace("`", " ")):
            if sub:
                named += [("sabench", s) for s in sub.split("|") if ("sabench", s) in self.t.help]
            elif script:
                named += [(script.rstrip(".,:;)"), None)]
            elif bench:
                named += [(bench, None)]
        named = [n for n in named if n in self.t.help]
        words = set(re.findall(r"[a-z]+", block))
        mentioned = [("sabench", s) for s in self.t.subcommands if s in words]
        if "sabench" in words and not mentioned:
            mentioned = [("sabench", s) for s in self.t.subcommands]  # "sabench" alone: any subcommand
        if "sabench" in words or mentioned:
            mentioned.append(("sabench", None))
        candidates = (named + mentioned) or list(self.t.help)
        # The options most subcommands share (--set, --config, --out, --seed) name no subcommand.
        common = sum(opt in self.t.help[("sabench", s)] for s in self.t.subcommands) >= 3
        if not any(opt in self.t.help[c] for c in candidates) and not common and not self.external_ok(opt, block):
            names = ", ".join(" ".join(x for x in c if x) for c in named) or "any command"
            self.problem(where, f"`{opt}` is not an option of {names} (their --help)")

    # paths and outputs ------------------------------------------------------------------------
    def exists_in_repo(self, rel):
        pattern = PLACEHOLDER.sub("*", rel)
        for base in (self.root, REPO):
            hits = glob.glob(os.path.join(base, pattern))
            if hits:
                return True
            if "." not in os.path.basename(rel) and not rel.endswith("/"):
                if glob.glob(os.path.join(base, pattern + ".hpp")) or glob.glob(os.path.join(base, pattern + ".cpp")):
                    return True
        return False

    def check_path(self, where, span):
        token = span.split()[0] if span.split() else span
        token = token.rstrip(".,:;")
        if token.startswith(("http", "<", "-")) or "=" in token or token.startswith("$"):
            return
        first = token.split("/")[0]
        if "/" in token and first in REPO_DIRS:
            if not self.exists_in_repo(token):
                self.problem(where, f"`{token}` does not exist in the repository")
            return
        if "/" in token and first in SRC_DIRS:
            if not self.exists_in_repo("src/" + token):
                self.problem(where, f"`{token}` does not exist under src/")
            return
        if first == "build" and "/" in token:
            if not glob.glob(os.path.join(self.t.build, PLACEHOLDER.sub("*", token[len("build/"):]))) and \
                    not token.startswith("build/Testing/"):  # ctest's own log
                self.problem(where, f"`{token}` is not in the build directory")
            return
        if re.match(r"^\.(?:%s)$" % "|".join(FILE_EXT), token):
            return  # an extension
        base = token.rstrip("/").split("/")[-1]
        ext = base.rsplit(".", 1)[-1] if "." in base else ""
        if ("/" not in token and ext in SOURCE_EXT) and not re.search(r"[ =]", span):
            pattern = PLACEHOLDER.sub("*", base)
            if not glob.glob(os.path.join(REPO, "**", pattern), recursive=True):
                self.problem(where, f"`{base}` is no file of the repository")
            return
        if ext in OUTPUT_EXT or base.startswith(".sabench") or base.startswith(".DIR"):
            if token.startswith(("tests/", "docs/")) or re.search(r"\s", span):
                return
            regex = "^" + PLACEHOLDER.sub("\0", base).replace(".", r"\.").replace("\0", ".+") + "$"
            if base in self.t.outputs or any(re.match(regex, o) for o in self.t.outputs):
                return
            if base in self.pages or base == "README.md":
                return
            self.problem(where, f"`{token}` is written by nothing here (no run, sweep or script writes `{base}`)")

    # links and quoted headings ----------------------------------------------------------------
    def resolve(self, page, target):
        rel = os.path.normpath(os.path.join(os.path.dirname(page), target))
        return rel

    def check_link(self, where, page, target):
        if re.match(r"^[a-z]+:", target):
            return
        path, _, frag = target.partition("#")
        rel = self.resolve(page, path) if path else page
        if not (os.path.exists(os.path.join(self.root, rel)) or os.path.exists(os.path.join(REPO, rel))):
            self.problem(where, f"link to `{target}`: no file {rel}")
            return
        if frag:
            if rel not in self.heads:
                self.problem(where, f"link to `{target}`: #{frag} in a file that is not a checked page")
            elif frag not in self.heads[rel][0]:
                self.problem(where, f"link to `{target}`: no heading with the anchor #{frag} in {rel}")

    QUOTED = re.compile(r"(README(?:\.md)?|docs/[\w-]+\.md|REPORT\.md)`?[,:]? \"([^\"]+)\"")

    def check_quoted(self, where, page_of_text, text):
        for name, heading in self.QUOTED.findall(text):
            rel = "README.md" if name.startswith("README") else name
            if rel not in self.heads:
                self.problem(where, f"{name} \"{heading}\": no such page")
            elif norm_heading(heading) not in self.heads[rel][1]:
                self.problem(where, f"{name} \"{heading}\": no such heading in {rel}")

    def check_pointers(self, where, text):
        """Pointers into the docs from code and output: a page that exists, a quoted heading in it."""
        for m in re.finditer(r"\b(README(?:\.md)?|docs/[\w-]+\.md)\b(.{0,3})", text):
            name, after = m.group(1), m.group(2)
            rel = "README.md" if name.startswith("README") else name
            if rel not in self.pages:
                self.problem(where, f"{name}: no such page")
            elif re.match(r"^[,:]", after) and not re.match(r'^[,:]? "', after):
                self.problem(where, f"{name}{after}...: a pointer into the docs names its heading in quotes")
        self.check_quoted(where, None, text)

    # all --------------------------------------------------------------------------------------
    def check_pages(self):
        for page, text in self.pages.items():
            for kind, line, block in blocks_of(text):
                where = f"{page}:{line}"
                if kind == "code":
                    for k, l in enumerate(block.splitlines()):
                        self.check_command(f"{page}:{line + k}", l, block)
                    continue
                if len(text.splitlines()) and page == "README.md" and len(text.splitlines()) > 300:
                    pass
                for target in re.findall(r"\]\(([^)\s]+)\)", block):
                    self.check_link(where, page, target)
                self.check_quoted(where, page, block)
                for span in spans_of(block):
                    s = span.strip()
                    if PROGRAM.search(s) and " " in s:
                        self.check_command(where, s, block)
                    elif s.startswith("--"):
                        self.check_lone_option(where, s, block)
                    if self.is_key(s):
                        self.check_key(where, s, block)
                    elif not s.startswith("--"):
                        self.check_path(where, s)
        todo = sorted({(k, v) for _, k, v, _ in self.values} - set(self.t.value_checked))
        if todo:
            self.t.value_checked.update(self.t.check_values(todo))
        for where, k, v, bad_input in self.values:
            if self.t.value_checked[(k, v)] and not bad_input:
                self.problem(where, f"`{k}={v}` is refused: {self.t.value_checked[(k, v)][:200]}")
        n = len(self.pages["README.md"].splitlines())
        if n > 300:
            self.problem("README.md", f"{n} lines: the README is at most 300 (the rest goes into docs/)")
        return self.problems

    def check_sources(self):
        for d in ("src", "scripts", "bench", "tests"):
            for base, _, files in os.walk(os.path.join(REPO, d)):
                if os.path.relpath(base, REPO).startswith(("tests/data", "tests/fuzz/corpus")):
                    continue
                for f in files:
                    path = os.path.join(base, f)
                    if f == "test_docs.py":
                        continue
                    try:
                        with open(path, encoding="utf-8") as fh:
                            lines = fh.read().splitlines()
                    except (UnicodeDecodeError, IsADirectoryError):
                        continue
                    for i, l in enumerate(lines):
                        if "README" in l or "docs/" in l:
                            self.check_pointers(f"{os.path.relpath(path, REPO)}:{i + 1}", l)
        self.check_pointers("sabench config", self.t.listing.replace("\n#", " "))
        return self.problems


# ---------------------------------------------------------------------------------------------
# The checker finds what it is for: one deliberate error of each kind in a copy of the docs.

MUTATIONS = [
    ("a wrong key", "docs/grasping.md", "`task.order`", "`task.ordr`", "task.ordr"),
    ("an old name not said to be refused", "docs/grasping.md", "## Outputs\n", "## Outputs\n\nSet `grasp.order` first.\n\n", "grasp.order"),
    ("a wrong value", "docs/spraying.md", "`task.psi=0.15`", "`task.psi=-0.15`", "task.psi=-0.15"),
    ("a wrong option of a subcommand", "README.md", "build/sabench sweep bench/fig6.toml --jobs 2", "build/sabench sweep bench/fig6.toml --jbos 2", "--jbos"),
    ("a lone wrong option", "docs/cli.md", "`--quiet` turns it off", "`--quite` turns it off", "--quite"),
    ("a missing repository file", "docs/method.md", "`core/cycle.hpp`", "`core/cycle_loop.hpp`", "core/cycle_loop.hpp"),
    ("an output nothing writes", "docs/grasping.md", "`commands_<n>.csv` (what", "`config.json` (what", "config.json"),
    ("a link to a missing heading", "README.md", "(docs/sweeps.md#output)", "(docs/sweeps.md#outputs-of-a-sweep)", "outputs-of-a-sweep"),
    ("a quoted heading that does not exist", "docs/grasping.md", "`REPORT.md` \"Fig. 4 across\n  operators\"", "`REPORT.md` \"Operator profiles\"", "Operator profiles"),
]


def self_test(truth):
    failures = []
    with tempfile.TemporaryDirectory(prefix="sabench-docs-copy-") as tmp:
        shutil.copy(os.path.join(REPO, "README.md"), tmp)
        shutil.copytree(os.path.join(REPO, "docs"), os.path.join(tmp, "docs"))
        originals = {}
        for what, page, old, new, needle in MUTATIONS:
            path = os.path.join(tmp, page)
            with open(path) as f:
                text = originals.setdefault(page, f.read())
            if old not in text:
                failures.append(f"self-test '{what}': the text to change is not in {page} any more: {old!r}")
                continue
            with open(path, "w") as f:
                f.write(text.replace(old, new, 1))
            problems = Checker(truth, tmp).check_pages()
            with open(path, "w") as f:
                f.write(text)
            if not any(needle in p for p in problems):
                failures.append(f"self-test '{what}': the checker did not find {needle!r} (found: {problems[:3]})")
            else:
                print(f"ok: {what} is found: {[p for p in problems if needle in p][0]}")
    return failures


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    truth = Truth(sys.argv[1])
    problems = Checker(truth, REPO).check_pages()
    problems += Checker(truth, REPO).check_sources()
    for p in problems:
        print(f"docs: {p}")
    print(f"checked README.md and {len(glob.glob(os.path.join(REPO, 'docs', '*.md')))} pages of docs/: "
          f"{len(truth.keys)} keys, {len(truth.renamed)} old names, {len(truth.help)} commands' help, "
          f"{len(truth.outputs)} output names; {len(problems)} problems")
    failures = self_test(truth)
    for f in failures:
        print(f"docs: {f}")
    sys.exit(1 if problems or failures else 0)


if __name__ == "__main__":
    main()
