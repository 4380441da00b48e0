"""The fleet animation: robots as triangles with trails, the leader and its path.

Written as an animated GIF with Pillow, at most ``max_seconds`` long and ``max_bytes``
big, and always ``MIN_WIDTH_PX`` (800) pixels wide or more: frames are subsampled from the
output times and drawn once onto a fixed palette of the figures' colours (so a robot keeps
its exact colour); if the file comes out too big it is encoded again with fewer colours
(down to 16), then fewer frames — never fewer pixels.
"""

import os

import matplotlib as mpl
import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from cotrack.plot import style
from cotrack.plot.fig_formation import formation_order, marker_length, triangle
from cotrack.plot.output import atomic_path

MAX_SECONDS = 15.0
MAX_BYTES = 2_000_000  # "2 MB" read strictly (decimal)
MIN_WIDTH_PX = 800
GIF_FIGSIZE = (8.0, 6.6)  # inches; at GIF_DPI 800 x 660 pixels
GIF_DPI = 100
COLOURS = (64, 32, 16)  # palette sizes tried in turn before dropping frames


def fixed_palette(colours):
    """A Pillow palette image of at most ``colours`` entries holding the figures' exact
    colours (white, black, the greys, Okabe–Ito) and, room permitting, their blends with
    white (faint lines, anti-aliased edges): frames mapped onto it without dithering keep
    every robot's colour exact, and compress far better than an adaptive palette."""
    from PIL import Image
    from matplotlib.colors import to_rgb

    base = ["#ffffff", "#000000", style.NEUTRAL, style.FORMATION_EDGE, "#cccccc", "#999999",
            *style.OKABE_ITO.values()]
    rgb = [tuple(int(round(255 * c)) for c in to_rgb(h)) for h in dict.fromkeys(base)]
    tints = []
    for weight in (0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875):
        for h in style.OKABE_ITO.values():
            c = to_rgb(h)
            tints.append(tuple(int(round(255 * (weight * x + (1 - weight)))) for x in c))
        tints.extend(tuple(int(round(255 * (1 - weight * (1 - g)))) for _ in range(3))
                     for g in (0.0, 0.5))
    entries = list(dict.fromkeys(rgb + tints))[:colours]
    flat = [v for c in entries for v in c]
    image = Image.new("P", (1, 1))
    image.putpalette(flat + flat[:3] * (256 - len(entries)))
    return image


def _on_palette(image, colours):
    from PIL import Image
    return image.convert("RGB").quantize(palette=fixed_palette(colours), dither=Image.Dither.NONE)


def default_trail_seconds(run):
    """Half a turn of the leader (if it turns), else 15 % of the run."""
    duration = float(run.times[-1] - run.times[0])
    turn_rate = float(np.nanmean(np.abs(run.inputs[:, 0, 1])))
    if turn_rate > 1e-6:
        return min(np.pi / turn_rate, duration)
    return max(0.15 * duration, 1e-9)


def frame_indices(count, frames):
    """``frames`` output-time indices evenly spread over 0..count-1 (both ends kept)."""
    frames = max(2, min(int(frames), count))
    return np.unique(np.round(np.linspace(0, count - 1, frames)).astype(int))


@style.styled
def animation_frames(run, frames=200, trail_seconds=None, figsize=GIF_FIGSIZE, title=None):
    """(fig, update, indices): the fleet Figure, ``update(j)`` drawing output time j on it,
    and the output-time indices of the frames (at most ``frames``)."""
    idx = frame_indices(len(run.times), frames)
    t = run.times
    if trail_seconds is None:
        trail_seconds = default_trail_seconds(run)
    n = run.num_followers
    fig = Figure(figsize=figsize, layout="constrained")
    ax = fig.add_subplot()
    everything = run.poses[:, :, :2].reshape(-1, 2)
    everything = everything[np.all(np.isfinite(everything), axis=1)]
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    pad = 0.06 * np.max(hi - lo) + 0.3
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal", adjustable="box")
    ax.grid(False)  # dithered grid lines only add noise (and bytes) to a GIF
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title if title is not None else style.run_title(run), fontsize=9.5)

    # the leader's whole path, faint and solid (a dotted line dithers badly), as a backdrop
    ax.plot(run.leader_xy[:, 0], run.leader_xy[:, 1], color=style.LEADER_COLOR,
            linestyle="-", linewidth=0.6, alpha=0.25, zorder=1)
    trails = []
    for robot in range(n + 1):
        ls = style.LEADER_LINESTYLE if robot == 0 else "-"
        (line,) = ax.plot([], [], color=style.robot_color(robot), linestyle=ls,
                          linewidth=1.8 if robot == 0 else 1.2,
                          zorder=2.6 if robot == 0 else 2,
                          label=style.robot_label(robot))
        trails.append(line)
    (centroid,) = ax.plot([], [], color=style.CENTROID_COLOR, linewidth=1.6, zorder=2.4,
                          label="centroid")
    length = 1.4 * marker_length(everything)  # a small GIF needs bigger robots
    order = formation_order(n, run.offsets)
    polygon = Polygon(run.poses[0, order, :2], closed=True, fill=False,
                      edgecolor=style.FORMATION_EDGE, linestyle="--", linewidth=0.9, zorder=3)
    ax.add_patch(polygon)
    robots = []
    for robot in range(n + 1):
        x, y, th = run.poses[0, robot]
        patch = Polygon(triangle(x, y, th, length), closed=True,
                        facecolor=style.robot_color(robot), edgecolor="black", linewidth=0.5,
                        zorder=5)
        ax.add_patch(patch)
        robots.append(patch)
    clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, ha="left", va="top",
                    fontsize=9, bbox={"boxstyle": "round,pad=0.25", "facecolor": "white",
                                      "edgecolor": "#cccccc", "alpha": 0.85})
    ax.legend(loc="lower right", fontsize=7, ncol=2)
    centroid_xy = run.centroid_xy

    def update(j):
        start = int(np.searchsorted(t, t[j] - trail_seconds))
        for robot in range(n + 1):
            xy = run.poses[start:j + 1, robot, :2]
            trails[robot].set_data(xy[:, 0], xy[:, 1])
            x, y, th = run.poses[j, robot]
            robots[robot].set_xy(triangle(x, y, th, length))
        c = centroid_xy[start:j + 1]
        centroid.set_data(c[:, 0], c[:, 1])
        polygon.set_xy(run.poses[j, order, :2])
        clock.set_text(f"t = {t[j]:6.2f} s")
        return trails + robots + [centroid, polygon, clock]

    update(idx[0])
    return fig, update, idx


def formation_animation(run, frames=200, fps=20, **kwargs):
    """A FuncAnimation of the fleet (for interactive use or ``anim.save``)."""
    fig, update, idx = animation_frames(run, frames=frames, **kwargs)
    return FuncAnimation(fig, update, frames=list(idx), interval=1000.0 / fps, blit=False,
                         repeat=False, cache_frame_data=False)


def render_frames(run, frames, dpi=GIF_DPI, figsize=GIF_FIGSIZE, colours=COLOURS[0]):
    """The animation's frames as Pillow palette images (``colours`` each), drawn once."""
    from PIL import Image

    fig, update, idx = animation_frames(run, frames=frames, figsize=figsize)
    canvas = FigureCanvasAgg(fig)
    images = []
    with mpl.rc_context(style.RC):
        fig.set_dpi(dpi)
        # lay the figure out once: the axes limits are fixed, so the layout is too
        fig.draw_without_rendering()
        fig.set_layout_engine("none")
        for j in idx:
            update(j)
            canvas.draw()
            rgb = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(),
                                   "raw", "RGBA", 0, 1).convert("RGB")
            images.append(_on_palette(rgb, colours))
    return images


def _encode(images, path, fps, colours):
    first, *rest = [im if colours >= COLOURS[0] else _on_palette(im, colours) for im in images]
    first.save(path, format="GIF", save_all=True, append_images=rest, loop=0,
               duration=int(round(1000.0 / fps)), optimize=False)


def write_formation_gif(run, path, max_seconds=MAX_SECONDS, max_bytes=MAX_BYTES, fps=20,
                        dpi=GIF_DPI, frames=160, min_width_px=MIN_WIDTH_PX):
    """Write the animation to ``path`` (GIF); return the path.

    ``frames`` is capped at ``fps * max_seconds``.  The width is at least ``min_width_px``
    (``dpi`` is raised if the figure would be narrower).  While the file exceeds
    ``max_bytes`` it is encoded again with fewer colours (COLOURS), then with every other
    frame (the frame rate halved with them, so the animation keeps its length).
    """
    frames = int(min(frames, np.floor(fps * max_seconds)))
    dpi = max(dpi, int(np.ceil(min_width_px / GIF_FIGSIZE[0])))
    images = render_frames(run, frames, dpi=dpi)
    size = None
    colour_steps = COLOURS
    while True:
        for colours in colour_steps:
            try:
                with atomic_path(path) as tmp:
                    _encode(images, tmp, fps, colours)
                    size = os.path.getsize(tmp)
                    if size > max_bytes:
                        raise _TooBig()  # atomic_path drops the temporary file
                return path
            except _TooBig:
                pass
        if len(images) <= 2:
            break
        # every other frame, the last kept; half the rate keeps the length
        images = images[::-2][::-1]
        fps = fps / 2.0
        colour_steps = COLOURS[-1:]
    raise RuntimeError(
        f"{path}: could not fit the animation in {max_bytes} bytes (last try: {size})")


class _TooBig(Exception):
    pass
