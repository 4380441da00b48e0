"""What a competent NumPy user writes for cotrack's closed loop: shared by both peers.

The state is three arrays x, y, theta of length N+1 (index 0 the leader), offset-shifted
(Remark 1), so the paper's formation offsets drop out of the dynamics. The consensus
feedback of (cont-000) is vectorised over the CSR in-edge arrays with numpy.bincount:

    e_theta_i = sum_j a_ij (theta_i - theta_j),   e_xt_i = sum_j a_ij (xt_i - xt_j),
    xt = cos(theta) x + sin(theta) y,   dv = -kv e_xt,   dw = -kw e_theta.

No Python loop over robots anywhere.
"""
import json
import math
import sys
import time

import numpy as np

KV, KW, T0 = 1.0, 0.5, 0.04


def v0(t):
    return 4.0 + 1.0 / np.sqrt(100.0 * t + 200.0)


def w0(t):
    return 0.8 - 1.0 / np.sqrt(400.0 * t + 800.0)


class Fleet:
    def __init__(self, x, y, th, rows, src, w):
        self.x0 = np.array(x, float)
        self.y0 = np.array(y, float)
        self.th0 = np.array(th, float)
        self.n = len(self.x0) - 1
        rows = np.asarray(rows, np.int64)
        self.src = np.asarray(src, np.int64)
        self.w = np.asarray(w, float)
        self.dst = np.repeat(np.arange(1, self.n + 1), np.diff(rows))

    def feedback(self, x, y, th):
        xt = np.cos(th) * x + np.sin(th) * y
        eth = np.bincount(self.dst, self.w * (th[self.dst] - th[self.src]), minlength=self.n + 1)
        ext = np.bincount(self.dst, self.w * (xt[self.dst] - xt[self.src]), minlength=self.n + 1)
        dv, dw = -KV * ext, -KW * eth
        dv[0] = dw[0] = 0.0  # the leader
        return dv, dw


def paper_fleet():
    """The paper's example (scenarios/paper.yaml), shifted by the offsets."""
    pi = math.pi
    poses = [(-0.33, -0.4, -pi / 6), (0.92, 0.2, pi / 3), (-0.15, 0.88, 2 * pi / 3), (-1.18, 1.0, pi / 2)]
    offs = [(-1, 0), (0, 1), (1, 0), (0, -1)]
    x = [0.0] + [p[0] - o[0] for p, o in zip(poses, offs)]
    y = [-6.25] + [p[1] - o[1] for p, o in zip(poses, offs)]
    th = [0.0] + [p[2] for p in poses]
    # in-neighbours (j ascending): 1 <- 0, 4; 2 <- 1; 3 <- 1, 2; 4 <- 3
    rows, src = [0, 2, 3, 5, 6], [0, 4, 1, 1, 2, 3]
    return Fleet(x, y, th, rows, src, [1.0] * 6)


def dumped_fleet(prefix):
    """A large fleet written by cotrack_fleet_run --dump-setup PREFIX (zero offsets)."""
    init = np.fromfile(prefix + ".init.f64").reshape(-1, 3)
    rows = np.fromfile(prefix + ".rows.u32", dtype=np.uint32)
    src = np.fromfile(prefix + ".src.i32", dtype=np.int32)
    w = np.fromfile(prefix + ".w.f64")
    x = np.concatenate([[0.0], init[:, 0]])
    y = np.concatenate([[-6.25], init[:, 1]])
    th = np.concatenate([[0.0], init[:, 2]])
    return Fleet(x, y, th, rows, src, w)


def load_fleet(case):
    return paper_fleet() if case == "paper" else dumped_fleet(case)


def max_pose_error(x, y, th, path):
    """max |difference| against poses (N+1)x3 written by cotrack (shifted)."""
    ref = np.fromfile(path).reshape(-1, 3)
    return float(max(np.max(np.abs(x - ref[:, 0])), np.max(np.abs(y - ref[:, 1])), np.max(np.abs(th - ref[:, 2]))))


def report(**kw):
    print(json.dumps(kw))
    sys.stdout.flush()


def timer():
    return time.perf_counter()
