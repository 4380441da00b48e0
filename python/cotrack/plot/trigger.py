r"""The trigger figure: messages per robot per second against final error, over a sweep of c0.

``scripts/trigger`` writes ``docs/trigger/trigger.csv``
(``predictor,c0,final_error,settling_time_s,messages_per_robot_s``): the paper's example under
event-triggered broadcasting (docs/trigger.md), one row per predictor (``hold``, ``leader``)
and threshold c0, and one ``periodic`` row.  This figure draws the final formation error
against the messages each robot costs per second (both log scales), one curve per predictor
with each point labelled by its c0, and the periodic law as a star.

``python3 -m cotrack.plot.trigger trigger.csv --out trigger.png``

gids: 'trigger-<predictor>', 'periodic'.
"""

import argparse
import csv
import sys

from matplotlib.figure import Figure

from cotrack.plot import style
from cotrack.plot.output import atomic_path

COLORS = {"hold": style.OKABE_ITO["orange"], "leader": style.OKABE_ITO["blue"]}
LABELS = {"hold": "predictor: hold (last value)", "leader": "predictor: leader (moved by v0, ω0)"}


def read_trigger(path):
    """{predictor: [(c0, messages, final_error), ...] sorted by c0}."""
    out = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        need = {"predictor", "c0", "final_error", "messages_per_robot_s"}
        missing = need - set(reader.fieldnames or [])
        if missing:
            raise ValueError(f"{path}: missing columns {', '.join(sorted(missing))}")
        for r in reader:
            out.setdefault(r["predictor"], []).append(
                (float(r["c0"]), float(r["messages_per_robot_s"]), float(r["final_error"])))
    if not out:
        raise ValueError(f"{path}: no rows")
    for rows in out.values():
        rows.sort()
    return out


@style.styled
def trigger_figure(data, title=None, figsize=(7.0, 5.0)):
    fig = Figure(figsize=figsize, layout="constrained")
    ax = fig.subplots()
    for predictor, rows in data.items():
        if predictor == "periodic":
            continue
        xs = [r[1] for r in rows]
        ys = [r[2] for r in rows]
        ax.plot(xs, ys, marker="o", color=COLORS.get(predictor, style.NEUTRAL),
                label=LABELS.get(predictor, predictor), gid=f"trigger-{predictor}")
        for c0, x, y in rows:
            ax.annotate(f"{c0:g}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7,
                        color=COLORS.get(predictor, style.NEUTRAL))
    if "periodic" in data:
        _, x, y = data["periodic"][0]
        ax.plot([x], [y], marker="*", markersize=12, linestyle="none", color="black",
                label="periodic (every T0)", gid="periodic")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("messages per robot per second")
    ax.set_ylabel("final max formation error")
    ax.legend(loc="best")
    ax.set_title(title or "event-triggered broadcasting: messages against final error (labels: c0)")
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python3 -m cotrack.plot.trigger",
        description="Messages per robot per second against final error over a sweep of c0 (scripts/trigger).",
        epilog="example:\n  scripts/trigger   # writes docs/trigger/trigger.csv and trigger.png",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", help="predictor,c0,final_error,settling_time_s,messages_per_robot_s")
    parser.add_argument("--out", required=True, help="figure file (.png, .svg or .pdf)")
    parser.add_argument("--title")
    args = parser.parse_args(argv)
    try:
        fig = trigger_figure(read_trigger(args.csv), args.title)
    except (OSError, ValueError, KeyError) as e:
        print(f"cotrack.plot.trigger: error: {e}", file=sys.stderr)
        return 2
    with atomic_path(args.out) as tmp:  # nothing half-written
        fig.savefig(tmp, dpi=style.DPI)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
