r"""The sampling figure: final error against the sampling period $T_0$, log–log.

From ``cotrack analyze --sweep-period`` (sampling.csv + sampling.json).  Converged runs
are filled circles, the others crosses; runs whose final error is not finite are shown
as triangles along the top edge.  Vertical lines mark the conservative bound $T^*$ of
Theorem 3, the $\bar\theta$-loop limit and the empirical limit (each only if known); a
dotted line the settling threshold "converged" refers to (sampling.json's
``settling_threshold``, or the CSV's ``threshold`` column; else the fixed 1e-3, said so).
The legend stands beside the axes.

gids: 'final-error', 'final-error-converged', 'final-error-not-converged',
'final-error-diverged', 'max-error', 'limit-T_star', 'limit-theta_limit',
'limit-empirical_limit', 'settling-threshold'.
"""

import numpy as np
from matplotlib.figure import Figure
from matplotlib.transforms import blended_transform_factory

from cotrack.plot import style

LOG_FLOOR = 1e-16

LIMITS = {
    "T_star": (r"$T^*$ (Theorem 3 bound)", (0, (6, 2)), "#000000"),
    "theta_limit": (r"$\bar{\theta}$-loop limit", (0, (1.5, 1.5)), "#000000"),
    "empirical_limit": ("empirical limit", (0, (6, 2, 1.5, 2)), "#6e6e6e"),
}


@style.styled
def sampling_figure(sweep, run=None, figsize=(9.5, 4.8), title=None):
    """Sampling figure of a SamplingSweep (``run`` only supplies the title's gains)."""
    fig = Figure(figsize=figsize, layout="constrained")
    ax = fig.add_subplot()
    period = sweep.period
    final = np.asarray(sweep.final_error, dtype=float)
    finite = np.isfinite(final)
    shown = np.where(final > LOG_FLOOR, final, LOG_FLOOR)

    # the line breaks (NaN) at runs without a finite final error
    ax.plot(period, np.where(finite, shown, np.nan), color="black", linewidth=1.0,
            gid="final-error", zorder=2)
    threshold = sweep.threshold
    stated = threshold is not None
    if not stated:
        threshold = style.DEFAULT_SETTLING_THRESHOLD
    ok = finite & sweep.converged
    bad = finite & ~sweep.converged
    if np.any(ok):
        ax.plot(period[ok], shown[ok], linestyle="none", marker="o", markersize=5,
                color="black", label=f"final error (converged: < {threshold:.3g})",
                gid="final-error-converged", zorder=3)
    if np.any(bad):
        ax.plot(period[bad], shown[bad], linestyle="none", marker="x", markersize=7,
                markeredgewidth=1.6, color="black", label=f"final error (not converged: ≥ {threshold:.3g})",
                gid="final-error-not-converged", zorder=3)
    max_err = np.asarray(sweep.max_error, dtype=float)
    keep = np.isfinite(max_err) & (max_err > 0)
    if np.any(keep):
        ax.plot(period[keep], max_err[keep], color="#9a9a9a", linestyle="-", marker="s",
                markersize=3.5, markerfacecolor="white", linewidth=0.8,
                label="max error over the run", gid="max-error", zorder=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.axhline(threshold, color=style.NEUTRAL, linestyle=":", linewidth=1.1, zorder=1,
               gid="settling-threshold", label=style.threshold_label(threshold, stated))
    if np.any(~finite):
        trans = blended_transform_factory(ax.transData, ax.transAxes)
        ax.plot(period[~finite], np.full((~finite).sum(), 0.97), transform=trans,
                linestyle="none", marker="^", markersize=7, color="black",
                markerfacecolor="white", label="diverged (non-finite)",
                gid="final-error-diverged", clip_on=False, zorder=3)

    for key, value in sweep.limits:
        label, ls, color = LIMITS[key]
        ax.axvline(value, color=color, linestyle=ls, linewidth=1.3,
                   label=f"{label} = {value:.3g} s", gid=f"limit-{key}", zorder=4)

    # keep every limit and every period on the axis
    xs = list(period) + [v for _, v in sweep.limits]
    lo, hi = min(xs), max(xs)
    ax.set_xlim(lo / 1.6, hi * 1.6)
    ax.set_xlabel(r"sampling period $T_0$ (s)")
    ax.set_ylabel("final formation error")
    style.legend_outside(ax)
    style.ensure_log_ticks(ax, "x")
    style.ensure_log_ticks(ax, "y")
    if title is None:
        if run is not None:
            title = style.run_title(run, with_period=False) + " — period sweep"
        else:
            title = f"{sweep.name or 'period sweep'} — final error vs $T_0$"
    ax.set_title(title)
    return fig
