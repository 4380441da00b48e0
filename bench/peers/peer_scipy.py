#!/usr/bin/python3
"""Peer (a): SciPy solve_ivp(method="DOP853", rtol=1e-10, atol=1e-12), restarted at every
sample of the sampled law (the right-hand side jumps there), the right-hand side vectorised
over robots with NumPy. For the continuous law, one solve_ivp over the whole run.

    peer_scipy.py CASE LAW PERIODS [--check-at K FILE] [--dump-at K FILE]

CASE is "paper" or a --dump-setup prefix; LAW sampled|continuous; runs PERIODS sampling
periods (T0 = 0.04 s). --check-at prints the max pose error against cotrack's poses at sample
K; --dump-at writes this peer's poses there (for the tight-reference comparison).
"""
import argparse

import numpy as np
from scipy.integrate import solve_ivp

from fleet_common import T0, load_fleet, max_pose_error, report, timer, v0, w0

p = argparse.ArgumentParser()
p.add_argument("case")
p.add_argument("law")
p.add_argument("periods", type=int)
p.add_argument("--check-at", nargs=2)
p.add_argument("--dump-at", nargs=2)
a = p.parse_args()

f = load_fleet(a.case)
n1 = f.n + 1
z = np.concatenate([f.x0, f.y0, f.th0])
checks = {}


def at_sample(k, z):
    x, y, th = z[:n1], z[n1:2 * n1], z[2 * n1:]
    if a.check_at and k == int(a.check_at[0]):
        checks["error_vs_cotrack"] = max_pose_error(x, y, th, a.check_at[1])
    if a.dump_at and k == int(a.dump_at[0]):
        np.stack([x, y, th], axis=1).tofile(a.dump_at[1])


t0 = timer()
rhs_calls = 0
if a.law == "sampled":
    dv = dw = None

    def rhs(t, z):
        global rhs_calls
        rhs_calls += 1
        th = z[2 * n1:]
        v = v0(t) + dv
        return np.concatenate([v * np.cos(th), v * np.sin(th), w0(t) + dw])

    for k in range(a.periods):
        at_sample(k, z)
        dv, dw = f.feedback(z[:n1], z[n1:2 * n1], z[2 * n1:])  # latched at t_k (cont-000)
        sol = solve_ivp(rhs, (k * T0, (k + 1) * T0), z, method="DOP853", rtol=1e-10, atol=1e-12)
        z = sol.y[:, -1]
    at_sample(a.periods, z)
else:
    def rhs(t, z):
        global rhs_calls
        rhs_calls += 1
        x, y, th = z[:n1], z[n1:2 * n1], z[2 * n1:]
        dv, dw = f.feedback(x, y, th)  # (cont-00)
        v = v0(t) + dv
        return np.concatenate([v * np.cos(th), v * np.sin(th), w0(t) + dw])

    stops = sorted({int(s[0]) for s in (a.check_at, a.dump_at) if s} | {a.periods})
    k0 = 0
    for k in stops:
        if k > k0:
            z = solve_ivp(rhs, (k0 * T0, k * T0), z, method="DOP853", rtol=1e-10, atol=1e-12).y[:, -1]
        at_sample(k, z)
        k0 = k
report(peer="scipy-dop853", case=a.case, law=a.law, periods=a.periods, wall_s=timer() - t0,
       rhs_calls=rhs_calls, **checks)
