#!/usr/bin/python3
"""Peer (b): fixed-step classical RK4 in NumPy, vectorised over the fleet, S steps per
sampling period (so every step boundary lands on the samples where the sampled law's
right-hand side jumps). S is the step the caller found to reach cotrack's accuracy.

    peer_rk4.py CASE LAW PERIODS S [--check-at K FILE] [--dump-at K FILE]
"""
import argparse

import numpy as np

from fleet_common import T0, load_fleet, max_pose_error, report, timer, v0, w0

p = argparse.ArgumentParser()
p.add_argument("case")
p.add_argument("law")
p.add_argument("periods", type=int)
p.add_argument("steps", type=int)
p.add_argument("--check-at", nargs=2)
p.add_argument("--dump-at", nargs=2)
a = p.parse_args()

f = load_fleet(a.case)
x, y, th = f.x0.copy(), f.y0.copy(), f.th0.copy()
checks = {}
h = T0 / a.steps
continuous = a.law == "continuous"


def rhs(t, x, y, th, dv, dw):
    if continuous:
        dv, dw = f.feedback(x, y, th)  # (cont-00)
    v = v0(t) + dv
    return v * np.cos(th), v * np.sin(th), w0(t) + dw


t0 = timer()
for k in range(a.periods + 1):
    if a.check_at and k == int(a.check_at[0]):
        checks["error_vs_cotrack"] = max_pose_error(x, y, th, a.check_at[1])
    if a.dump_at and k == int(a.dump_at[0]):
        np.stack([x, y, th], axis=1).tofile(a.dump_at[1])
    if k == a.periods:
        break
    dv, dw = (None, None) if continuous else f.feedback(x, y, th)  # latched at t_k (cont-000)
    for s in range(a.steps):
        t = k * T0 + s * h
        k1 = rhs(t, x, y, th, dv, dw)
        k2 = rhs(t + h / 2, x + h / 2 * k1[0], y + h / 2 * k1[1], th + h / 2 * k1[2], dv, dw)
        k3 = rhs(t + h / 2, x + h / 2 * k2[0], y + h / 2 * k2[1], th + h / 2 * k2[2], dv, dw)
        k4 = rhs(t + h, x + h * k3[0], y + h * k3[1], th + h * k3[2], dv, dw)
        x = x + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        y = y + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        th = th + h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
report(peer="numpy-rk4", case=a.case, law=a.law, periods=a.periods, steps_per_period=a.steps,
       wall_s=timer() - t0, **checks)
