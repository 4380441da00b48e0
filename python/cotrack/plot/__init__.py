"""Figures of a cotrack run folder.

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
    # figures
    "formation_figure": "formation",
    "errors_figure": "errors",
    "lyapunov_figure": "lyapunov",
    "sampling_figure": "sampling",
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
