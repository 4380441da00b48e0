"""Shared look of every cotrack figure: colours, fonts, titles.

Colours come from the Okabe–Ito palette (safe for the common colour-vision
deficiencies).  The leader is always vermillion (the paper's red, drawn dotted),
the followers' centroid sky blue (the paper's cyan, solid); followers 1, 2, ... take
the remaining Okabe–Ito colours in a fixed order, so robot i has the same colour in
every figure and in the animation.
"""

import functools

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
