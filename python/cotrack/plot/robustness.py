r"""The robustness figure: what an imperfection costs, from a ``cotrack sweep`` CSV.

``cotrack sweep SCENARIO --param KEY=A:B:N --runs R --seed S --out study.csv`` runs R
Monte-Carlo replicates at each of N values of one scenario key (docs/robustness.md).  This
figure draws, against that key, the median and the 10–90 % band over the replicates of

* the final formation error (top, log scale), and
* the settling time below 1e-3 (bottom; runs that never settle count as the horizon
  ``--horizon``, drawn hatched, so a band that reaches it means "does not settle"),

and marks the nominal value of the key (``--nominal``, e.g. 0 for an ideal network) and,
if asked (``--break-at``), the first grid value whose median final error exceeds the given
error: the breaking point.

``python3 -m cotrack.plot.robustness study.csv --out loss.png [--nominal 0] [--break-at 0.1] [--logx]``
(``--logx`` for a geometric grid, ``--param KEY=A:B:N:log``).

gids: 'final-median', 'final-band', 'settle-median', 'settle-band', 'nominal', 'breaking-point'.
"""

import argparse
import csv
import math
import sys

import numpy as np
from matplotlib.figure import Figure

from cotrack.plot import style
from cotrack.plot.output import atomic_path

RESERVED = ("run", "seed", "final_error", "settling_time", "decay_rate", "diverged", "threshold")


class RobustnessData:
    """The grid values of one swept key and, per value, the replicates' metrics."""

    def __init__(self, key, values, final, settle, diverged):
        self.key = key
        self.values = values        # sorted unique grid values
        self.final = final          # list of arrays, one per value
        self.settle = settle        # list of arrays (nan: never settled)
        self.diverged = diverged    # list of arrays of bool


def read_sweep(path, key=None):
    """Reads a sweep CSV; ``key`` picks the parameter column when there are several."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    params = [c for c in rows[0].keys() if c not in RESERVED]
    if key is None:
        if len(params) != 1:
            raise ValueError(f"{path}: expected exactly one --param column, found {params or 'none'}; "
                             "name one with --key")
        key = params[0]
    elif key not in params:
        raise ValueError(f"{path}: no column {key!r} (parameters: {', '.join(params)})")
    groups = {}
    for line, row in enumerate(rows, start=2):
        try:
            v = float(row[key])
            fe = float(row["final_error"]) if row["final_error"] else math.nan
            st = float(row["settling_time"]) if row["settling_time"] else math.nan
        except ValueError as e:
            raise ValueError(f"{path}:{line}: {e}") from None
        g = groups.setdefault(v, ([], [], []))
        g[0].append(fe)
        g[1].append(st)
        g[2].append(row["diverged"] == "1")
    values = sorted(groups)
    return RobustnessData(key, np.array(values), [np.array(groups[v][0]) for v in values],
                          [np.array(groups[v][1]) for v in values],
                          [np.array(groups[v][2]) for v in values])


def quantiles(samples, q=(0.1, 0.5, 0.9)):
    """Quantiles of each group (non-finite values count as +inf, so a band that is infinite
    says that more than that fraction of the runs diverged)."""
    out = []
    for s in samples:
        x = np.where(np.isfinite(s), s, np.inf)
        out.append(np.quantile(x, q) if x.size else np.full(len(q), np.nan))
    return np.array(out)


def breaking_point(data, error):
    """The first grid value whose median final error exceeds ``error`` (None if none does)."""
    med = quantiles(data.final)[:, 1]
    above = np.nonzero(med > error)[0]
    return float(data.values[above[0]]) if above.size else None


@style.styled
def robustness_figure(data, nominal=None, break_at=None, horizon=None, title=None, figsize=(7.0, 6.0),
                      logx=False):
    fig = Figure(figsize=figsize, layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    x = data.values
    color = style.OKABE_ITO["blue"]
    fq = quantiles(data.final)
    floor = 1e-16
    shown = np.clip(np.where(np.isfinite(fq), fq, np.nan), floor, None)
    top.fill_between(x, shown[:, 0], shown[:, 2], color=color, alpha=0.25, linewidth=0, gid="final-band",
                     label="10–90 % of runs")
    top.plot(x, shown[:, 1], color=color, marker="o", markersize=3, gid="final-median", label="median")
    top.set_yscale("log")
    top.set_ylabel("final formation error (m)")
    settle = data.settle
    if horizon is not None:
        settle = [np.where(np.isfinite(s), s, horizon) for s in settle]
    sq = quantiles(settle)
    sshown = np.where(np.isfinite(sq), sq, np.nan)
    bottom.fill_between(x, sshown[:, 0], sshown[:, 2], color=color, alpha=0.25, linewidth=0, gid="settle-band")
    bottom.plot(x, sshown[:, 1], color=color, marker="o", markersize=3, gid="settle-median")
    if horizon is not None:
        bottom.axhline(horizon, color=style.NEUTRAL, linestyle=(0, (4, 2)), linewidth=0.8)
        bottom.text(x[0], horizon, " never settles", va="bottom", ha="left", fontsize=8, color=style.NEUTRAL)
    bottom.set_ylabel("settling time < 1e-3 (s)")
    bottom.set_xlabel(data.key)
    if logx:
        if not np.all(x > 0):
            raise ValueError(f"--logx needs {data.key} > 0, the grid has {x.min():g}")
        bottom.set_xscale("log")  # shared with the top axes
    for ax in (top, bottom):
        if nominal is not None:
            ax.axvline(nominal, color=style.OKABE_ITO["bluish_green"], linewidth=1.0, gid="nominal",
                       label="nominal" if ax is top else None)
    if break_at is not None:
        b = breaking_point(data, break_at)
        top.axhline(break_at, color=style.NEUTRAL, linewidth=0.6, linestyle=(0, (1, 2)))
        if b is not None:
            for ax in (top, bottom):
                ax.axvline(b, color=style.OKABE_ITO["vermillion"], linestyle=(0, (6, 2)), linewidth=1.0,
                           gid="breaking-point", label=f"breaks at {b:g}" if ax is top else None)
    top.legend(loc="best")
    fig.suptitle(title or f"robustness against {data.key} ({len(data.final[0])} runs per point)")
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python3 -m cotrack.plot.robustness",
        description="Median and 10–90 %% band of final error and settling time against the "
                    "swept key of a `cotrack sweep` CSV.",
        epilog="example:\n  cotrack sweep --param network.loss=0:0.9:10 --runs 50 --seed 1 --out loss.csv\n"
               "  PYTHONPATH=python /usr/bin/python3 -m cotrack.plot.robustness loss.csv --nominal 0 "
               "--break-at 0.1 --out loss.png",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", help="sweep CSV (cotrack sweep --out)")
    parser.add_argument("--out", required=True, help="figure file (.png, .svg or .pdf)")
    parser.add_argument("--key", help="the parameter column, if the sweep has several")
    parser.add_argument("--nominal", type=float, help="nominal value of the key, marked")
    parser.add_argument("--break-at", type=float, help="error above which the law counts as broken")
    parser.add_argument("--horizon", type=float, help="t_final, drawn for runs that never settle")
    parser.add_argument("--logx", action="store_true", help="logarithmic x axis (a grid swept with :log)")
    parser.add_argument("--title")
    args = parser.parse_args(argv)
    try:
        data = read_sweep(args.csv, args.key)
        fig = robustness_figure(data, args.nominal, args.break_at, args.horizon, args.title, logx=args.logx)
    except (OSError, ValueError, KeyError) as e:
        print(f"robustness: {e}", file=sys.stderr)
        return 2
    with atomic_path(args.out) as tmp:  # nothing half-written
        fig.savefig(tmp, dpi=style.DPI)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
