"""cotrack — distributed formation tracking of unicycle robots, from Python.

    >>> import cotrack
    >>> scenario = cotrack.paper_scenario()
    >>> run = cotrack.simulate(scenario)          # numpy arrays in memory
    >>> run.poses.shape                           # (outputs, N+1, 3), leader first
    >>> report = cotrack.analyze(scenario)        # the keys of `cotrack analyze --json`
    >>> rows = cotrack.sweep(scenario, runs=100, seed=1, initial="random:2")

The API (docs/python.md):

    load_scenario(source, overrides=None) -> Scenario     paper_scenario() -> Scenario
    simulate(scenario, *, lyapunov=False, engine="auto", progress=None) -> Run
    analyze(scenario, *, sweep_period=None, empirical=True) -> dict
    sweep(scenario, *, runs, seed, initial=None, param=None, graph=None, threads=None,
          client=None) -> SweepResult (a numpy structured array)
    fleet(scenario=None, *, robots=None, graph=None, initial=None, seed=1, threads=None,
          record=None) -> FleetRun                         one large run (cotrack fleet)
    InputError                                            bad input, as the CLI says it

Sub-packages:
    cotrack.plot   figures of a Run in memory or of a run folder written by ``cotrack run``
                   (``python3 -m cotrack.plot DIR``).

The names above are loaded lazily (PEP 562): ``import cotrack.plot`` needs only the
standard library (NumPy and Matplotlib come with the first figure), and the C++ extension
``cotrack._core`` is loaded with the first function that needs it. pandas is optional
(``Run.to_frame()``, ``SweepResult.to_frame()``).
"""

import importlib
import pkgutil

# The extension is built into <build>/python/cotrack (scripts/python puts <build>/python on
# the path): a second directory of this package.
__path__ = pkgutil.extend_path(__path__, __name__)

_EXPORTS = {
    "InputError": "_errors",
    "Scenario": "api",
    "Run": "api",
    "SweepResult": "api",
    "FleetRun": "api",
    "load_scenario": "api",
    "paper_scenario": "api",
    "simulate": "api",
    "analyze": "api",
    "sweep": "api",
    "fleet": "api",
}

__all__ = sorted(_EXPORTS) + ["plot"]


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is None:
        if name == "plot":
            return importlib.import_module(f"{__name__}.plot")
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
