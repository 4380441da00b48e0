r"""The Lyapunov figure, from lyapunov.csv.

Top: $V_0$, $W_1$ and $\Omega$ against time on a log scale (the functions of the proof
of Theorem 1 / Theorem 3). Bottom: the $\mathcal{K}$-exponential envelope
$M_0(r_0)e^{-C_3 t}$ of Theorem 2 against the norm $\|[\bar x, \bar y, \bar\theta](t)\|$
it bounds.

gids: 'V0', 'W1', 'Omega', 'norm', 'kexp-bound'.
"""

import numpy as np
from matplotlib.figure import Figure

from cotrack.plot import style

LOG_FLOOR = 1e-300

FUNCTIONS = (
    # neutral colours (robot colours are reserved for robots), told apart by line style
    ("V0", r"$V_0$", "-", "#000000"),
    ("W1", r"$W_1$", "--", "#6e6e6e"),
    ("Omega", r"$\Omega$", (0, (5, 1.5, 1, 1.5)), "#2b2b2b"),
)


def _positive(values):
    values = np.asarray(values, dtype=float)
    return np.where(values > LOG_FLOOR, values, np.nan)


@style.styled
def lyapunov_figure(run, figsize=(7.5, 6.5), title=None, lyapunov=None):
    """Lyapunov figure of a RunData (or of a lyapunov.csv dict passed as ``lyapunov``)."""
    table = lyapunov if lyapunov is not None else run.lyapunov
    if table is None:
        raise ValueError("the run has no lyapunov.csv")
    t = table["t"]
    fig = Figure(figsize=figsize, layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    for key, label, ls, color in FUNCTIONS:
        top.plot(t, _positive(table[key]), linestyle=ls, color=color, label=label, gid=key)
    top.set_yscale("log")
    top.set_ylabel("Lyapunov functions")
    top.legend(loc="upper right")

    bottom.plot(t, _positive(table["norm"]), color="black", linewidth=1.5,
                label=r"$\Vert[\bar{x}, \bar{y}, \bar{\theta}](t)\Vert$", gid="norm")
    bottom.plot(t, _positive(table["kexp_bound"]), color=style.NEUTRAL, linestyle="--",
                linewidth=1.5, label=r"$M_0(r_0)\,e^{-C_3 t}$", gid="kexp-bound")
    bottom.set_yscale("log")
    bottom.set_ylabel("norm of the error state")
    bottom.set_xlabel("t (s)")
    bottom.set_xlim(t[0], t[-1])
    bottom.legend(loc="upper right")
    if title is None:
        title = style.run_title(run) if run is not None else "Lyapunov functions"
    fig.suptitle(title)
    fig.align_ylabels([top, bottom])
    return fig
