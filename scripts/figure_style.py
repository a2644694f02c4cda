"""The one look of every figure (scripts/make-figures, scripts/plot-bench): Okabe and Ito's
colour-blind-safe palette with a marker and a line style per series, so that series differ by more
than their colour; log axes with a labelled tick at each decade and minor ticks between; "µs" for
microseconds. Debian's python3-matplotlib (run with /usr/bin/python3)."""
import io
import math
import os

import matplotlib
from PIL import Image  # python3-pil, a dependency of python3-matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (the scripts take pyplot from here)
from matplotlib.ticker import FuncFormatter, LogLocator  # noqa: E402

# Okabe & Ito (2008), "Color universal design": distinguishable with every common colour vision
# deficiency. Their yellow is left out: too light on white.
PALETTE = ["#0072B2", "#E69F00", "#009E73", "#000000", "#CC79A7", "#D55E00", "#56B4E9"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]
LINESTYLES = ["-", "--", "-.", ":"]
US = "µs"

matplotlib.rcParams.update({
    "axes.prop_cycle": matplotlib.cycler(color=PALETTE),
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.grid.which": "both",
    "legend.framealpha": 0.9,
    "savefig.dpi": 130,
})


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def begins_with(path, head):
    """Whether path is a regular file (not a link) whose first bytes are head: how the scripts know
    a file they wrote, as sabench knows its own by their signature (util/output_dir.hpp FileFormat)."""
    if os.path.islink(path) or not os.path.isfile(path):
        return False
    with open(path, "rb") as f:
        return f.read(len(head)) == head


def png_refusal(path):
    """Why a figure may not be written at path, or None: what is there must be nothing or a PNG
    (a regular file with PNG's signature), the rule of sabench's `render --out` (a user's text
    file named like a figure was overwritten)."""
    if not os.path.lexists(path) or begins_with(path, PNG_SIGNATURE):
        return None
    return f"'{path}' exists and is not a PNG: a figure replaces only a PNG; give another directory"


def save(fig, path, **kw):
    """Writes fig as a PNG of at most 256 colours: plots and colour maps lose nothing visible, and
    the committed figures (results/figures) take about a third of the space of full-colour PNGs.
    Whole or not at all (a hidden file beside it, renamed), and only over a PNG (png_refusal)."""
    why = png_refusal(path)
    if why:
        raise FileExistsError(why)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", **kw)
    buf.seek(0)
    tmp = os.path.join(os.path.dirname(path), f".{os.path.basename(path)}.tmp-{os.getpid()}")
    try:
        img = Image.open(buf).convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT)
        img.save(tmp, format="PNG", optimize=True)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def series(i, linestyle=None):
    """Colour and marker of series i (both from i: redundant, as colour alone is not enough), and a
    line style: the given one (for a second property, e.g. the backend), else the i-th."""
    return {"color": PALETTE[i % len(PALETTE)], "marker": MARKERS[i % len(MARKERS)],
            "linestyle": linestyle if linestyle is not None else LINESTYLES[i % len(LINESTYLES)]}


def _decades(axis):
    lo, hi = sorted(axis.get_view_interval())
    return math.log10(hi / lo) if lo > 0 and hi > 0 else 0.0


def _labeller(axis):
    """Tick labels: plain numbers (2000, 5000, 10000), or 10^k at the decades when the axis spans
    three decades or more."""
    def label(v, _pos=None):
        if v <= 0:
            return ""
        k = math.floor(math.log10(v) + 1e-9)
        if _decades(axis) >= 3 and abs(v - 10.0 ** k) < 1e-9 * v and not 0 <= k <= 3:
            return f"$10^{{{k}}}$"
        return f"{v:g}"
    return label


def log_axis(ax, which="y"):
    """A log scale on ax's x or y axis: a labelled tick at every decade, minor ticks at 2..9 times
    each; over less than two decades the minor ticks at 2 and 5 are labelled too, so that the axis
    always has several numbers on it."""
    (ax.set_yscale if which == "y" else ax.set_xscale)("log")
    axis = ax.yaxis if which == "y" else ax.xaxis
    axis.set_major_locator(LogLocator(base=10, numticks=40))
    axis.set_minor_locator(LogLocator(base=10, subs=[2, 3, 4, 5, 6, 7, 8, 9], numticks=40))
    label = _labeller(axis)
    axis.set_major_formatter(FuncFormatter(label))

    def minor(v, pos):
        mantissa = round(v / 10 ** math.floor(math.log10(v) + 1e-9))
        return label(v, pos) if _decades(axis) < 2 and mantissa in (2, 5) else ""

    axis.set_minor_formatter(FuncFormatter(minor))
