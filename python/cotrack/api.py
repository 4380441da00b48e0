"""The functions of ``import cotrack`` (docs/python.md), over the C++ extension cotrack._core.

Every function goes through the library functions the command line calls, so a result is
the command line's, bit for bit: ``simulate`` is ``cotrack run`` (trajectory.csv,
errors.csv, lyapunov.csv and summary.json as arrays and a dict), ``analyze`` is
``cotrack analyze --json``, ``sweep`` is ``cotrack sweep``'s CSV as a structured array.
Bad input raises :class:`cotrack.InputError` with the command line's message.
"""

import json
import math
import numbers
import os

import numpy as np

from . import _core
from ._errors import InputError

__all__ = ["Scenario", "Run", "FleetRun", "SweepResult", "load_scenario", "paper_scenario", "simulate",
           "analyze", "sweep", "fleet", "InputError"]

ENGINES = ("auto", "general", "fleet")


# ---------------------------------------------------------------------------- scenarios


def _override_value(value):
    """A Python value as the VALUE of ``--set KEY=VALUE`` (parsed as YAML by the loader)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # the shortest text that reads back to the same double
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)  # JSON is YAML
    if isinstance(value, np.ndarray):
        return json.dumps(value.tolist())
    raise TypeError(f"override value {value!r}: expected a number, a string, a bool, a list or a dict")


def _override_texts(overrides):
    """{"controller.period": 0.1} or ["controller.period=0.1"] -> ["controller.period=0.1"]."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        return [overrides]
    if isinstance(overrides, dict):
        return [f"{key}={_override_value(value)}" for key, value in overrides.items()]
    texts = list(overrides)
    for text in texts:
        if not isinstance(text, str):
            raise TypeError(f"override {text!r}: expected 'KEY=VALUE' or a dict")
    return texts


class Scenario:
    """A loaded and validated scenario (docs/scenario-format.md).

    Made by :func:`load_scenario` or :func:`paper_scenario`. It keeps the document it came
    from and its overrides, so it can be written back (:meth:`to_yaml`), varied
    (:meth:`with_overrides`) and sent to other processes (it pickles as text).

    Attributes: ``name``, ``source`` (the file, or "<text>", "<dict>", "<embedded paper
    scenario>"), ``overrides`` (the "KEY=VALUE" strings applied), ``num_robots``,
    ``robot_ids`` (0, the leader, then the robots in file order), ``offsets`` (N, 2),
    ``initial_poses`` (N+1, 3), ``law``, ``kv``, ``komega``, ``period_s``, ``t_final_s``,
    ``output_period_s``.
    """

    def __init__(self, text, source, overrides=()):
        self._text = text
        self.source = source
        self.overrides = tuple(overrides)
        self._core = _core.load(text, source, list(self.overrides))

    # the C++ scenario's facts
    name = property(lambda self: self._core.name, doc="The scenario's name.")
    num_robots = property(lambda self: self._core.num_robots, doc="N, the robots that follow the leader.")
    robot_ids = property(lambda self: np.asarray(self._core.robot_ids, dtype=int),
                         doc="0 (the leader), then the robots' ids in file order: the order of every array.")
    offsets = property(lambda self: np.asarray(self._core.offsets, dtype=float).reshape(-1, 2),
                       doc="(N, 2) the formation offsets (p^x, p^y) of Remark 1.")
    initial_poses = property(lambda self: np.asarray(self._core.initial_poses, dtype=float),
                             doc="(N+1, 3) the initial world poses, leader first.")
    law = property(lambda self: self._core.law, doc="controller.law: continuous, sampled, naive-hold, kanayama.")
    kv = property(lambda self: self._core.kv, doc="The gain kv of (cont-00)/(cont-000).")
    komega = property(lambda self: self._core.komega, doc="The gain kω of (cont-00)/(cont-000).")
    period_s = property(lambda self: self._core.period_s, doc="T0, the sampling period, s.")
    t_final_s = property(lambda self: self._core.t_final_s, doc="The horizon, s.")
    output_period_s = property(lambda self: self._core.output_period_s, doc="The output period, s.")

    def with_overrides(self, overrides):
        """A new scenario: this one with further overrides, e.g. ``{"controller.period": 0.1}``
        (any key ``cotrack run --set`` accepts; InputError as the CLI's ``--set``)."""
        return Scenario(self._text, self.source, self.overrides + tuple(_override_texts(overrides)))

    def to_yaml(self):
        """The scenario as a YAML document (its overrides applied; comments are not kept):
        ``load_scenario(s.to_yaml())`` runs exactly as ``s``."""
        return _core.scenario_yaml(self._text, self.source, list(self.overrides))

    def _load(self, require_spanning_tree):
        return _core.load(self._text, self.source, list(self.overrides), require_spanning_tree)

    def __reduce__(self):
        return (Scenario, (self._text, self.source, self.overrides))

    def __repr__(self):
        return (f"<cotrack.Scenario {self.name!r}: {self.num_robots} robots, {self.law} law, "
                f"t_final = {self.t_final_s:g} s, from {self.source}"
                + (f" with {', '.join(self.overrides)}" if self.overrides else "") + ">")


def _looks_like_yaml(text):
    return "\n" in text or text.lstrip().startswith("{") or ": " in text


def load_scenario(source, overrides=None):
    """Load and validate a scenario, as ``cotrack run`` does.

    ``source`` is a path (str or os.PathLike), YAML text, a dict (the YAML document as
    Python values), or a :class:`Scenario`. ``overrides`` is a dict such as
    ``{"controller.period": 0.1, "controller.law": "continuous"}`` or a list of
    ``"KEY=VALUE"`` strings: the keys of ``cotrack run --set``.

    Raises :class:`cotrack.InputError` carrying the file, line and key and the CLI's
    message for anything the CLI refuses.
    """
    extra = _override_texts(overrides)
    if isinstance(source, Scenario):
        return source.with_overrides(extra)
    if isinstance(source, dict):
        return Scenario(json.dumps(source), "<dict>", extra)
    if isinstance(source, os.PathLike) or (isinstance(source, str) and not _looks_like_yaml(source)):
        path = os.fspath(source)
        return Scenario(_core.read_scenario_file(path), path, extra)
    if isinstance(source, str):
        return Scenario(source, "<text>", extra)
    raise TypeError(f"load_scenario: expected a path, YAML text, a dict or a Scenario, got {type(source).__name__}")


def paper_scenario(overrides=None):
    """The paper's numerical example (scenarios/paper.yaml, embedded in the library): what
    ``cotrack run`` runs with no scenario file."""
    return Scenario(_core.paper_yaml, _core.paper_source, _override_texts(overrides))


def _scenario(scenario):
    return scenario if isinstance(scenario, Scenario) else load_scenario(scenario)


# ---------------------------------------------------------------------------- runs


class Run:
    """One simulated run, in memory: what ``cotrack run --out DIR`` writes to DIR.

    With n output times and N followers (index 0 is the leader, then the robots in file
    order; ``robot_ids`` names them):

    t           (n,)          output times, s
    poses       (n, N+1, 3)   world poses x, y, θ (θ unwrapped), leader first  [trajectory.csv]
    inputs      (n, N+1, 2)   (v, ω) applied from t on                         [trajectory.csv]
    commanded   (n, N+1, 2)   (v, ω) the laws command (before a drive saturates them; without
                              a drive they are the inputs, and this is the inputs array itself)
    errors      (n, N, 3)     (ex, ey, eθ)                                     [errors.csv]
    bar_errors  (n, N, 3)     (x̄, ȳ, θ̄), the (error-sys) coordinates          [errors.csv]
    summary     dict          summary.json
    lyapunov    dict of (m,) arrays t, V0, V1, W1, W3, Omega, norm, kexp_bound
                (lyapunov.csv), with ``lyapunov=True`` when the constants exist; else None
    engine      "general" or "fleet": the engine that ran it, and ``engine_why``, never
                empty: why (asked for with ``engine=``, or what ``auto`` found)
    diverged    bool, and ``diverged_at_s``
    notes       what ``cotrack run`` would print as notes and warnings
    """

    def __init__(self, scenario, raw):
        self.scenario = scenario
        self.t = raw["t"]
        self.poses = raw["poses"]
        self.inputs = raw["inputs"]
        self.commanded = raw["commanded"]
        self.errors = raw["errors"]
        self.bar_errors = raw["bar_errors"]
        self.summary = raw["summary"]
        self.lyapunov = raw["lyapunov"]
        self.engine = raw["engine"]
        self.engine_why = raw["engine_why"]
        self.diverged = raw["diverged"]
        self.diverged_at_s = raw["diverged_at_s"]
        self.notes = list(raw["notes"])
        self.robot_ids = scenario.robot_ids
        self.offsets = scenario.offsets

    @property
    def num_followers(self):
        """N, the robots that follow the leader."""
        return self.poses.shape[1] - 1

    def to_frame(self):
        """A pandas DataFrame, one row per output time and robot: the columns of
        trajectory.csv (t, robot, x, y, theta, v, omega) and of errors.csv (ex, ey, etheta,
        xbar, ybar, thetabar; NaN for the leader). Needs pandas (python3-pandas)."""
        try:
            import pandas as pd
        except ImportError as exc:  # the module itself does not need pandas
            raise ImportError("Run.to_frame() needs pandas (Debian: python3-pandas)") from exc
        n, nodes = self.poses.shape[:2]
        leader = np.full((n, 1, 3), np.nan)
        errors = np.concatenate([leader, self.errors], axis=1)
        bars = np.concatenate([leader, self.bar_errors], axis=1)
        columns = {
            "t": np.repeat(self.t, nodes),
            "robot": np.tile(self.robot_ids, n),
        }
        for k, name in enumerate(("x", "y", "theta")):
            columns[name] = self.poses[:, :, k].ravel()
        for k, name in enumerate(("v", "omega")):
            columns[name] = self.inputs[:, :, k].ravel()
        for k, name in enumerate(("ex", "ey", "etheta")):
            columns[name] = errors[:, :, k].ravel()
        for k, name in enumerate(("xbar", "ybar", "thetabar")):
            columns[name] = bars[:, :, k].ravel()
        return pd.DataFrame(columns)

    def __repr__(self):
        return (f"<cotrack.Run {self.summary.get('scenario')!r}: {len(self.t)} outputs, "
                f"{self.num_followers} robots, engine {self.engine}, final max error "
                f"{self.summary.get('final_max_error')!r}{', DIVERGED' if self.diverged else ''}>")


def _engine(engine):
    if engine not in ENGINES:
        raise ValueError(f"engine={engine!r}: expected one of {', '.join(ENGINES)}")
    return engine


def simulate(scenario, *, lyapunov=False, engine="auto", progress=None):
    """Simulate ``scenario`` from t = 0 to t_final: ``cotrack run`` in memory.

    ``scenario``: a :class:`Scenario` (or anything :func:`load_scenario` takes).
    ``lyapunov``: also evaluate the Lyapunov functions and check the paper's claims along
    the run (``cotrack run --lyapunov``). ``engine``: "auto" (the fleet engine where it is
    exact, the general simulator otherwise), "general" or "fleet", as ``cotrack run
    --engine``. ``progress``: called with the fraction done (at most every 20 ms); it may
    raise to stop the run.

    Returns a :class:`Run` whose arrays are the numbers of trajectory.csv, errors.csv and
    lyapunov.csv, and whose ``summary`` is summary.json. A run that diverges is returned
    with its outputs up to the divergence and ``diverged`` set. The GIL is released while it
    runs; Ctrl-C raises KeyboardInterrupt within about 20 ms.
    """
    s = _scenario(scenario)
    raw = _core.simulate(s._core, bool(lyapunov), _engine(engine), progress)
    if raw["notes"]:
        import warnings
        for note in raw["notes"]:
            warnings.warn(f"cotrack: {note}", RuntimeWarning, stacklevel=2)
    return Run(s, raw)


def _period_sweep_text(sweep_period):
    if isinstance(sweep_period, str):
        return sweep_period
    a, b, n = sweep_period
    if not isinstance(n, numbers.Integral):
        raise TypeError(f"sweep_period: N must be an integer, got {n!r}")
    return f"{float(a)!r}:{float(b)!r}:{int(n)}"


def analyze(scenario, *, sweep_period=None, empirical=True, progress=None):
    """The paper's assumptions and certificates for ``scenario``: ``cotrack analyze --json``.

    Returns a dict with exactly the keys of the JSON report (docs/analysis.md). A failed
    assumption is reported there, not raised (the graph need not have a spanning tree).
    ``empirical=False`` skips the bisection for the empirical sampling limit
    (``--no-empirical``). ``sweep_period=(A, B, N)`` (or "A:B:N") also runs the sampled law
    at N periods spaced logarithmically in [A, B], as ``--sweep-period``, and adds the key
    "sweep_period": a dict of arrays period, final_error, max_error, converged (the columns
    of sampling.csv). ``progress`` as in :func:`simulate`.
    """
    s = _scenario(scenario)
    core = s._load(require_spanning_tree=False)
    text = "" if sweep_period is None else _period_sweep_text(sweep_period)
    raw = _core.analyze(core, bool(empirical), text, progress)
    report = raw["report"]
    if sweep_period is not None:
        report["sweep_period"] = raw["sweep_period"]
    return report


# ---------------------------------------------------------------------------- sweeps


class SweepResult(np.ndarray):
    """The rows of ``cotrack sweep``'s CSV as a numpy structured array, one per run, in run
    order: fields run, seed, one per ``param`` key (named by the key), final_error,
    settling_time, decay_rate (NaN where the CSV cell is empty), diverged (bool) and threshold
    (the settling threshold of analysis.threshold).
    ``columns`` is the CSV header's list of names."""

    def to_frame(self):
        """A pandas DataFrame of the rows (needs python3-pandas)."""
        try:
            import pandas as pd
        except ImportError as exc:
            raise ImportError("SweepResult.to_frame() needs pandas (Debian: python3-pandas)") from exc
        return pd.DataFrame({name: np.asarray(self[name]) for name in self.dtype.names})

    @property
    def columns(self):
        """The names of the fields: the CSV header of ``cotrack sweep``."""
        return list(self.dtype.names)


def _dtype(params):
    return np.dtype([("run", "u8"), ("seed", "u8")] + [(key, "f8") for key in params]
                    + [("final_error", "f8"), ("settling_time", "f8"), ("decay_rate", "f8"),
                       ("diverged", "?"), ("threshold", "f8")])


def _rows(raw):
    rows = np.empty(len(raw["run"]), dtype=_dtype(raw["params"]))
    for name in ("run", "seed", "final_error", "settling_time", "decay_rate", "diverged", "threshold"):
        rows[name] = raw[name]
    for p, key in enumerate(raw["params"]):
        rows[key] = raw["values"][:, p]
    return rows.view(SweepResult)


def _param_texts(param):
    """None, "KEY=A:B:N[:log]", a list of those, or {KEY: (A, B, N[, "log"])}."""
    if param is None:
        return []
    if isinstance(param, str):
        return [param]
    if isinstance(param, dict):
        texts = []
        for key, spec in param.items():
            if isinstance(spec, str):
                texts.append(f"{key}={spec}")
                continue
            spec = tuple(spec)
            if len(spec) not in (3, 4) or (len(spec) == 4 and spec[3] != "log"):
                raise ValueError(f"param {key!r}: expected (A, B, N) or (A, B, N, 'log'), got {spec!r}")
            a, b, n = spec[:3]
            texts.append(f"{key}={float(a)!r}:{float(b)!r}:{int(n)}" + (":log" if len(spec) == 4 else ""))
        return texts
    return list(param)


def _initial_text(initial):
    if initial is None:
        return ""
    if isinstance(initial, str):
        return initial
    return f"random:{float(initial)!r}"


def _sweep_request(scenario, runs, seed, initial, param, graph):
    return dict(text=scenario._text, source=scenario.source, overrides=list(scenario.overrides),
                runs=int(runs), seed=int(seed), initial=_initial_text(initial),
                graph="" if graph is None else str(graph), params=_param_texts(param))


def _sweep_shard(request, threads, shard, shards, progress=None):
    """One shard of a sweep (a Dask task): rows r ≡ shard (mod shards), in run order."""
    raw = _core.sweep(threads=threads, shard=shard, shards=shards, progress=progress, **request)
    if raw["notes"]:
        import warnings
        for note in raw["notes"]:
            warnings.warn(f"cotrack: {note}", RuntimeWarning, stacklevel=3)
    return _rows(raw)


def sweep(scenario, *, runs, seed, initial=None, param=None, graph=None, threads=None, client=None,
          shard=None, progress=None):
    """Many runs of ``scenario``: ``cotrack sweep``, its CSV rows as a structured array.

    ``runs`` per grid point, ``seed`` of the study (run r draws from a seed derived from
    (seed, r)). ``initial``: "random:R" or R, initial positions uniform in a disc of radius
    R around the scenario's, headings uniform. ``param``: "KEY=A:B:N[:log]", a list of
    those, or ``{"controller.period": (0.01, 0.5, 25, "log")}``; the grid is their product.
    ``graph``: a graph family as ``--graph`` ("chain", "random:3", ...). ``threads``: worker
    threads (default: every core). ``shard=(I, M)``: only the runs r ≡ I (mod M), as
    ``--shard I/M``.

    ``client``: a ``dask.distributed.Client``; the sweep is split into one shard per worker
    thread, the shards run on the workers, and their rows are merged in run order: the same
    rows as the local sweep.

    Returns a :class:`SweepResult`, whose rows are those of ``cotrack sweep``'s CSV.
    """
    s = _scenario(scenario)
    request = _sweep_request(s, runs, seed, initial, param, graph)
    if client is not None:
        if shard is not None:
            raise ValueError("sweep: give client or shard, not both (the client makes the shards)")
        return _dask_sweep(client, request)
    threads = (os.cpu_count() or 1) if threads is None else int(threads)
    i, m = (0, 1) if shard is None else (int(shard[0]), int(shard[1]))
    return _sweep_shard(request, threads, i, m, progress)


def _dask_sweep(client, request):
    workers = client.nthreads()  # {address: threads}
    shards = max(1, sum(workers.values()))
    futures = [client.submit(_sweep_shard, request, 1, i, shards, pure=False) for i in range(shards)]
    parts = client.gather(futures)
    merged = np.concatenate([np.asarray(p) for p in parts])
    order = np.argsort(merged["run"], kind="stable")
    return merged[order].view(SweepResult)


class FleetRun:
    """One large run on the fleet engine (:func:`fleet`): ``cotrack fleet``'s record.csv and
    summary.json in memory.

    t         (K+1,)        the sampling instants t_k = k·T0 (and t_final)
    poses     (K+1, R, 3)   world poses x, y, θ of the R recorded robots, in ``recorded`` order
    recorded  list          the robots recorded (0 is the leader)
    summary   dict          summary.json of ``cotrack fleet``
    notes     list          what ``cotrack fleet`` would print as notes
    """

    def __init__(self, raw):
        self.t = raw["t"]
        self.poses = raw["poses"]
        self.recorded = list(raw["recorded"])
        self.summary = raw["summary"]
        self.notes = list(raw["notes"])

    @property
    def diverged(self):
        """The run broke the divergence rule (a state not finite, or the max formation error
        above simulation.divergence_bound) and stopped: summary["diverged_at_s"] says when."""
        return bool(self.summary.get("diverged"))

    def __repr__(self):
        return (f"<cotrack.FleetRun: {self.summary.get('num_robots')} robots, {len(self.t)} samples, "
                f"recorded {self.recorded}, final max error {self.summary.get('final_max_error')!r}>")


def fleet(scenario=None, *, robots=None, graph=None, initial=None, seed=1, threads=None, record=None,
          progress=None):
    """One large run of the sampled-data law on the fleet engine: ``cotrack fleet``.

    ``scenario`` gives the leader, the gains, the period and the horizon (default: the
    paper's). ``robots=N`` makes up N robots around the leader (zero offsets; a random:3 graph
    unless ``graph``); without it the scenario's own robots run. ``initial``: "random:R" or R;
    ``seed`` of the graph and the initial states; ``threads`` over robots (default every core;
    the same bits for any count). ``record``: the robots whose poses are kept at every sample,
    e.g. ``[0, 1, 2]`` (0 is the leader). The same checks and limits as the command line
    (InputError). Returns a :class:`FleetRun`.
    """
    s = paper_scenario() if scenario is None else _scenario(scenario)
    if record is None:
        record_text = ""
    elif isinstance(record, str):
        record_text = record
    else:
        record_text = ",".join(str(int(i)) for i in record)
    raw = _core.fleet(s._core, 0 if robots is None else int(robots), "" if graph is None else str(graph),
                      _initial_text(initial), int(seed), (os.cpu_count() or 1) if threads is None else int(threads),
                      record_text, progress)
    if raw["notes"]:
        import warnings
        for note in raw["notes"]:
            warnings.warn(f"cotrack: {note}", RuntimeWarning, stacklevel=2)
    return FleetRun(raw)
