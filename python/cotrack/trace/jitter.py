"""Where a node's sampling jitter comes from, read off the kernel's own trace.

A node's control thread sleeps to each due instant (t_k, a command) with
clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME): an hrtimer whose ``hrtimer_start`` event
carries the absolute expiry on the realtime clock, i.e. the due instant itself. Following
that timer through tracefs splits the lateness of each wake-up into three parts:

    expired  = the timer's expiry (``hrtimer_expire_entry``, now= on the realtime clock) − due
    woken    = the thread's ``sched_wakeup`` − due
    running  = the thread's ``sched_switch`` in − due

``expired`` late means no CPU took the timer interrupt in time (on a virtual machine: the
vCPU was not running); ``running`` late after an on-time ``woken`` means the thread was
queued behind another task. With several control threads per host (cotrack node
--control-threads) a due instant is served by whichever runs first, so an instant's lateness
is the least ``running`` over its threads. The trace's own timestamps are on CLOCK_MONOTONIC
(trace_clock ``mono``); each timer expiry gives the offset to the realtime clock.

``parse`` reads the text of /sys/kernel/tracing/trace; ``instants`` pairs the events;
``summary`` gives plain numbers. scripts/trace-jitter records a launch and prints them.
"""

from __future__ import annotations

import collections
import dataclasses
import re

_LINE = re.compile(r"^\s*(?P<comm>.+?)-(?P<pid>\d+)\s+\[(?P<cpu>\d+)\]\s+\S+\s+(?P<ts>\d+\.\d+): (?P<event>\w+): (?P<rest>.*)$")
_REALTIME_NS = 10**17  # an hrtimer expiry above this is on the realtime clock (since 1973)


@dataclasses.dataclass
class Event:
    ts_ns: int  # the trace's clock (mono), integer: realtime ns (~1.7e18) would lose 256 ns in a float
    cpu: int
    comm: str
    pid: int
    name: str
    fields: dict


@dataclasses.dataclass
class Wake:
    """One control thread's wake-up for one due instant; lateness in seconds after it."""
    tid: int
    cpu: int
    expired_s: float
    woken_s: float | None = None
    running_s: float | None = None
    held_by: collections.Counter = dataclasses.field(default_factory=collections.Counter)


def _fields(rest: str) -> dict:
    out = {}
    for m in re.finditer(r"(\w+)=(\S+)", rest):
        out[m.group(1)] = m.group(2)
    return out


def parse(lines) -> list[Event]:
    """The events of a tracefs text trace (other lines, e.g. its header, are skipped)."""
    events = []
    for line in lines:
        m = _LINE.match(line)
        if m:
            sec, frac = m["ts"].split(".")
            ts_ns = int(sec) * 10**9 + int((frac + "000000000")[:9])
            events.append(Event(ts_ns, int(m["cpu"]), m["comm"], int(m["pid"]), m["event"], _fields(m["rest"])))
    return events


def instants(events: list[Event], tids: set[int]) -> dict[int, list[Wake]]:
    """Due instant (realtime ns) → the wake-ups of the threads `tids` for it.

    While a woken thread waits to run, the time each other task holds the CPU it was woken on
    is added to its ``held_by`` (task name/pid → seconds)."""
    armed = {}    # hrtimer address → (due ns, tid)
    pending = {}  # tid → (due ns, Wake, realtime − trace offset in ns)
    running = {}  # cpu → (since ts_ns, "comm/pid")
    out: dict[int, list[Wake]] = collections.defaultdict(list)
    for e in events:
        f = e.fields
        if e.name == "hrtimer_start" and e.pid in tids and f.get("function") == "hrtimer_wakeup" \
                and f.get("mode", "").startswith("ABS"):
            armed[f["hrtimer"]] = (int(f["softexpires"]), e.pid)
        elif e.name == "hrtimer_expire_entry" and f.get("hrtimer") in armed:
            due, tid = armed.pop(f["hrtimer"])
            now = int(f["now"])
            if now < _REALTIME_NS:
                continue
            w = Wake(tid, e.cpu, (now - due) * 1e-9)
            out[due].append(w)
            pending[tid] = (due, w, now - e.ts_ns)
        elif e.name == "sched_wakeup" and f.get("pid") and int(f["pid"]) in pending:
            due, w, off = pending[int(f["pid"])]
            if w.woken_s is None:
                w.woken_s = (e.ts_ns + off - due) * 1e-9
                w.cpu = int(f.get("target_cpu", w.cpu))
        elif e.name == "sched_switch":
            nxt, nxt_name = int(f["next_pid"]), f"{f['next_comm']}/{f['next_pid']}"
            prev = running.get(e.cpu)
            if prev is not None:
                for due, w, off in pending.values():
                    if w.woken_s is not None and w.cpu == e.cpu and not prev[1].endswith("/0"):  # idle holds nothing
                        woke_ns = due + round(w.woken_s * 1e9) - off
                        w.held_by[prev[1]] += max(0, e.ts_ns - max(prev[0], woke_ns)) * 1e-9
            running[e.cpu] = (e.ts_ns, nxt_name)
            if nxt in pending:
                due, w, off = pending.pop(nxt)
                w.running_s = (e.ts_ns + off - due) * 1e-9
    return out


def summary(by_instant: dict[int, list[Wake]], late_s: float = 1e-3) -> dict:
    """Plain numbers: the instants' lateness (the first thread to run), how many were late,
    how many a second thread saved, how many had every timer expire late, and who held the
    CPUs of the threads that were queued late."""
    served = []
    saved = every_timer_late = 0
    held = collections.Counter()
    for wakes in by_instant.values():
        ran = [w.running_s for w in wakes if w.running_s is not None]
        if not ran:
            continue
        first = min(ran)
        served.append(first)
        if first < late_s and any(r >= late_s for r in ran):
            saved += 1
        if first >= late_s:
            if all(w.expired_s >= late_s for w in wakes):
                every_timer_late += 1
            for w in wakes:
                held.update(w.held_by)
    served.sort()

    def q(p):
        return served[min(len(served) - 1, int(p * (len(served) - 1) + 0.5))] if served else 0.0

    return {"instants": len(served), "p50_s": q(0.5), "p99_s": q(0.99), "max_s": served[-1] if served else 0.0,
            "late": sum(1 for s in served if s >= late_s), "saved_by_another_thread": saved,
            "late_with_every_timer_late": every_timer_late,
            "held_cpu_s": dict(held.most_common(8))}
