"""The formation figure: paths in the plane and the fleet at a few instants.

Mirrors the paper's Fig. 2 — leader path red dotted, path of the followers' centroid
cyan solid — and adds each robot as an oriented triangle at several instants, the
formation polygon joining the followers at those instants and the start poses.

It stays readable for runs of many laps: the followers' paths are coloured by time (a
colour bar under the axes), a path the leader retraces is drawn once (a dotted line
drawn over itself looks solid, unlike its legend), the instants are moved off the even
spacing where their robots would sit on an earlier instant's (see snapshot_indices), and
each instant's time and the last instant's robot numbers are written beside the markers.

Artists carry a gid so tests (and users) can find them:
    'leader-path', 'centroid-path', 'trail-<i>' (LineCollection), 'robot-<i>-<k>' (Polygon,
    robot i at instant k), 'formation-<k>' (Polygon), 'time-<k>', 'label-<i>',
    'start-poses', 'time-colorbar' (the colour bar's axes); from summary.json's `bodies`
    (docs/outputs.md), 'close-<k>' (the k-th close approach: a segment joining the two robots
    where they come closest) and 'arena' (Rectangle).
"""

import numpy as np
from matplotlib.collections import LineCollection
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


TRAIL_CMAP = "cividis"  # sequential, colour-blind safe; distinct from the robots' colours


def snapshot_indices(times, poses, instants=6, length=None, clearance=1.3):
    """Indices of about ``instants`` output times from the first to the last at which no
    robot's body overlaps a body of another chosen instant.

    Each instant is sought nearest its evenly spaced time (the first and the last are kept):
    a candidate is taken when every robot is at least ``clearance`` body lengths from every
    robot of the instants already taken.  On a run of several laps, where the fleet passes
    the same places again, this moves an instant along the lap (or drops it if none fits).
    """
    count = len(times)
    ideal = instant_indices(times, instants)
    if count == 0 or len(ideal) <= 2:
        return ideal
    xy = np.asarray(poses)[:, :, :2]
    if length is None:
        length = marker_length(xy)
    gap = clearance * length

    def clear(j, taken):
        if not taken:
            return True
        here = xy[j][np.all(np.isfinite(xy[j]), axis=1)]
        there = np.concatenate([xy[k] for k in taken])
        there = there[np.all(np.isfinite(there), axis=1)]
        if len(here) == 0 or len(there) == 0:
            return True
        d = np.linalg.norm(here[:, None, :] - there[None, :, :], axis=2)
        return bool(d.min() >= gap)

    taken = [int(ideal[0]), int(ideal[-1])]
    if not clear(taken[1], [taken[0]]):
        taken = [taken[0]]
        for j in range(count - 1, 0, -1):  # the end as late as it can be
            if clear(j, taken):
                taken.append(j)
                break
    half = max(1, (count - 1) // (2 * max(1, len(ideal) - 1)))
    for target in ideal[1:-1]:
        # nearest first: target, target±1, ... within half a spacing
        for step in range(half + 1):
            found = None
            for j in (target - step, target + step):
                if 0 < j < count - 1 and j not in taken and clear(j, taken):
                    found = j
                    break
            if found is not None:
                taken.append(found)
                break
    return np.array(sorted(taken), dtype=int)


def drawn_once(xy, tolerance):
    """A copy of the path ``xy`` (T, 2) with NaN where it retraces an earlier part of
    itself (within ``tolerance``): the leader's circle of several laps becomes one lap."""
    xy = np.asarray(xy, dtype=float)
    out = xy.copy()
    if len(xy) < 3 or not tolerance > 0:
        return out
    # the path travelled up to each point: a point retraces when it is near a point at
    # least 4 tolerances of path behind it
    step = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    step[~np.isfinite(step)] = 0.0
    along = np.concatenate([[0.0], np.cumsum(step)])
    cells = {}
    for i, (x, y) in enumerate(xy):
        if not (np.isfinite(x) and np.isfinite(y)):
            continue
        cx, cy = int(np.floor(x / tolerance)), int(np.floor(y / tolerance))
        seen = False
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                first = cells.get((cx + dx, cy + dy))
                if first is not None and along[i] - along[first] > 4 * tolerance:
                    seen = True
                    break
            if seen:
                break
        if seen:
            out[i] = np.nan
        cells.setdefault((cx, cy), i)
    # keep isolated drawn points from making specks, and a one-point gap from joining
    return out


def time_coloured(ax, xy, t, norm, gid, linewidth=0.9, alpha=0.85, zorder=1):
    """A LineCollection of the path ``xy`` (T, 2), each segment coloured by its time."""
    xy = np.asarray(xy, dtype=float)
    segments = np.stack([xy[:-1], xy[1:]], axis=1)
    keep = np.all(np.isfinite(segments), axis=(1, 2))
    lc = LineCollection(segments[keep], cmap=TRAIL_CMAP, norm=norm, linewidths=linewidth,
                        alpha=alpha, zorder=zorder, gid=gid, capstyle="round")
    lc.set_array(0.5 * (t[:-1] + t[1:])[keep])
    ax.add_collection(lc)
    return lc


@style.styled
def formation_figure(run, instants=6, figsize=(8.6, 7.4), title=None, trails=True):
    """Formation figure of a RunData: paths, fleet at about ``instants`` times.

    ``instants`` is a count (start and end included; the times are moved where bodies
    would overlap, see snapshot_indices) or a sequence of output-time indices, kept as given.
    """
    fig = Figure(figsize=figsize, layout="constrained")
    draw_formation(fig.add_subplot(), run, instants=instants, title=title, trails=trails)
    return fig


def _beside(ax, xy, away, text, gid, fontsize=7.5, color=style.NEUTRAL, distance=11):
    """Text beside the marker at ``xy``, pushed ``distance`` points along ``away``."""
    direction = np.asarray(away, dtype=float)
    norm = np.linalg.norm(direction)
    direction = direction / norm if norm > 0 else np.array([1.0, 0.0])
    offset = distance * direction
    ha = "left" if direction[0] > 0.3 else "right" if direction[0] < -0.3 else "center"
    va = "bottom" if direction[1] > 0.3 else "top" if direction[1] < -0.3 else "center"
    return ax.annotate(text, tuple(xy), xytext=tuple(offset), textcoords="offset points",
                       ha=ha, va=va, fontsize=fontsize, color=color, zorder=7, gid=gid,
                       bbox={"boxstyle": "round,pad=0.12", "facecolor": "white",
                             "edgecolor": "none", "alpha": 0.75})


def draw_formation(ax, run, instants=6, title=None, trails=True):
    """Draw the formation figure of a RunData into the Matplotlib axes ``ax``."""
    from matplotlib.colors import Normalize

    n = run.num_followers
    leader = run.leader_xy
    centroid = run.centroid_xy
    followers = run.followers_xy
    t = np.asarray(run.times, dtype=float)
    length = marker_length(run.poses[:, :, :2])
    extra_handles = []

    norm = Normalize(vmin=float(t[0]), vmax=float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0)
    if trails:
        trail = None
        for i in range(1, n + 1):
            trail = time_coloured(ax, followers[:, i - 1], t, norm, gid=f"trail-{i}")
        import matplotlib as mpl
        cmap = mpl.colormaps[TRAIL_CMAP]
        extra_handles.append(Line2D([], [], color=cmap(0.55), linewidth=0.9,
                                    label="followers' paths (colour: time)"))
        cbar = ax.figure.colorbar(trail, ax=ax, location="bottom", shrink=0.6, aspect=40,
                                  pad=0.02)
        cbar.set_label("t (s), followers' paths")
        cbar.ax.set_gid("time-colorbar")
    leader_drawn = drawn_once(leader, tolerance=0.6 * length)
    ax.plot(leader_drawn[:, 0], leader_drawn[:, 1], color=style.LEADER_COLOR,
            linestyle=style.LEADER_LINESTYLE, linewidth=1.8, label="leader path",
            gid="leader-path", zorder=3)
    ax.plot(centroid[:, 0], centroid[:, 1], color=style.CENTROID_COLOR, linestyle="-",
            linewidth=1.4, label="followers' centroid", gid="centroid-path", zorder=2)

    if np.ndim(instants) == 0:
        idx = snapshot_indices(t, run.poses, instants, length=length)
    else:
        idx = np.asarray(instants, dtype=int)
    order = formation_order(n, run.offsets)
    middle = np.nanmean(run.poses[:, :, :2].reshape(-1, 2), axis=0)
    for k, j in enumerate(idx):
        corners = run.poses[j, order, :2]
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor=style.FORMATION_EDGE,
                             linestyle="--", linewidth=0.9, gid=f"formation-{k}", zorder=4))
        for robot in range(n + 1):
            x, y, theta = run.poses[j, robot]
            ax.add_patch(Polygon(triangle(x, y, theta, length), closed=True,
                                 facecolor=style.robot_color(robot), edgecolor="black",
                                 linewidth=0.5, gid=f"robot-{robot}-{k}", zorder=6))
        # the time beside the leader, on the side away from the fleet at that instant
        lead = run.poses[j, 0, :2]
        fleet = np.nanmean(run.poses[j, 1:, :2], axis=0)
        away = lead - fleet
        if not np.all(np.isfinite(away)) or np.linalg.norm(away) < 1e-9:
            away = lead - middle
        _beside(ax, lead, away, f"t = {t[j]:.3g} s", gid=f"time-{k}")
    if len(idx):
        # which robot is which, beside each at the last instant (away from the fleet's centre)
        j = idx[-1]
        fleet = np.nanmean(run.poses[j, :, :2], axis=0)
        for robot in range(1, n + 1):
            xy = run.poses[j, robot, :2]
            _beside(ax, xy, xy - fleet, str(robot), gid=f"label-{robot}", fontsize=7,
                    color="black", distance=7)

    start = run.poses[0, :, :2]
    ax.plot(start[:, 0], start[:, 1], linestyle="none", marker="o", markersize=10,
            markerfacecolor="none", markeredgecolor="black", markeredgewidth=0.8,
            label="start poses", gid="start-poses", zorder=5)

    body_handles = mark_bodies(ax, run)

    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title if title is not None else style.run_title(run))
    handles, _ = ax.get_legend_handles_labels()
    handles.extend(extra_handles)
    handles.append(Line2D([], [], color=style.FORMATION_EDGE, linestyle="--", linewidth=0.9,
                          label="formation polygon"))
    handles.extend(body_handles)
    handles.extend(robot_legend_handles(n))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0)
    return ax
