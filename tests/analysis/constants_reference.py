#!/usr/bin/python3
"""Independent NumPy reference for cotrack's certificate constants.

Usage:
    /usr/bin/python3 constants_reference.py RESULTS.json   compare C++ results to NumPy
    /usr/bin/python3 constants_reference.py --self-test     check this reference itself

RESULTS.json (written by tests/analysis/constants_numpy_test.cpp) holds
    inputs: the raw inputs H, kv, komega, M, omega_bar, T, mu, T0
    leader: optional, {"kind": "paper_omega0", "horizon": h} -> also recompute omega_bar,
            T = 2 pi / omega_bar and mu from the closed form of the paper's leader
    cpp:    graph / constants / bounds / kexp as computed by the C++ library
Everything is recomputed here from the raw inputs with NumPy (and mpmath where the
paper's formula cancels) along the paper's formulas, and every value is compared to
1e-10 relative. Each comparison is printed. Exit status 0 iff all agree.

The implementation is deliberately different from the C++ one where it can be:
D from numpy.linalg.solve, lambda_min(Q) by eigvalsh, norms by numpy.linalg.norm(., 2),
C0 from numpy.roots of the stationarity polynomial C2 s^2 - 2 C1 s - C2 (s = sqrt W),
cross-checked by scipy's bounded scalar minimiser, T2*_b by the paper's literal formula
in 50-digit mpmath arithmetic, theta_limit from numpy.linalg.eigvals.
"""
import json
import math
import sys

import numpy as np

REL = 1e-10


# --------------------------------------------------------------------------------------
def reference(inp):
    """Every constant of the paper, from the raw inputs (dict)."""
    H = np.array(inp["H"], dtype=float)
    kv, kw = float(inp["kv"]), float(inp["komega"])
    M, wb = float(inp["M"]), float(inp["omega_bar"])
    T, mu, T0 = float(inp["T"]), float(inp["mu"]), float(inp["T0"])
    n = H.shape[0]
    one = np.ones(n)

    # Step 1 of Theorem 1: D = diag(xi/eta), eta = H^-1 1, xi = H^-T 1, Q = DH + H^T D.
    eta = np.linalg.solve(H, one)
    xi = np.linalg.solve(H.T, one)
    assert (eta > 0).all() and (xi > 0).all(), "H is not a nonsingular M-matrix"
    d = xi / eta
    D = np.diag(d)
    Q = D @ H + H.T @ D
    lQ = float(np.linalg.eigvalsh(Q).min())
    assert lQ > 0
    ldmin, ldmax = float(d.min()), float(d.max())
    nH = float(np.linalg.norm(H, 2))
    nDH = float(np.linalg.norm(D @ H, 2))
    eig = np.linalg.eigvals(H)

    r = {"graph": {"D": D, "Q": Q, "eigenvalues_H": eig, "lambda_min_Q": lQ,
                   "lambda_min_D": ldmin, "lambda_max_D": ldmax, "norm_H": nH,
                   "norm_DH": nDH}}

    # Claim 1 (Appendix).
    eps = (T / mu) * (wb + kv * wb * ldmax)
    gamma = max(2.0 / (kv * lQ) * (kv * eps * wb * nH ** 2 / 2.0 + eps * wb * ldmax / 2.0
                                   + 2.0 * wb ** 2 * ldmax) - 1.0, wb)
    C1 = 2.0 * kw * wb * nH
    C2 = 2.0 * math.sqrt(2.0) * kw * M * (1.0 + gamma + T * wb + wb) * math.sqrt(ldmax) * nH

    # C0 = max_{W>=0} (C1 W + C2 sqrt W)/(1 + W): stationary points in s = sqrt(W) are the
    # roots of C2 s^2 - 2 C1 s - C2; compare with the W -> infinity limit C1.
    f = lambda s: (C1 * s * s + C2 * s) / (1.0 + s * s)
    if C2 > 0:
        roots = np.roots([C2, -2.0 * C1, -C2])
        s_star = max(float(z.real) for z in roots if abs(z.imag) == 0.0 and z.real > 0)
        C0 = max(f(s_star), C1)
        W_star = s_star ** 2
        # Independent numeric check (not the reference value): scipy's bounded minimiser.
        from scipy.optimize import minimize_scalar
        res = minimize_scalar(lambda s: -f(s), bounds=(0.0, 10.0 * s_star + 10.0),
                              method="bounded", options={"xatol": 1e-12})
        assert -res.fun <= C0 * (1 + 1e-14) and abs(-res.fun - C0) <= 1e-9 * C0, \
            f"C0 closed form {C0} vs scipy {-res.fun}"
    else:
        C0, W_star = C1, math.inf

    C0bar = mu / (T * (1.0 + T * wb + 2.0 * gamma))
    sigma = 2.0 * C0 ** 2 / (lQ * kw * C0bar)
    C3 = min(C0bar / 4.0, kw * lQ / (4.0 * ldmax))
    h1 = kw * lQ / ldmax
    h2 = 2.0 * kw ** 2 * nH * nDH / ldmin
    C4 = 2.0 * kv * (1.0 + gamma + T * wb + wb) * math.sqrt(ldmax) * nH
    L1 = kv * nH * math.sqrt(ldmax / ldmin)
    L2 = 2.0 * kw * M * nH * math.sqrt(ldmax / ldmin)
    L3 = math.sqrt(2.0 / ldmin) * (kv * nH + kw * C0bar * nH / (4.0 * C1) + wb)
    C5 = math.sqrt(2.0) * kw * M * nH
    r["constants"] = dict(epsilon=eps, gamma=gamma, C0=C0, C0bar=C0bar, C1=C1, C2=C2, C3=C3,
                          C4=C4, C5=C5, L1=L1, L2=L2, L3=L3, sigma=sigma, h1=h1, h2=h2,
                          W_at_C0=W_star)

    # Theorem 3 / Remark after Section IV.
    T1 = h1 / h2
    T2a = 3.0 * C0bar / (4.0 * C2) if C2 > 0 else math.inf
    T2b = t2b_literal(C0bar, C2, C4, L3, C5)
    T2 = min(T2a, T2b)
    Ts = min(T1, T2)
    theta = float(min(2.0 * z.real / (kw * abs(z) ** 2) for z in eig))
    rho = math.exp(-h1 * T0 / 2.0) * (1.0 - h2 * T0 / h1) + h2 * T0 / h1
    C6 = C4 * C5 * T0 ** 2 + (C4 * L3 + C2) * T0
    if T0 < T2:
        chi = math.exp(-3.0 / 8.0 * C0bar * T0) * (1.0 - 4.0 * C6 / (3.0 * C0bar)) \
            + 4.0 * C6 / (3.0 * C0bar)
    else:
        chi = math.nan
    r["bounds"] = dict(T1_star=T1, T2_star=T2, T2_star_a=T2a, T2_star_b=T2b, T_star=Ts,
                       theta_limit=theta, rho=rho, chi=chi, C6=C6)

    # Theorem 2: M0(r0) via delta1, delta2, delta, delta_bar, Delta0.
    def kexp(r0):
        a = max(mu / (T * C0bar), sigma)
        d1 = math.sqrt(ldmax / ldmin * r0 ** 2 + 16.0 * math.sqrt(ldmax * a) / ldmin * r0)
        x = ldmax * a * r0 ** 2
        with np.errstate(over="ignore"):
            # 2e^x - 2 literally; for small x this cancels, so use mpmath there.
            if x < 1e-3:
                import mpmath
                mpmath.mp.dps = 40
                two_e = float(2 * mpmath.exp(mpmath.mpf(x)) - 2)
            else:
                two_e = float(2.0 * np.exp(x) - 2.0)
        d2 = math.sqrt(two_e / (ldmin * min(1.0, sigma)))
        dl = max(d1, d2)
        dbar = C1 * math.sqrt(ldmax / 2.0) * dl + C2
        Delta0 = 2.0 * T / (mu * kw * lQ) * dbar ** 2
        low = min(1.0, 2.0 * T * C2 ** 2 / (mu * kw * lQ))
        M0 = math.sqrt(max(mu / (T * C0bar), Delta0) * ldmax / (low * ldmin)) * r0 \
            if r0 > 0 else 0.0
        return dict(delta1=d1, delta2=d2, delta=dl, delta_bar=dbar, Delta0=Delta0, M0=M0)

    r["kexp"] = kexp
    return r


def t2b_literal(C0bar, C2, C4, L3, C5):
    """(-C2 - C4 L3 + sqrt((C2 + C4 L3)^2 + 3 C0bar C4 C5)) / (2 C4 C5), as printed."""
    if C4 * C5 == 0:
        return 3.0 * C0bar / (4.0 * (C2 + C4 * L3))
    import mpmath
    mpmath.mp.dps = 50
    C0bar, C2, C4, L3, C5 = (mpmath.mpf(v) for v in (C0bar, C2, C4, L3, C5))
    b = C2 + C4 * L3
    return float((-b + mpmath.sqrt(b * b + 3 * C0bar * C4 * C5)) / (2 * C4 * C5))


# --------------------------------------------------------------------------------------
class Comparer:
    def __init__(self, left="cpp", right="numpy"):
        self.failures = 0
        self.count = 0
        self.left, self.right = left, right

    def value(self, name, cpp, ref, rel=REL):
        cpp = decode(cpp)
        self.count += 1
        if math.isnan(ref) or math.isnan(cpp):
            ok = math.isnan(ref) and math.isnan(cpp)
            err = 0.0 if ok else math.inf
        elif math.isinf(ref) or math.isinf(cpp):
            ok = cpp == ref
            err = 0.0 if ok else math.inf
        else:
            err = abs(cpp - ref) / max(abs(ref), 1e-300)
            ok = err <= rel or cpp == ref
        print(f"  {'ok  ' if ok else 'FAIL'} {name:<26} {self.left}={cpp:<24.17g} {self.right}={ref:<24.17g} "
              f"rel={err:.2e}")
        if not ok:
            self.failures += 1

    def matrix(self, name, cpp, ref, rel=REL):
        cpp = np.array(cpp, dtype=float)
        ref = np.asarray(ref, dtype=float)
        self.count += 1
        ok = cpp.shape == ref.shape
        err = math.inf
        if ok:
            scale = max(float(np.abs(ref).max()), 1e-300)
            err = float(np.abs(cpp - ref).max()) / scale
            ok = err <= rel
        print(f"  {'ok  ' if ok else 'FAIL'} {name:<26} shape={ref.shape} max rel={err:.2e}")
        if not ok:
            self.failures += 1


def decode(v):
    if isinstance(v, str):
        return {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}[v]
    return float(v)


def sort_complex(z):
    return sorted((complex(x) for x in z), key=lambda c: (round(c.real, 9), round(c.imag, 9)))


# --------------------------------------------------------------------------------------
def paper_leader(horizon):
    """omega_bar, T = 2 pi / omega_bar and mu of omega0 = 0.8 - 1/sqrt(400 t + 800)."""
    w = lambda t: 0.8 - 1.0 / np.sqrt(400.0 * t + 800.0)
    wd = lambda t: 200.0 * (400.0 * t + 800.0) ** -1.5
    t = np.linspace(0.0, horizon, 100001)
    # omega0 > 0 increasing, its derivative > 0 decreasing: sup at the ends.
    assert np.all(np.diff(w(t)) > 0) and np.all(np.diff(wd(t)) < 0) and w(0.0) > 0
    wbar = max(w(horizon), wd(0.0))
    T = 2.0 * math.pi / wbar

    def G(tau):  # antiderivative of omega0^2
        u = 400.0 * tau + 800.0
        return 0.64 * tau - 1.6 * 2.0 * np.sqrt(u) / 400.0 + np.log(u) / 400.0

    ts = np.linspace(0.0, horizon - T, 20001)
    F = G(ts + T) - G(ts)
    assert int(np.argmin(F)) == 0
    # mu = F(0) by the closed form, cross-checked with scipy.integrate.quad.
    mu = float(G(T) - G(0.0))
    from scipy.integrate import quad
    q, _ = quad(lambda s: w(s) ** 2, 0.0, T, epsabs=0, epsrel=1e-13, limit=200)
    assert abs(q - mu) <= 1e-12 * mu, (q, mu)
    return wbar, T, mu


def compare(path):
    with open(path) as fh:
        data = json.load(fh)
    inp, cpp = data["inputs"], data["cpp"]
    cmp = Comparer()
    print(f"constants_reference: {path}")
    print(f"  inputs: kv={inp['kv']} komega={inp['komega']} M={inp['M']} "
          f"omega_bar={inp['omega_bar']!r} T={inp['T']!r} mu={inp['mu']!r} T0={inp['T0']}")

    leader = data.get("leader")
    if leader and leader.get("kind") == "paper_omega0":
        print("leader (closed form of the paper's omega0):")
        wbar, T, mu = paper_leader(float(leader["horizon"]))
        cmp.value("omega_bar", inp["omega_bar"], wbar)
        cmp.value("T (2 pi/omega_bar)", inp["T"], T)
        cmp.value("mu", inp["mu"], mu)

    ref = reference(inp)
    print("graph certificate:")
    g = cpp["graph"]
    for key in ("D", "Q"):
        cmp.matrix(key, g[key], ref["graph"][key])
    ev_c = sort_complex(complex(a, b) for a, b in g["eigenvalues_H"])
    ev_r = sort_complex(ref["graph"]["eigenvalues_H"])
    for i, (a, b) in enumerate(zip(ev_c, ev_r)):
        cmp.value(f"eig(H)[{i}].re", a.real, b.real, rel=1e-12)
        cmp.value(f"eig(H)[{i}].im", a.imag, b.imag, rel=1e-12) if b.imag != 0 else \
            cmp.value(f"eig(H)[{i}].im", abs(a.imag), 0.0)
    for key in ("lambda_min_Q", "lambda_min_D", "lambda_max_D", "norm_H", "norm_DH"):
        cmp.value(key, g[key], ref["graph"][key])
    print("constants:")
    for key, v in ref["constants"].items():
        cmp.value(key, cpp["constants"][key], v)
    print("sampling bounds:")
    for key, v in ref["bounds"].items():
        cmp.value(key, cpp["bounds"][key], v)
    print("K-exponential bound M0(r0):")
    for row in cpp["kexp"]:
        r0 = float(row["r0"])
        k = ref["kexp"](r0)
        for key, v in k.items():
            cmp.value(f"{key}(r0={r0:g})", row[key], v)
    print(f"constants_reference: {cmp.count - cmp.failures}/{cmp.count} agree to {REL:g}")
    return 0 if cmp.failures == 0 else 1


# --------------------------------------------------------------------------------------
def self_test():
    """The reference on H = [a] against the hand-derived closed forms."""
    a, kv, kw, M, wb, T, mu, T0 = 2.0, 1.5, 0.7, 3.0, 0.6, 5.0, 1.2, 0.01
    r = reference(dict(H=[[a]], kv=kv, komega=kw, M=M, omega_bar=wb, T=T, mu=mu, T0=T0))
    cmp = Comparer("reference", "by-hand")
    print("self-test: one follower pinned to the leader, H = [a]")
    eps = T / mu * wb * (1 + kv)
    gamma = max((kv * eps * wb * a * a / 2 + eps * wb / 2 + 2 * wb * wb) / (kv * a) - 1, wb)
    g1 = 1 + gamma + T * wb + wb
    C1, C2 = 2 * kw * wb * a, 2 * math.sqrt(2) * kw * M * g1 * a
    C0 = (C1 + math.hypot(C1, C2)) / 2
    C0bar = mu / (T * (1 + T * wb + 2 * gamma))
    C4, C5 = 2 * kv * g1 * a, math.sqrt(2) * kw * M * a
    L3 = math.sqrt(2) * (kv * a + C0bar / (8 * wb) + wb)
    expected = dict(epsilon=eps, gamma=gamma, C1=C1, C2=C2, C0=C0, C0bar=C0bar,
                    sigma=C0 ** 2 / (a * kw * C0bar), C3=min(C0bar / 4, kw * a / 2),
                    h1=2 * a * kw, h2=2 * kw * kw * a * a, C4=C4, L1=kv * a, L2=2 * kw * M * a,
                    L3=L3, C5=C5, W_at_C0=((C1 + math.hypot(C1, C2)) / C2) ** 2)
    cmp.value("gamma (by hand 3.615)", r["constants"]["gamma"], 3.615, rel=1e-13)
    for key, v in expected.items():
        cmp.value(key, r["constants"][key], v, rel=1e-13)
    q = T0 * kw * a
    b = r["bounds"]
    cmp.value("T1_star = 1/(kw a)", b["T1_star"], 1 / (kw * a), rel=1e-13)
    cmp.value("theta = 2/(kw a)", b["theta_limit"], 2 / (kw * a), rel=1e-13)
    cmp.value("rho", b["rho"], math.exp(-kw * a * T0) * (1 - q) + q, rel=1e-13)
    # The rationalised form of T2*_b (what the C++ uses) equals the literal one.
    beta = C2 + C4 * L3
    rationalised = 3 * C0bar / (2 * (beta + math.sqrt(beta ** 2 + 3 * C0bar * C4 * C5)))
    cmp.value("T2*_b rationalised", rationalised, b["T2_star_b"], rel=1e-13)
    # W3 closed form vs quadrature.
    from scipy.integrate import quad
    for w2 in (0.01, 0.5, 3.0, 20.0):
        qv, _ = quad(lambda s: (math.exp(s) - 1) / math.exp(s), 0, w2, epsabs=0, epsrel=1e-13)
        cmp.value(f"W3({w2})", w2 + math.expm1(-w2), qv, rel=1e-12)
    print(f"self-test: {cmp.count - cmp.failures}/{cmp.count} agree")
    return 0 if cmp.failures == 0 else 1


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        sys.exit(self_test())
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(compare(sys.argv[1]))
