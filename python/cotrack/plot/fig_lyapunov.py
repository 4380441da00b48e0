r"""The Lyapunov figure, from lyapunov.csv (and summary.json's ``lyapunov`` checks).

Top: $V_0$, $W_1$ and $\Omega$ against time on a log scale (the functions of the proof
of Theorem 1 / Theorem 3). Middle: the $\mathcal{K}$-exponential envelope
$M_0(r_0)e^{-C_3 t}$ of Theorem 2 against the norm $\|[\bar x, \bar y, \bar\theta](t)\|$
it bounds — or, where $M_0(r_0)$ overflows (the paper's example: $r_0 = 13.4$), a note
that the bound cannot be drawn. Bottom: the three checks of ``cotrack run --lyapunov``,
each with its verdict; a check that does not apply names the hypothesis that fails on this
run, and what the run shows anyway (e.g. $V_0$ at the sampling instants, computed here
from lyapunov.csv). Legends stand beside the panels.

gids: 'V0', 'W1', 'Omega', 'norm', 'kexp-bound', 'kexp-unbounded' (the note), 'checks'.
"""

import math

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from cotrack.plot import style

LOG_FLOOR = 1e-300

FUNCTIONS = (
    # neutral colours (robot colours are reserved for robots), told apart by line style
    ("V0", r"$V_0$", "-", "#000000"),
    ("W1", r"$W_1$", "--", "#6e6e6e"),
    ("Omega", r"$\Omega$", (0, (5, 1.5, 1, 1.5)), "#2b2b2b"),
)

LAW_WORDS = {"sampled": "the sampled law", "continuous": "the continuous law",
             "naive-hold": "the naive hold", "naive_hold": "the naive hold"}


def _positive(values):
    values = np.asarray(values, dtype=float)
    return np.where(values > LOG_FLOOR, values, np.nan)


def _g(value):
    return "—" if value is None else f"{value:.3g}"


def sampled_v0_ratio(table, period):
    """Largest V0(t_{k+1}) / V0(t_k) over consecutive rows of lyapunov.csv that fall on
    sampling instants t_k = k T0 (None if fewer than two rows do, or V0 is 0)."""
    if not period or period <= 0:
        return None
    t = np.asarray(table["t"], dtype=float)
    k = t / period
    on = np.abs(k - np.round(k)) < 1e-9 * np.maximum(1.0, k)
    v0 = np.asarray(table["V0"], dtype=float)[on]
    steps = np.round(k[on])
    if len(v0) < 2:
        return None
    prev, nxt, gap = v0[:-1], v0[1:], np.diff(steps)
    keep = (prev > 0) & np.isfinite(prev) & np.isfinite(nxt) & (gap >= 1)
    if not np.any(keep):
        return None
    # per sampling step, so rows every m samples compare as m steps
    return float(np.max((nxt[keep] / prev[keep]) ** (1.0 / gap[keep])))


def check_lines(run, table):
    """The text of the three checks: [(claim, verdict)] from summary.json's ``lyapunov``."""
    summary = run.summary if run is not None else {}
    checks = (summary or {}).get("lyapunov") or {}
    if not checks:
        return [("checks", "summary.json holds no Lyapunov checks (run with --lyapunov)")]
    law = (summary or {}).get("law")
    period = (summary or {}).get("period_s")
    rho = checks.get("rho")
    this = LAW_WORDS.get(law, law or "this law")

    def verdict(c):
        if not c:
            return None
        if c.get("applies"):
            n, bad = c.get("comparisons", 0), c.get("violations", 0)
            if n == 0:
                return "NOT COMPARED at any sample (a side not finite)"
            if bad == 0:
                return f"holds over {n} comparisons (worst margin {_g(c.get('worst_margin'))})"
            return f"VIOLATED {bad} times of {n} (worst margin {_g(c.get('worst_margin'))} at t = {_g(c.get('worst_at'))} s)"
        return None

    out = []
    c = checks.get("omega_nonincreasing") or {}
    text = verdict(c)
    if text is None:
        text = f"not checked: (der-omega) is proven for the continuous law, this run is {this}"
        n, worst = c.get("comparisons", 0), c.get("worst_margin")
        if n and worst is not None:
            text += (f"; observed: Ω fell at each of {n} output steps" if worst <= 0 else
                     f"; observed: Ω rose by up to {worst:.3g} (t = {_g(c.get('worst_at'))} s)")
    out.append((r"$\Omega$ non-increasing (der-omega)", text))

    c = checks.get("v0_contraction") or {}
    text = verdict(c)
    if text is None:
        if law != "sampled":
            text = f"not checked: (sp-rho) is proven for the sampled law, this run is {this}"
        else:
            text = (f"not checked: its proof (Theorem 3, step 1) needs $T_0 < T_1^*$; here "
                    f"$T_0$ = {_g(period)} s ≥ $T_1^*$")
            if rho is not None and rho >= 1:
                text += f", and ϱ($T_0$) = {rho:.5g} ≥ 1 promises no decrease"
        ratio = sampled_v0_ratio(table, period) if law in ("sampled", "naive-hold", "naive_hold") else None
        if ratio is not None:
            text += (f"; observed: $V_0$ fell at every sampling step (largest ratio {ratio:.4g})"
                     if ratio < 1 else f"; observed: $V_0$ rose at a sampling step (ratio up to {ratio:.4g})")
    out.append((r"$V_0(t_{k+1}) \leq \varrho^2 V_0(t_k)$ (sp-rho)", text))

    c = checks.get("kexp_bound") or {}
    text = verdict(c)
    bound = np.asarray(table["kexp_bound"], dtype=float)
    drawable = np.isfinite(bound) & (bound > 0)
    if text is None:
        text = f"not checked: Theorem 2 is proven for the continuous law, this run is {this}"
    if not np.any(drawable):
        text += "; $M_0(r_0)$ = ∞ (overflows a double): the bound says nothing here"
    out.append((r"$\Vert[\bar x,\bar y,\bar\theta]\Vert \leq M_0 e^{-C_3 t}$ (eq-Kexp)", text))
    return out


@style.styled
def lyapunov_figure(run, figsize=(10.0, 9.0), title=None, lyapunov=None):
    """Lyapunov figure of a RunData (or of a lyapunov.csv dict passed as ``lyapunov``)."""
    table = lyapunov if lyapunov is not None else run.lyapunov
    if table is None:
        raise ValueError("the run has no lyapunov.csv")
    t = table["t"]
    fig = Figure(figsize=figsize, layout="constrained")
    top, bottom, notes = fig.subplots(3, 1, gridspec_kw={"height_ratios": [1, 1, 0.62]})
    bottom.sharex(top)
    for key, label, ls, color in FUNCTIONS:
        top.plot(t, _positive(table[key]), linestyle=ls, color=color, label=label, gid=key)
    top.set_yscale("log")
    top.set_ylabel("Lyapunov functions")
    style.legend_outside(top)
    style.ensure_log_ticks(top, "y")
    top.tick_params(labelbottom=False)

    bottom.plot(t, _positive(table["norm"]), color="black", linewidth=1.5,
                label=r"$\Vert[\bar{x}, \bar{y}, \bar{\theta}](t)\Vert$", gid="norm")
    bound = np.asarray(table["kexp_bound"], dtype=float)
    drawable = np.isfinite(bound) & (bound > 0)
    bottom.plot(t, np.where(drawable, bound, np.nan), color=style.NEUTRAL, linestyle="--",
                linewidth=1.5, label=r"$M_0(r_0)\,e^{-C_3 t}$", gid="kexp-bound")
    handles, labels = bottom.get_legend_handles_labels()
    if not np.any(drawable):
        why = "overflows a double" if np.any(np.isinf(bound)) else "is not finite"
        note = f"$M_0(r_0)$ = ∞ ({why}):\nthe bound cannot be drawn"
        bottom.text(0.98, 0.95, note, transform=bottom.transAxes, ha="right", va="top",
                    fontsize=9, color=style.NEUTRAL, gid="kexp-unbounded",
                    bbox={"boxstyle": "round,pad=0.4", "facecolor": "white", "edgecolor": "#cccccc"})
        labels[1] = r"$M_0(r_0)\,e^{-C_3 t}$: not drawn, $M_0$ = ∞"
    elif not np.all(drawable):
        labels[1] += " (not finite in part)"
    style.legend_outside(bottom, handles, labels)
    bottom.set_yscale("log")
    bottom.set_ylabel("norm of the error state")
    bottom.set_xlabel("t (s)")
    bottom.set_xlim(t[0], t[-1])
    style.ensure_log_ticks(bottom, "y")

    notes.axis("off")
    lines = check_lines(run, table)
    rows = ["Checks of the paper's claims along this run (cotrack run --lyapunov):"]
    for claim, text in lines:
        parts = text.split("; ")
        rows.append(f"• {claim}: {parts[0]}")
        rows.extend(f"      {part}" for part in parts[1:])
    notes.text(0.0, 1.0, "\n".join(rows), transform=notes.transAxes, ha="left", va="top",
               fontsize=7.5, gid="checks", linespacing=1.45)
    if title is None:
        title = style.run_title(run) if run is not None else "Lyapunov functions"
    fig.suptitle(title)
    fig.align_ylabels([top, bottom])
    return fig
