r"""The formation-error figure (the paper's Fig. 3, improved).

Four panels sharing the time axis: $e_x$, $e_y$, $e_\theta$ of every follower, and the
max formation error $\max_i \Vert(e_x, e_y, e_\theta)_i\Vert$ on a log scale, with the
settling threshold the run used (summary.json's ``settling_threshold``; the fixed 1e-3
of older outputs, said so, when it names none) and the settling time (if any) marked.
Legends stand beside the panels, never over the curves.

gids: 'error-ex-<i>', 'error-ey-<i>', 'error-etheta-<i>', 'max-error', 'settling-time',
'settling-threshold'.
"""

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from cotrack.plot import style

COMPONENTS = (
    ("ex", r"$e_x$ (m)"),
    ("ey", r"$e_y$ (m)"),
    ("etheta", r"$e_\theta$ (rad)"),
)

LOG_FLOOR = 1e-16


@style.styled
def errors_figure(run, figsize=(9.0, 8.5), title=None):
    """Error figure of a RunData."""
    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(4, 1, sharex=True, gridspec_kw={"height_ratios": [1, 1, 1, 1.25]})
    t = run.error_times
    n = run.num_followers
    for c, (key, label) in enumerate(COMPONENTS):
        ax = axes[c]
        ax.axhline(0.0, color="#999999", linewidth=0.6, zorder=1, gid="zero")
        for i in range(1, n + 1):
            ax.plot(t, run.errors[:, i - 1, c], color=style.robot_color(i),
                    label=style.robot_label(i), gid=f"error-{key}-{i}", zorder=2)
        ax.set_ylabel(label)
    # one legend for the three component panels, beside the first
    style.legend_outside(axes[0], ncol=1 if n <= 12 else 2)

    ax = axes[3]
    worst = run.max_error
    shown = np.where(worst > LOG_FLOOR, worst, LOG_FLOOR)
    ax.plot(t, shown, color="black", linewidth=1.5,
            label=r"$E=\max_i\,\Vert(e_x, e_y, e_\theta)_i\Vert$", gid="max-error", zorder=3)
    ax.set_yscale("log")
    threshold, stated = style.settling_threshold(run.summary)
    ax.axhline(threshold, color=style.NEUTRAL, linestyle=":", linewidth=1.2,
               label=style.threshold_label(threshold, stated), gid="settling-threshold", zorder=2)
    if run.settling_time is not None:
        ax.axvline(run.settling_time, color=style.NEUTRAL, linestyle="--", linewidth=1.0,
                   label=f"settling time {run.settling_time:.3g} s", gid="settling-time")
    else:
        ax.plot([], [], linestyle="none", label="settling time: never (E ends above the threshold)")
    handles, labels = ax.get_legend_handles_labels()
    for note in _notes(run):
        handles.append(Line2D([], [], linestyle="none"))
        labels.append(note)
    style.legend_outside(ax, handles, labels)
    ax.set_ylabel("max error E")
    ax.set_xlabel("t (s)")
    ax.set_xlim(t[0], t[-1])
    style.ensure_log_ticks(ax, "y")
    fig.suptitle(title if title is not None else style.run_title(run))
    fig.align_ylabels(axes)
    return fig


def _notes(run):
    notes = []
    if run.final_max_error is not None:
        notes.append(f"final E {run.final_max_error:.2e}")
    if run.decay_rate is not None:
        notes.append(f"decay rate {run.decay_rate:.3g} s$^{{-1}}$")
    return notes
