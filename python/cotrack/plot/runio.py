"""Reading a run folder written by ``cotrack run`` (and a period sweep by ``cotrack analyze``).

Files (see docs/figures.md):

    trajectory.csv  t,robot,x,y,theta,v,omega            robot 0 = leader, 1..N followers
    errors.csv      t,robot,ex,ey,etheta,xbar,ybar,thetabar   robots 1..N
    summary.json    {"scenario", "law", "kv", "komega", "period_s", "t_final_s", ...}
                    (the schema of docs/outputs.md, common to cotrack run and fleet)
    lyapunov.csv    t,V0,V1,W1,W3,Omega,norm,kexp_bound   (optional)
    sampling.csv    period,final_error,max_error,converged (optional, + sampling.json)

The figures also draw a :class:`cotrack.Run` held in memory (``cotrack.simulate``):
:func:`run_data` turns a Run, a RunData or a folder into a RunData, and
:func:`sampling_data` a report of ``cotrack.analyze(..., sweep_period=...)`` or a
sampling.csv into a SamplingSweep.

Every problem with a file raises :class:`RunDataError`, which names the file and, where
it applies, the line (1-based, the header being line 1).
"""

import csv
import json
import math
import os
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

TRAJECTORY_COLUMNS = ("t", "robot", "x", "y", "theta", "v", "omega")
ERRORS_COLUMNS = ("t", "robot", "ex", "ey", "etheta", "xbar", "ybar", "thetabar")
LYAPUNOV_COLUMNS = ("t", "V0", "V1", "W1", "W3", "Omega", "norm", "kexp_bound")
SAMPLING_COLUMNS = ("period", "final_error", "max_error", "converged")

LAWS = ("continuous", "sampled", "naive-hold")


class RunDataError(Exception):
    """A run-folder file is missing or malformed."""

    def __init__(self, path, message, line=None):
        self.path = os.fspath(path)
        self.line = line
        self.message = message
        where = self.path if line is None else f"{self.path}, line {line}"
        super().__init__(f"{where}: {message}")


# ---------------------------------------------------------------------------- CSV


def _parse_bool(text):
    value = text.strip().lower()
    if value in ("1", "true", "yes", "y", "t"):
        return 1.0
    if value in ("0", "false", "no", "n", "f"):
        return 0.0
    raise ValueError(text)


def read_table(path, columns, integer_columns=(), bool_columns=()):
    """Read a numeric CSV with (at least) the named columns.

    Returns (table, lines): ``table`` maps each requested column to a float array,
    ``lines`` holds the 1-based line number of each data row (for error messages).
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise RunDataError(path, "file not found")
    try:
        handle = open(path, newline="", encoding="utf-8")
    except OSError as exc:
        raise RunDataError(path, f"cannot be opened ({exc.strerror})") from exc
    with handle:
        reader = csv.reader(handle)
        try:
            header = next(reader, None)
            while header is not None and not any(cell.strip() for cell in header):
                header = next(reader, None)
            if header is None:
                raise RunDataError(path, "is empty: expected the header " + ",".join(columns))
            header = [cell.strip() for cell in header]
            header_line = reader.line_num
            missing = [c for c in columns if c not in header]
            if missing:
                raise RunDataError(
                    path,
                    f"header lacks column(s) {', '.join(missing)}; "
                    f"expected {','.join(columns)}, found {','.join(header)}",
                    header_line,
                )
            index = [header.index(c) for c in columns]
            rows, lines = [], []
            for record in reader:
                if not any(cell.strip() for cell in record):
                    continue
                line = reader.line_num
                if len(record) != len(header):
                    raise RunDataError(
                        path, f"expected {len(header)} fields, found {len(record)}", line)
                values = []
                for name, i in zip(columns, index):
                    cell = record[i].strip()
                    try:
                        if name in bool_columns:
                            value = _parse_bool(cell)
                        else:
                            value = float(cell)
                    except ValueError:
                        kind = "true/false" if name in bool_columns else "a number"
                        raise RunDataError(
                            path, f"column {name!r}: {cell!r} is not {kind}", line) from None
                    if name in integer_columns and not (
                            math.isfinite(value) and value == int(value)):
                        raise RunDataError(
                            path, f"column {name!r}: {cell!r} is not an integer", line)
                    values.append(value)
                rows.append(values)
                lines.append(line)
        except csv.Error as exc:
            raise RunDataError(path, f"not valid CSV ({exc})", reader.line_num) from None
        except UnicodeDecodeError as exc:
            raise RunDataError(path, f"not UTF-8 text ({exc.reason})") from None
    if not rows:
        raise RunDataError(path, "has a header but no data rows")
    data = np.asarray(rows, dtype=float)
    table = {name: data[:, k] for k, name in enumerate(columns)}
    return table, np.asarray(lines)


def _blocks(path, table, lines, expected_robots=None):
    """Check the 'one row per robot per time, sorted' layout; return (times, robots).

    ``times`` has one entry per output time; ``robots`` lists the robot ids of a block.
    """
    t, robot = table["t"], table["robot"].astype(int)
    if not np.all(np.isfinite(t)):
        bad = int(np.argmax(~np.isfinite(t)))
        raise RunDataError(path, "time is not finite", int(lines[bad]))
    # the first block: all rows with the first time
    first = int(np.argmax(t != t[0])) if np.any(t != t[0]) else len(t)
    robots = robot[:first]
    if expected_robots is not None and not np.array_equal(robots, expected_robots):
        raise RunDataError(
            path,
            f"robots at t={t[0]:g} are {robots.tolist()}, expected {list(expected_robots)}",
            int(lines[0]))
    if np.any(np.diff(robots) <= 0):
        bad = int(np.argmax(np.diff(robots) <= 0)) + 1
        raise RunDataError(path, "rows within a time are not sorted by robot", int(lines[bad]))
    n = len(robots)
    if len(t) % n:
        raise RunDataError(
            path, f"{len(t)} rows is not a whole number of {n}-robot blocks", int(lines[-1]))
    shaped_robot = robot.reshape(-1, n)
    wrong = np.nonzero(np.any(shaped_robot != robots, axis=1))[0]
    if wrong.size:
        block = int(wrong[0])
        col = int(np.argmax(shaped_robot[block] != robots))
        row = block * n + col
        raise RunDataError(
            path,
            f"expected robot {robots[col]} at t={t[row]:g}, found robot {robot[row]}",
            int(lines[row]))
    shaped_t = t.reshape(-1, n)
    ragged = np.nonzero(np.any(shaped_t != shaped_t[:, :1], axis=1))[0]
    if ragged.size:
        block = int(ragged[0])
        col = int(np.argmax(shaped_t[block] != shaped_t[block, 0]))
        raise RunDataError(
            path, f"time {shaped_t[block, col]:g} inside the block of t={shaped_t[block, 0]:g}",
            int(lines[block * n + col]))
    times = shaped_t[:, 0]
    back = np.nonzero(np.diff(times) <= 0)[0]
    if back.size:
        row = (int(back[0]) + 1) * n
        raise RunDataError(
            path, f"times are not increasing (t={t[row]:g} after t={t[row - 1]:g})",
            int(lines[row]))
    return times, robots


# ---------------------------------------------------------------------------- JSON


def _read_json(path):
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise RunDataError(path, "file not found")
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except json.JSONDecodeError as exc:
        raise RunDataError(path, f"not valid JSON ({exc.msg})", exc.lineno) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise RunDataError(path, f"cannot be read ({exc})") from None


def _number(path, obj, key, default=None, allow_null=True):
    value = obj.get(key, default)
    if value is None:
        if allow_null:
            return None
        raise RunDataError(path, f"{key!r} is missing or null")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RunDataError(path, f"{key!r} must be a number, found {value!r}")
    return float(value)


# ---------------------------------------------------------------------------- data


@dataclass
class RunData:
    """Everything the figures need from one run folder.

    Arrays (T output times, N followers):
        times   (T,)          output times, s
        poses   (T, N+1, 3)   x, y, theta of robot 0 (leader) .. N
        inputs  (T, N+1, 2)   v, omega
        error_times (T',)     times of errors.csv
        errors  (T', N, 3)    ex, ey, etheta
        bars    (T', N, 3)    xbar, ybar, thetabar
        lyapunov  dict column -> (T'',) array, or None without lyapunov.csv
    """

    directory: str
    name: str
    law: Optional[str]
    kv: Optional[float]
    komega: Optional[float]
    period: Optional[float]
    t_final: Optional[float]
    final_max_error: Optional[float]
    settling_time: Optional[float]
    decay_rate: Optional[float]
    offsets: Optional[np.ndarray]
    times: np.ndarray
    poses: np.ndarray
    inputs: np.ndarray
    error_times: np.ndarray
    errors: np.ndarray
    bars: np.ndarray
    lyapunov: Optional[dict] = None
    summary: dict = field(default_factory=dict)

    @property
    def num_followers(self):
        return self.poses.shape[1] - 1

    @property
    def leader_xy(self):
        """(T, 2) leader positions."""
        return self.poses[:, 0, :2]

    @property
    def followers_xy(self):
        """(T, N, 2) follower positions."""
        return self.poses[:, 1:, :2]

    @property
    def centroid_xy(self):
        """(T, 2) mean position of the followers."""
        return self.followers_xy.mean(axis=1)

    @property
    def max_error(self):
        """(T',) max over followers of the norm of (ex, ey, etheta)."""
        return np.linalg.norm(self.errors, axis=2).max(axis=1)


@dataclass
class SamplingSweep:
    """A period sweep: final error against the sampling period T0."""

    path: str
    period: np.ndarray
    final_error: np.ndarray
    max_error: np.ndarray
    converged: np.ndarray  # bool
    T_star: Optional[float] = None
    theta_limit: Optional[float] = None
    empirical_limit: Optional[float] = None
    name: Optional[str] = None
    # the settling threshold "converged" refers to: sampling.json's settling_threshold (or
    # threshold), else the sweep CSV's threshold column; None when neither names one
    threshold: Optional[float] = None

    @property
    def limits(self):
        """[(key, value)] of the non-null limits, in a fixed order."""
        return [(k, v) for k, v in (("T_star", self.T_star),
                                    ("theta_limit", self.theta_limit),
                                    ("empirical_limit", self.empirical_limit))
                if v is not None]


def load_summary(path):
    """summary.json as a dict, its types checked."""
    summary = _read_json(path)
    if not isinstance(summary, dict):
        raise RunDataError(path, "must hold a JSON object")
    for key in ("kv", "komega", "period_s", "t_final_s", "final_max_error",
                "settling_time_s", "decay_rate_per_s"):
        _number(path, summary, key)
    law = summary.get("law")
    if law is not None and not isinstance(law, str):
        raise RunDataError(path, f"'law' must be a string, found {law!r}")
    offsets = summary.get("offsets")
    if offsets is not None:
        try:
            arr = np.asarray(offsets, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.ndim != 2 or arr.shape[1] != 2:
            raise RunDataError(path, "'offsets' must be a list of [px, py] pairs")
    return summary


def load_run(directory, lyapunov=True):
    """Read the run folder ``directory``; lyapunov.csv is read if present (and asked for).

    summary.json may be absent (titles then name only the folder).
    """
    directory = os.fspath(directory)
    if not os.path.isdir(directory):
        raise RunDataError(directory, "run folder not found")
    traj_path = os.path.join(directory, "trajectory.csv")
    err_path = os.path.join(directory, "errors.csv")
    sum_path = os.path.join(directory, "summary.json")
    lyap_path = os.path.join(directory, "lyapunov.csv")

    summary = load_summary(sum_path) if os.path.exists(sum_path) else {}

    table, lines = read_table(traj_path, TRAJECTORY_COLUMNS, integer_columns=("robot",))
    times, robots = _blocks(traj_path, table, lines)
    if robots[0] != 0 or not np.array_equal(robots, np.arange(len(robots))):
        raise RunDataError(traj_path, f"robots must be 0 (leader), 1..N; found {robots.tolist()}",
                           int(lines[0]))
    if len(robots) < 2:
        raise RunDataError(traj_path, "holds only the leader; expected followers 1..N",
                           int(lines[0]))
    shape = (len(times), len(robots))
    poses = np.stack([table[c].reshape(shape) for c in ("x", "y", "theta")], axis=-1)
    inputs = np.stack([table[c].reshape(shape) for c in ("v", "omega")], axis=-1)

    table, lines = read_table(err_path, ERRORS_COLUMNS, integer_columns=("robot",))
    error_times, _ = _blocks(err_path, table, lines, expected_robots=robots[1:])
    shape = (len(error_times), len(robots) - 1)
    errors = np.stack([table[c].reshape(shape) for c in ("ex", "ey", "etheta")], axis=-1)
    bars = np.stack([table[c].reshape(shape) for c in ("xbar", "ybar", "thetabar")], axis=-1)

    lyap = None
    if lyapunov and os.path.exists(lyap_path):
        lyap = load_lyapunov(lyap_path)

    offsets = summary.get("offsets")
    return RunData(
        directory=directory,
        name=str(summary.get("scenario") or os.path.basename(os.path.abspath(directory))),
        law=summary.get("law"),
        kv=_number(sum_path, summary, "kv"),
        komega=_number(sum_path, summary, "komega"),
        period=_number(sum_path, summary, "period_s"),
        t_final=_number(sum_path, summary, "t_final_s"),
        final_max_error=_number(sum_path, summary, "final_max_error"),
        settling_time=_number(sum_path, summary, "settling_time_s"),
        decay_rate=_number(sum_path, summary, "decay_rate_per_s"),
        offsets=None if offsets is None else np.asarray(offsets, dtype=float),
        times=times, poses=poses, inputs=inputs,
        error_times=error_times, errors=errors, bars=bars,
        lyapunov=lyap, summary=summary,
    )


def load_lyapunov(path):
    """lyapunov.csv as a dict column -> array, times checked to increase."""
    table, lines = read_table(path, LYAPUNOV_COLUMNS)
    back = np.nonzero(np.diff(table["t"]) <= 0)[0]
    if back.size:
        raise RunDataError(path, "times are not increasing", int(lines[back[0] + 1]))
    return table


def load_sampling(csv_path, json_path=None):
    """A period sweep: sampling.csv and, if present, its sibling sampling.json."""
    csv_path = os.fspath(csv_path)
    table, lines = read_table(csv_path, SAMPLING_COLUMNS, bool_columns=("converged",))
    period = table["period"]
    bad = np.nonzero(~(period > 0) | ~np.isfinite(period))[0]
    if bad.size:
        raise RunDataError(csv_path, f"period {period[bad[0]]!r} must be positive",
                           int(lines[bad[0]]))
    if json_path is None:
        json_path = os.path.splitext(csv_path)[0] + ".json"
    limits = {}
    threshold = _threshold_column(csv_path)
    if os.path.exists(json_path):
        meta = _read_json(json_path)
        if not isinstance(meta, dict):
            raise RunDataError(json_path, "must hold a JSON object")
        for key in ("T_star", "theta_limit", "empirical_limit"):
            value = _number(json_path, meta, key)
            if value is not None and not value > 0:
                value = None  # a non-positive limit cannot be drawn on a log axis
            limits[key] = value
        name = meta.get("name")
        for key in ("settling_threshold", "threshold"):
            value = _number(json_path, meta, key)
            if value is not None and value > 0:
                threshold = value
                break
    else:
        name = None
    order = np.argsort(period, kind="stable")
    return SamplingSweep(
        path=csv_path,
        period=period[order],
        final_error=table["final_error"][order],
        max_error=table["max_error"][order],
        converged=table["converged"][order] > 0.5,
        name=name if isinstance(name, str) else None,
        threshold=threshold,
        **limits,
    )


def _threshold_column(csv_path):
    """The sweep CSV's optional ``threshold`` column, if present and one positive value."""
    with open(csv_path, newline="", encoding="utf-8") as handle:
        header = [cell.strip() for cell in next(csv.reader(handle), [])]
    if "threshold" not in header:
        return None
    table, _ = read_table(csv_path, ("threshold",))
    values = np.unique(table["threshold"][np.isfinite(table["threshold"])])
    return float(values[0]) if len(values) == 1 and values[0] > 0 else None


def _in_memory_run(run):
    """A RunData of a cotrack.Run (duck-typed: it has t, poses, errors and summary)."""
    summary = dict(run.summary)

    def number(key):
        value = summary.get(key)
        return None if value is None else float(value)

    offsets = summary.get("offsets")
    return RunData(
        directory="<memory>",
        name=str(summary.get("scenario") or "run"),
        law=summary.get("law"),
        kv=number("kv"), komega=number("komega"), period=number("period_s"),
        t_final=number("t_final_s"), final_max_error=number("final_max_error"),
        settling_time=number("settling_time_s"), decay_rate=number("decay_rate_per_s"),
        offsets=None if offsets is None else np.asarray(offsets, dtype=float),
        times=np.asarray(run.t), poses=np.asarray(run.poses), inputs=np.asarray(run.inputs),
        error_times=np.asarray(run.t), errors=np.asarray(run.errors),
        bars=np.asarray(run.bar_errors), lyapunov=run.lyapunov, summary=summary,
    )


def run_data(source, lyapunov=True):
    """A RunData from a RunData, a run folder (path) or a cotrack.Run in memory."""
    if isinstance(source, RunData):
        return source
    if isinstance(source, (str, os.PathLike)):
        return load_run(source, lyapunov=lyapunov)
    if all(hasattr(source, a) for a in ("t", "poses", "errors", "bar_errors", "summary")):
        return _in_memory_run(source)
    raise TypeError(f"expected a cotrack.Run, a RunData or a run folder, got {type(source).__name__}")


def sampling_data(source):
    """A SamplingSweep from a SamplingSweep, a sampling.csv path, or the dict that
    ``cotrack.analyze(..., sweep_period=(A, B, N))`` returns."""
    if isinstance(source, SamplingSweep):
        return source
    if isinstance(source, (str, os.PathLike)):
        return load_sampling(source)
    if isinstance(source, dict) and "sweep_period" in source:
        sweep = source["sweep_period"]
        limits = source.get("sampling") or {}

        def limit(key):
            value = limits.get(key)
            return float(value) if isinstance(value, (int, float)) and value > 0 else None

        period = np.asarray(sweep["period"], dtype=float)
        order = np.argsort(period, kind="stable")
        return SamplingSweep(
            path="<memory>", period=period[order],
            final_error=np.asarray(sweep["final_error"], dtype=float)[order],
            max_error=np.asarray(sweep["max_error"], dtype=float)[order],
            converged=np.asarray(sweep["converged"], dtype=bool)[order],
            T_star=limit("T_star"), theta_limit=limit("theta_limit"),
            empirical_limit=limit("empirical_limit"), name=source.get("name"),
            threshold=limit("settling_threshold") or limit("threshold")
            or (lambda v: float(v) if isinstance(v, (int, float)) and v > 0 else None)(
                source.get("settling_threshold")))
    raise TypeError("expected a SamplingSweep, a sampling.csv path, or analyze(..., sweep_period=...)'s report")
