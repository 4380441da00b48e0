"""Figures of a cotrack run: a :class:`cotrack.Run` in memory or a run folder.

    >>> import cotrack, cotrack.plot
    >>> run = cotrack.simulate(cotrack.paper_scenario())
    >>> fig = cotrack.plot.formation(run)        # also errors, lyapunov, sampling, animate

Each figure is a function returning a :class:`matplotlib.figure.Figure` (no pyplot,
no global state); the command line ``python3 -m cotrack.plot DIR`` renders them all.

    >>> from cotrack.plot import load_run, formation_figure, save_figure
    >>> run = load_run("out/paper")
    >>> fig = formation_figure(run)
    >>> save_figure(fig, "out/paper/formation", formats=("png", "svg"))

The names below are loaded lazily (PEP 562) so that ``import cotrack.plot`` works,
and the command line can report missing packages, without Matplotlib installed.
"""

import importlib

# public name -> defining submodule
_EXPORTS = {
    # reading a run folder
    "RunData": "runio",
    "SamplingSweep": "runio",
    "RunDataError": "runio",
    "load_run": "runio",
    "load_sampling": "runio",
    # figures by short names: a Run in memory, a RunData or a run folder
    "formation": "figures",
    "errors": "figures",
    "lyapunov": "figures",
    "sampling": "figures",
    "animate": "figures",
    "overlay": "overlay",
    "run_data": "runio",
    "sampling_data": "runio",
    # figures of a RunData
    "formation_figure": "fig_formation",
    "errors_figure": "fig_errors",
    "lyapunov_figure": "fig_lyapunov",
    "sampling_figure": "fig_sampling",
    "write_formation_gif": "animation",
    # styling and output
    "robot_color": "style",
    "run_title": "style",
    "save_figure": "output",
    # the command line
    "main": "cli",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
