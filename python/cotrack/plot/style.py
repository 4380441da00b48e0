"""Shared look of every cotrack figure: colours, fonts, titles.

Colours come from the Okabe–Ito palette (safe for the common colour-vision
deficiencies).  The leader is always vermillion (the paper's red, drawn dotted),
the followers' centroid sky blue (the paper's cyan, solid); followers 1, 2, ... take
the remaining Okabe–Ito colours in a fixed order, so robot i has the same colour in
every figure and in the animation.
"""

import functools

import numpy as np

import matplotlib as mpl

# Okabe & Ito (2008), "Color Universal Design".
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}

LEADER_COLOR = OKABE_ITO["vermillion"]
CENTROID_COLOR = OKABE_ITO["sky_blue"]
# Followers in order; yellow is last because it is faint on white.
FOLLOWER_COLORS = (
    OKABE_ITO["blue"],
    OKABE_ITO["orange"],
    OKABE_ITO["bluish_green"],
    OKABE_ITO["reddish_purple"],
    OKABE_ITO["black"],
    OKABE_ITO["yellow"],
)
NEUTRAL = "#555555"
FORMATION_EDGE = "#7f7f7f"

LEADER_LINESTYLE = (0, (1.2, 1.6))  # dotted, as in the paper's Fig. 2

DPI = 300

RC = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "figure.titlesize": 12,
    "axes.grid": True,
    "grid.color": "#d9d9d9",
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.axisbelow": True,
    "lines.linewidth": 1.4,
    "legend.frameon": True,
    "legend.framealpha": 0.85,
    "legend.edgecolor": "#cccccc",
    "savefig.dpi": DPI,
    "svg.fonttype": "path",
    "mathtext.fontset": "dejavusans",
}


def robot_color(robot):
    """Colour of robot ``robot`` (0 = leader, 1..N followers), the same in every figure."""
    if robot == 0:
        return LEADER_COLOR
    return FOLLOWER_COLORS[(robot - 1) % len(FOLLOWER_COLORS)]


def robot_label(robot):
    return "leader" if robot == 0 else f"robot {robot}"


def styled(function):
    """Build the figure under the cotrack rcParams (without touching the global ones)."""

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with mpl.rc_context(RC):
            return function(*args, **kwargs)

    return wrapper


LAW_NAMES = {
    "continuous": "continuous law",
    "sampled": "sampled law",
    "naive-hold": "naive hold",
    "naive_hold": "naive hold",
}


def _g(value):
    return f"{value:g}"


def run_title(run=None, *, name=None, law=None, kv=None, komega=None, period=None,
              with_period=True):
    r"""E.g. 'paper — sampled law, $k_v$=1, $k_\omega$=0.5, $T_0$=0.04 s'.

    Takes a RunData (or its fields as keywords); unknown parts are left out, and the
    period is named only for the sampled-data laws (and not at all with_period=False).
    """
    if run is not None:
        name = run.name if name is None else name
        law = run.law if law is None else law
        kv = run.kv if kv is None else kv
        komega = run.komega if komega is None else komega
        period = run.period if period is None else period
    parts = []
    if law:
        parts.append(LAW_NAMES.get(law, law))
    if kv is not None:
        parts.append(f"$k_v$={_g(kv)}")
    if komega is not None:
        parts.append(rf"$k_\omega$={_g(komega)}")
    if with_period and period is not None and law != "continuous":
        parts.append(f"$T_0$={_g(period)} s")
    head = name or "cotrack run"
    return f"{head} — {', '.join(parts)}" if parts else head


# ------------------------------------------------------------------ shared helpers

def legend_outside(ax, handles=None, labels=None, where="right", **kwargs):
    """A legend beside the axes (right) or under them (below), never over the data.

    With constrained layout the figure makes room for it.  Returns the Legend.
    """
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    elif labels is None:
        labels = [h.get_label() for h in handles]
    if where == "below":
        placement = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.18), "ncol": min(len(handles), 3)}
    else:
        placement = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0)}
    placement.update(kwargs)
    return ax.legend(handles, labels, borderaxespad=0.0, **placement)


def ensure_log_ticks(ax, axis="y"):
    """Give a log axis at least two labelled ticks, even when its data span less than a decade.

    Matplotlib labels only the decades (10^k) on a log axis, so a range inside one decade
    (e.g. 2e-3 .. 8e-3) may show one label or none.  There the major ticks become 1, 2, 5
    times the decades (or every integer multiple for a narrower range), labelled.
    """
    from matplotlib.ticker import LogLocator, NullFormatter

    get_lim = ax.get_ylim if axis == "y" else ax.get_xlim
    target = ax.yaxis if axis == "y" else ax.xaxis
    lo, hi = sorted(get_lim())
    if not (lo > 0 and hi > lo):
        return

    def labelled(subs):
        ticks = LogLocator(base=10.0, subs=subs).tick_values(lo, hi)
        return [t for t in ticks if lo * (1 - 1e-9) <= t <= hi * (1 + 1e-9)]

    for subs in ((1.0,), (1.0, 2.0, 5.0), tuple(float(k) for k in range(1, 10))):
        if len(labelled(subs)) >= 2:
            break
    if subs == (1.0,):
        return  # matplotlib's own decades will do
    if len(labelled(subs)) < 2:
        # narrower than one step of 1..9: two ticks at the ends of the range
        from matplotlib.ticker import FixedLocator, FuncFormatter
        target.set_major_locator(FixedLocator([lo, hi]))
        target.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))
        target.set_minor_formatter(NullFormatter())
        return
    from matplotlib.ticker import FuncFormatter
    target.set_major_locator(LogLocator(base=10.0, subs=subs, numticks=30))
    target.set_major_formatter(FuncFormatter(_log_label))
    target.set_minor_formatter(NullFormatter())


def _log_label(value, _pos=None):
    """2×10^-3 style labels for every tick (matplotlib's log formatter skips some)."""
    if not value > 0:
        return ""
    exponent = int(np.floor(np.log10(value) + 1e-9))
    mantissa = value / 10.0 ** exponent
    if abs(mantissa - round(mantissa)) < 1e-6:
        mantissa = round(mantissa)
    if -2 <= exponent <= 2:
        return f"{value:g}"
    if mantissa == 1:
        return rf"$10^{{{exponent}}}$"
    return rf"${mantissa:g}\times10^{{{exponent}}}$"


DEFAULT_SETTLING_THRESHOLD = 1e-3  # the fixed criterion before analysis.threshold


def settling_threshold(summary):
    """(threshold, stated): summary.json's ``settling_threshold`` when it names one, else
    the fixed 1e-3 of the runs that predate it (stated False: a figure then says so)."""
    value = (summary or {}).get("settling_threshold")
    if isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0:
        return float(value), True
    return DEFAULT_SETTLING_THRESHOLD, False


def threshold_label(threshold, stated):
    """The legend text of a settling threshold, saying where it came from."""
    if stated:
        return f"settling threshold {threshold:.3g}"
    return f"settling threshold {threshold:.3g} m (assumed: the output names none)"
