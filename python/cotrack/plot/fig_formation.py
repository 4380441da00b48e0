"""The formation figure: paths in the plane and the fleet at a few instants.

Mirrors the paper's Fig. 2 — leader path red dotted, path of the followers' centroid
cyan solid — and adds each robot as an oriented triangle at several instants, the
formation polygon joining the followers at those instants and the start poses.

Artists carry a gid so tests (and users) can find them:
    'leader-path', 'centroid-path', 'trail-<i>', 'robot-<i>-<k>' (Polygon, robot i at
    instant k), 'formation-<k>' (Polygon), 'start-poses'; from summary.json's `bodies`
    (docs/outputs.md), 'close-<k>' (the k-th close approach: a segment joining the two robots
    where they come closest) and 'arena' (Rectangle).
"""

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon, Rectangle

from cotrack.plot import style


def instant_indices(times, instants=6):
    """Indices of ``instants`` output times evenly spaced from the first to the last."""
    count = len(times)
    if count == 0:
        return np.array([], dtype=int)
    idx = np.unique(np.round(np.linspace(0, count - 1, max(1, int(instants)))).astype(int))
    return idx


def triangle(x, y, theta, length):
    """Vertices (3, 2) of an isosceles triangle centred on (x, y), nose along theta."""
    local = np.array([[2.0 / 3.0, 0.0], [-1.0 / 3.0, 0.32], [-1.0 / 3.0, -0.32]]) * length
    c, s = np.cos(theta), np.sin(theta)
    rot = np.array([[c, -s], [s, c]])
    return local @ rot.T + np.array([x, y])


def formation_order(num_followers, offsets=None):
    """Follower ids (1..N) in the order the formation polygon visits them.

    With the offsets known, the followers go round their mean by angle (a simple polygon
    for any convex pattern); otherwise in id order.
    """
    ids = np.arange(1, num_followers + 1)
    if offsets is None or len(offsets) != num_followers:
        return ids
    rel = np.asarray(offsets, dtype=float) - np.mean(offsets, axis=0)
    return ids[np.argsort(np.arctan2(rel[:, 1], rel[:, 0]), kind="stable")]


def marker_length(points):
    """A triangle length readable at the scale of ``points`` (…, 2)."""
    pts = np.asarray(points).reshape(-1, 2)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) == 0:
        return 0.3
    extent = float(np.max(np.ptp(pts, axis=0)))
    return max(0.035 * extent, 1e-3)


def robot_legend_handles(num_followers):
    """Legend proxies (not added to any Axes): one triangle per robot."""
    handles = []
    for robot in range(num_followers + 1):
        handles.append(Line2D([], [], linestyle="none", marker=(3, 0, -90), markersize=8,
                              markerfacecolor=style.robot_color(robot),
                              markeredgecolor="black", markeredgewidth=0.5,
                              label=style.robot_label(robot)))
    return handles


CLOSE_COLOR = "#d62728"


def mark_bodies(ax, run, max_marked=50):
    """Close approaches and the arena of summary.json's `bodies`, if the run has them.

    Each close approach is drawn as a red segment between the two robots at the output time
    nearest its closest instant, with a cross at its middle. Returns legend handles.
    """
    bodies = (run.summary or {}).get("bodies") or {}
    handles = []
    arena = bodies.get("arena")
    if arena:
        (x0, x1), (y0, y1) = arena["x"], arena["y"]
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor=style.NEUTRAL,
                               linestyle=":", linewidth=1.0, gid="arena", zorder=1))
        handles.append(Line2D([], [], color=style.NEUTRAL, linestyle=":", label="arena"))
    approaches = ((bodies.get("close_approaches") or {}).get("list")) or []
    times = np.asarray(run.times, dtype=float)
    for k, c in enumerate(approaches[:max_marked]):
        i, j = c["pair"]
        if len(times) == 0 or not (1 <= i <= run.num_followers and 1 <= j <= run.num_followers):
            continue
        at = int(np.argmin(np.abs(times - float(c["min_at_s"]))))
        a, b = run.poses[at, i, :2], run.poses[at, j, :2]
        ax.plot([a[0], b[0]], [a[1], b[1]], color=CLOSE_COLOR, linewidth=1.6, marker="x",
                markevery=[0, 1], markersize=6, gid=f"close-{k}", zorder=8)
    if approaches:
        radius = bodies.get("safety_radius_m")
        label = f"close approach (< 2 × {radius:g} m)" if radius is not None else "close approach"
        if len(approaches) > max_marked:
            label += f", first {max_marked} of {len(approaches)}"
        handles.append(Line2D([], [], color=CLOSE_COLOR, marker="x", linewidth=1.6, label=label))
    return handles


@style.styled
def formation_figure(run, instants=6, figsize=(8.0, 6.2), title=None, trails=True):
    """Formation figure of a RunData: paths, fleet at ``instants`` evenly spaced times.

    ``instants`` is a count (start and end included) or a sequence of output-time indices.
    """
    fig = Figure(figsize=figsize, layout="constrained")
    draw_formation(fig.add_subplot(), run, instants=instants, title=title, trails=trails)
    return fig


def draw_formation(ax, run, instants=6, title=None, trails=True):
    """Draw the formation figure of a RunData into the Matplotlib axes ``ax``."""
    n = run.num_followers
    leader = run.leader_xy
    centroid = run.centroid_xy
    followers = run.followers_xy

    if trails:
        for i in range(1, n + 1):
            ax.plot(followers[:, i - 1, 0], followers[:, i - 1, 1], color=style.robot_color(i),
                    linewidth=0.6, alpha=0.3, gid=f"trail-{i}", zorder=1)
    ax.plot(leader[:, 0], leader[:, 1], color=style.LEADER_COLOR,
            linestyle=style.LEADER_LINESTYLE, linewidth=1.8, label="leader path",
            gid="leader-path", zorder=3)
    ax.plot(centroid[:, 0], centroid[:, 1], color=style.CENTROID_COLOR, linestyle="-",
            linewidth=1.4, label="followers' centroid", gid="centroid-path", zorder=2)

    if np.ndim(instants) == 0:
        idx = instant_indices(run.times, instants)
    else:
        idx = np.asarray(instants, dtype=int)
    length = marker_length(run.poses[:, :, :2])
    order = formation_order(n, run.offsets)
    for k, j in enumerate(idx):
        corners = run.poses[j, order, :2]
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor=style.FORMATION_EDGE,
                             linestyle="--", linewidth=0.9, gid=f"formation-{k}", zorder=4))
        for robot in range(n + 1):
            x, y, theta = run.poses[j, robot]
            ax.add_patch(Polygon(triangle(x, y, theta, length), closed=True,
                                 facecolor=style.robot_color(robot), edgecolor="black",
                                 linewidth=0.5, gid=f"robot-{robot}-{k}", zorder=6))
        # the time, by the leader (whose path is the reference every instant sits on)
        ax.annotate(f"t = {run.times[j]:.3g} s", tuple(run.poses[j, 0, :2]), xytext=(7, -7),
                    textcoords="offset points", ha="left", va="top", fontsize=7.5,
                    color=style.NEUTRAL, zorder=7, gid=f"time-{k}",
                    bbox={"boxstyle": "round,pad=0.15", "facecolor": "white",
                          "edgecolor": "none", "alpha": 0.7})

    start = run.poses[0, :, :2]
    ax.plot(start[:, 0], start[:, 1], linestyle="none", marker="o", markersize=10,
            markerfacecolor="none", markeredgecolor="black", markeredgewidth=0.8,
            label="start poses", gid="start-poses", zorder=5)

    body_handles = mark_bodies(ax, run)

    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title if title is not None else style.run_title(run))
    handles, _ = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], color=style.FORMATION_EDGE, linestyle="--", linewidth=0.9,
                          label="formation polygon"))
    handles.extend(body_handles)
    handles.extend(robot_legend_handles(n))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0)
    return ax
