"""The figures by short names, each drawing a :class:`cotrack.Run` in memory, a RunData or
a run folder written by ``cotrack run`` (the same figures as ``python3 -m cotrack.plot``):

    formation(run, ax=None)   paths and the fleet at six instants (the paper's Fig. 2)
    errors(run)               ex, ey, eθ of every follower and the max error (Fig. 3)
    lyapunov(run)             V0, W1, Ω and the K-exponential envelope (simulate(lyapunov=True))
    sampling(sweep, run=None) final error against T0 (analyze(..., sweep_period=...))
    animate(run, path=None)   the fleet moving: a FuncAnimation, or a GIF written to path

Each returns a matplotlib Figure (``formation`` with ``ax`` draws into those axes and
returns them), or for ``animate(run, path)`` the path written.
"""

from . import style
from .animation import formation_animation, write_formation_gif
from .fig_errors import errors_figure
from .fig_formation import draw_formation, formation_figure
from .fig_lyapunov import lyapunov_figure
from .runio import run_data, sampling_data
from .fig_sampling import sampling_figure


def formation(run, ax=None, **kwargs):
    """The formation figure; with ``ax``, drawn into those axes (returned)."""
    data = run_data(run)
    if ax is None:
        return formation_figure(data, **kwargs)
    return style.styled(draw_formation)(ax, data, **kwargs)


def errors(run, **kwargs):
    """The error figure."""
    return errors_figure(run_data(run), **kwargs)


def lyapunov(run, **kwargs):
    """The Lyapunov figure (the run must have its Lyapunov functions)."""
    return lyapunov_figure(run_data(run), **kwargs)


def sampling(sweep, run=None, **kwargs):
    """The sampling figure of a period sweep (``run`` only gives the title's gains)."""
    return sampling_figure(sampling_data(sweep), run=None if run is None else run_data(run), **kwargs)


def animate(run, path=None, **kwargs):
    """A FuncAnimation of the fleet, or with ``path`` a GIF written there (its path)."""
    data = run_data(run)
    if path is None:
        return formation_animation(data, **kwargs)
    return write_formation_gif(data, path, **kwargs)


__all__ = ["formation", "errors", "lyapunov", "sampling", "animate"]
