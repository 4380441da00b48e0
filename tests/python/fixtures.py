"""Run folders for the figure tests.

``short_run()`` gives the folder of a 5 s run of the paper's example: made by the real
CLI (``$COTRACK_CLI run --out DIR --set simulation.t_final=5``) when COTRACK_CLI names an
executable, otherwise by the small NumPy simulation below, which writes the exact file
formats of ``cotrack run``.  ``synthetic_run()`` and ``synthetic_sampling()`` always use
the NumPy simulation (for lyapunov.csv and sampling.csv, which a plain run may lack).

The simulation: the paper's Section IV — leader v0 = 4 + 1/sqrt(100t+200),
w0 = 0.8 - 1/sqrt(400t+800) from (0, -6.25, 0); followers from Table I with offsets
p_i0; graph 0->1, 1->2, 2->3, 3->4, 4->1, 1->3 (scenarios/paper.yaml); laws (cont-00)
and (cont-000) on the offset-shifted poses; RK4 with steps <= 0.01 s between the
sampling and output instants.  Its lyapunov.csv holds *stand-ins* of the proof's
functions (V0 = theta_bar' D theta_bar / 2 with D from the graph, W1, W3 = ln(1+W1),
Omega = W3 + sigma V0, and an envelope M0 e^{-C3 t} fitted above the norm): good for
plotting, not for checking the theory.

Run ``/usr/bin/python3 tests/python/fixtures.py OUT`` to write a synthetic 100 s run
folder (with lyapunov.csv and a sampling sweep) to OUT.
"""

import atexit
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PYTHON_DIR = os.path.join(REPO, "python")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

# ---------------------------------------------------------------- the paper's example

LEADER_POSE = (0.0, -6.25, 0.0)
FOLLOWER_POSES = (
    (-0.33, -0.4, -math.pi / 6),
    (0.92, 0.2, math.pi / 3),
    (-0.15, 0.88, 2 * math.pi / 3),
    (-1.18, 1.0, math.pi / 2),
)
OFFSETS = ((-1.0, 0.0), (0.0, 1.0), (1.0, 0.0), (0.0, -1.0))
EDGES = ((0, 1, 1.0), (1, 2, 1.0), (2, 3, 1.0), (3, 4, 1.0), (4, 1, 1.0), (1, 3, 1.0))
T_STAR = 9.1764e-6  # the paper's Remark after Theorem 3


def v0(t):
    return 4.0 + 1.0 / np.sqrt(100.0 * t + 200.0)


def w0(t):
    return 0.8 - 1.0 / np.sqrt(400.0 * t + 800.0)


def adjacency(num_followers=4, edges=EDGES):
    """A (N, N+1): A[i-1, j] = weight with which follower i hears robot j."""
    a = np.zeros((num_followers, num_followers + 1))
    for src, dst, w in edges:
        a[dst - 1, src] = w
    return a


def h_matrix(a):
    """H of (CL-00): h_ii = sum_j a_ij (j = 0..N), h_ij = -a_ij."""
    h = -a[:, 1:].copy()
    np.fill_diagonal(h, a.sum(axis=1) - np.diag(a[:, 1:]))
    return h


def _tilde(poses):
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    return c * poses[:, 0] + s * poses[:, 1], -s * poses[:, 0] + c * poses[:, 1]


def _feedback(shifted, a, kv, komega):
    """(-kv e_x~, -kw e_theta) of every follower from the shifted poses (N+1, 3)."""
    xt, _ = _tilde(shifted)
    th = shifted[:, 2]
    e_theta = (a * (th[1:, None] - th[None, :])).sum(axis=1)
    e_x = (a * (xt[1:, None] - xt[None, :])).sum(axis=1)
    return -kv * e_x, -komega * e_theta


def simulate(t_final=5.0, law="sampled", kv=1.0, komega=0.5, period=0.04,
             output_period=0.04, max_step=0.01, poses0=None, offsets=OFFSETS, edges=EDGES):
    """Simulate the fleet; return dict with 'times' (T,), 'poses' (T, N+1, 3),
    'inputs' (T, N+1, 2).  Stops early (NaN-free) if the state blows up."""
    offsets = np.asarray(offsets, dtype=float)
    n = len(offsets)
    a = adjacency(n, edges)
    shift = np.zeros((n + 1, 3))
    shift[1:, :2] = offsets
    state = np.array([LEADER_POSE, *FOLLOWER_POSES] if poses0 is None else poses0, float)

    def inputs(t, s, latched):
        if law == "continuous":
            dv, dw = _feedback(s - shift, a, kv, komega)
            lv, lw = v0(t), w0(t)
        else:
            dv, dw, tv, tw = latched
            lv, lw = (v0(t), w0(t)) if law == "sampled" else (tv, tw)
        v = np.concatenate([[v0(t)], dv + lv])
        w = np.concatenate([[w0(t)], dw + lw])
        return v, w

    def rhs(t, s, latched):
        v, w = inputs(t, s, latched)
        return np.stack([v * np.cos(s[:, 2]), v * np.sin(s[:, 2]), w], axis=1)

    out_times = np.arange(0.0, t_final + 1e-9 * max(1.0, t_final), output_period)
    events = set(np.round(out_times, 12))
    if law != "continuous":
        events |= set(np.round(np.arange(0.0, t_final + 1e-12, period), 12))
    events = np.array(sorted(e for e in events if e <= t_final + 1e-12))
    sample_times = (set(np.round(np.arange(0.0, t_final + 1e-12, period), 12))
                    if law != "continuous" else set())
    out_set = set(np.round(out_times, 12))

    times, poses, ins = [], [], []
    latched = None
    t = 0.0
    for k, te in enumerate(events):
        # integrate from t to te
        span = te - t
        if span > 0:
            steps = max(1, int(math.ceil(span / max_step - 1e-9)))
            h = span / steps
            for _ in range(steps):
                k1 = rhs(t, state, latched)
                k2 = rhs(t + h / 2, state + h / 2 * k1, latched)
                k3 = rhs(t + h / 2, state + h / 2 * k2, latched)
                k4 = rhs(t + h, state + h * k3, latched)
                state = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
                t += h
            t = te
        if not np.all(np.isfinite(state)) or np.max(np.abs(state[:, :2])) > 1e6:
            break
        if te in sample_times:
            dv, dw = _feedback(state - shift, a, kv, komega)
            latched = (dv, dw, v0(te), w0(te))
        if te in out_set:
            v, w = inputs(te, state, latched)
            times.append(te)
            poses.append(state.copy())
            ins.append(np.stack([v, w], axis=1))
    return {"times": np.array(times), "poses": np.array(poses), "inputs": np.array(ins),
            "offsets": offsets, "a": a}


def error_coordinates(sim):
    """(errors (T, N, 3) ex, ey, etheta ; bars (T, N, 3) xbar, ybar, thetabar)."""
    poses, offsets = sim["poses"], sim["offsets"]
    lead = poses[:, :1, :]
    shifted = poses[:, 1:, :].copy()
    shifted[:, :, :2] -= offsets[None]
    errors = shifted - lead
    def tilde(p):
        c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
        return c * p[..., 0] + s * p[..., 1], -s * p[..., 0] + c * p[..., 1]
    xs, ys = tilde(shifted)
    x0, y0 = tilde(lead)
    bars = np.stack([xs - x0, ys - y0, errors[..., 2]], axis=-1)
    return errors, bars


def summarise(times, errors):
    worst = np.linalg.norm(errors, axis=2).max(axis=1)
    final = float(worst[-1])
    threshold = 0.02 * float(worst[0])
    above = np.nonzero(worst > threshold)[0]
    if above.size == 0:
        settling = float(times[0])
    elif above[-1] + 1 < len(times):
        settling = float(times[above[-1] + 1])
    else:
        settling = None
    decay = None
    tail = slice(len(times) // 2, None)
    y = worst[tail]
    good = y > 1e-12
    if good.sum() >= 3:
        slope = np.polyfit(times[tail][good], np.log(y[good]), 1)[0]
        decay = float(-slope) if slope < 0 else None
    return final, settling, decay, worst


def _fmt(x):
    return format(float(x), ".10g")


def _write_csv(path, header, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)
    os.replace(tmp, path)


def write_run(directory, t_final=5.0, law="sampled", kv=1.0, komega=0.5, period=0.04,
              lyapunov=True, name="paper", output_period=0.04):
    """Simulate and write trajectory.csv, errors.csv, summary.json (+ lyapunov.csv)."""
    os.makedirs(directory, exist_ok=True)
    sim = simulate(t_final, law, kv, komega, period, output_period)
    t, poses, ins = sim["times"], sim["poses"], sim["inputs"]
    n = poses.shape[1] - 1
    rows = [[_fmt(t[k]), r, *map(_fmt, poses[k, r]), *map(_fmt, ins[k, r])]
            for k in range(len(t)) for r in range(n + 1)]
    _write_csv(os.path.join(directory, "trajectory.csv"),
               ["t", "robot", "x", "y", "theta", "v", "omega"], rows)
    errors, bars = error_coordinates(sim)
    rows = [[_fmt(t[k]), i + 1, *map(_fmt, errors[k, i]), *map(_fmt, bars[k, i])]
            for k in range(len(t)) for i in range(n)]
    _write_csv(os.path.join(directory, "errors.csv"),
               ["t", "robot", "ex", "ey", "etheta", "xbar", "ybar", "thetabar"], rows)
    final, settling, decay, _ = summarise(t, errors)
    summary = {
        "engine": "simulator", "scenario": name, "law": law, "kv": kv, "komega": komega,
        "period_s": period, "t_final_s": t_final, "num_robots": n, "final_max_error": final,
        "settling_threshold": 1e-3, "settling_time_s": settling, "decay_rate_per_s": decay,
        "offsets": sim["offsets"].tolist(), "generator": "tests/python/fixtures.py",
    }
    with open(os.path.join(directory, "summary.json"), "w") as handle:
        json.dump(summary, handle, indent=2)
    if lyapunov:
        write_lyapunov(directory, t, bars, sim["a"], komega)
    return directory


def write_lyapunov(directory, t, bars, a, komega, sigma=10.0):
    """Stand-in Lyapunov functions (see the module docstring) as lyapunov.csv."""
    h = h_matrix(a)
    p = np.linalg.solve(h.T, np.ones(h.shape[0]))  # D = diag(p) makes DH + H'D > 0
    d = p / p.max()
    xb, yb, thb = bars[..., 0], bars[..., 1], bars[..., 2]
    v0_ = 0.5 * (thb ** 2 * d).sum(axis=1)
    v1 = 0.5 * ((xb ** 2 + yb ** 2) * d).sum(axis=1)
    w1 = v1 + 0.25 * np.abs((xb * yb * d).sum(axis=1))
    w3 = np.log1p(w1)
    omega = w3 + sigma * v0_
    norm = np.sqrt((xb ** 2 + yb ** 2 + thb ** 2).sum(axis=1))
    positive = norm > 1e-300
    if positive.sum() >= 2:
        c3 = 0.5 * max(-np.polyfit(t[positive], np.log(norm[positive]), 1)[0], 1e-3)
    else:
        c3 = 0.1
    m0 = 1.2 * float(np.max(norm * np.exp(c3 * t)))
    bound = m0 * np.exp(-c3 * t)
    rows = [[_fmt(t[k]), _fmt(v0_[k]), _fmt(v1[k]), _fmt(w1[k]), _fmt(w3[k]), _fmt(omega[k]),
             _fmt(norm[k]), _fmt(bound[k])] for k in range(len(t))]
    _write_csv(os.path.join(directory, "lyapunov.csv"),
               ["t", "V0", "V1", "W1", "W3", "Omega", "norm", "kexp_bound"], rows)


def theta_limit(a, komega):
    """Largest T0 for which theta_bar(k+1) = (I - kw T0 H) theta_bar(k) is stable."""
    lam = np.linalg.eigvals(h_matrix(a))
    return float(np.min(2.0 * lam.real / (komega * np.abs(lam) ** 2)))


def write_sampling(directory, periods=None, t_final=60.0, kv=1.0, komega=0.5,
                   law="sampled", tolerance=0.1, with_limits=True, name="paper"):
    """Simulate a period sweep; write sampling.csv and sampling.json.

    A run counts as converged when its final max error is below ``tolerance`` times
    its initial one (a stand-in for the CLI's criterion)."""
    os.makedirs(directory, exist_ok=True)
    if periods is None:
        periods = [0.01, 0.02, 0.04, 0.08, 0.16, 0.32, 0.64, 1.0, 1.5, 2.0]
    rows, converged_periods = [], []
    diverged_once = False
    for period in periods:
        sim = simulate(t_final, law, kv, komega, period, output_period=period,
                       max_step=min(0.02, period))
        errors, _ = error_coordinates(sim)
        worst = np.linalg.norm(errors, axis=2).max(axis=1)
        complete = len(sim["times"]) and sim["times"][-1] >= t_final - period - 1e-9
        final = float(worst[-1]) if complete else float("inf")
        ok = bool(complete and final < tolerance * worst[0])
        rows.append([_fmt(period), _fmt(final), _fmt(np.max(worst)), "true" if ok else "false"])
        if ok and not diverged_once:
            converged_periods.append(period)
        if not ok:
            diverged_once = True
    _write_csv(os.path.join(directory, "sampling.csv"),
               ["period", "final_error", "max_error", "converged"], rows)
    meta = {"T_star": T_STAR if with_limits else None,
            "theta_limit": theta_limit(adjacency(), komega) if with_limits else None,
            "empirical_limit": (max(converged_periods) if converged_periods else None)
            if with_limits else None,
            "name": name}
    with open(os.path.join(directory, "sampling.json"), "w") as handle:
        json.dump(meta, handle, indent=2)
    return os.path.join(directory, "sampling.csv")


# ---------------------------------------------------------------- shared folders

_CACHE = {}
_ROOT = None


def scratch_dir(prefix):
    """A fresh folder under one per-process temporary root, removed at exit."""
    global _ROOT
    if _ROOT is None:
        _ROOT = tempfile.mkdtemp(prefix="cotrack-pytest-")
        atexit.register(shutil.rmtree, _ROOT, True)
    return tempfile.mkdtemp(prefix=prefix, dir=_ROOT)


def cli_path():
    """$COTRACK_CLI if it names an executable file, else None."""
    path = os.environ.get("COTRACK_CLI", "")
    return path if path and os.path.isfile(path) and os.access(path, os.X_OK) else None


def short_run():
    """(folder, source) of the 5 s paper run; source is 'cli' or 'synthetic'.

    The folder is shared by all tests: copy it (``copy_of``) before writing into it.
    """
    if "short" not in _CACHE:
        folder = scratch_dir("short-run-")
        cli = cli_path()
        if cli:
            cmd = [cli, "run", "--out", folder, "--set", "simulation.t_final=5"]
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
            if proc.returncode != 0:
                raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}):\n"
                                   f"{proc.stdout}\n{proc.stderr}")
            source = "cli"
        else:
            write_run(folder, t_final=5.0)
            source = "synthetic"
        print(f"\n[fixtures] short run from {source}"
              f"{' (' + cli + ')' if source == 'cli' else ' (NumPy simulation)'}: {folder}",
              file=sys.stderr)
        _CACHE["short"] = (folder, source)
    return _CACHE["short"]


def synthetic_run(t_final=5.0, lyapunov=True):
    """A synthetic run folder (always the NumPy simulation), shared; do not write into it."""
    key = ("synthetic", t_final, lyapunov)
    if key not in _CACHE:
        _CACHE[key] = write_run(scratch_dir("synthetic-run-"), t_final=t_final,
                                lyapunov=lyapunov)
    return _CACHE[key]


def synthetic_sampling(with_limits=True):
    """Path of a synthetic sampling.csv (with sampling.json), shared."""
    key = ("sampling", with_limits)
    if key not in _CACHE:
        _CACHE[key] = write_sampling(scratch_dir("sampling-"), t_final=30.0,
                                     periods=[0.01, 0.04, 0.16, 0.64, 1.0, 1.5, 2.0],
                                     with_limits=with_limits)
    return _CACHE[key]


def copy_of(folder):
    """A private copy of a shared run folder."""
    target = scratch_dir("copy-")
    shutil.copytree(folder, target, dirs_exist_ok=True)
    return target


def read_columns(path):
    """A CSV as {column: float array} (the tests' own reader, independent of runio)."""
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if any(c.strip() for c in r)]
    out = {}
    for k, name in enumerate(header):
        column = [r[k].strip() for r in body]
        try:
            out[name] = np.array([float(c) for c in column])
        except ValueError:
            out[name] = np.array(column)
    return out


def robot_rows(columns, robot):
    """Row mask of ``robot`` in a {column: array} table."""
    return columns["robot"].astype(int) == robot


def plot_env():
    """Environment for running ``python3 -m cotrack.plot`` as a subprocess."""
    env = dict(os.environ)
    env["PYTHONPATH"] = PYTHON_DIR + (os.pathsep + env["PYTHONPATH"]
                                      if env.get("PYTHONPATH") else "")
    env["MPLBACKEND"] = "Agg"
    return env


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "synthetic-run"
    t_final = float(sys.argv[2]) if len(sys.argv) > 2 else 100.0
    write_run(out, t_final=t_final)
    write_sampling(out)
    print(out)
