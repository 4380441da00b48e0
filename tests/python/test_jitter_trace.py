"""cotrack.trace.jitter (scripts/trace-jitter) on a hand-made tracefs trace whose lateness is
known: two control threads of one host, pinned to CPUs 0 and 1, and two due instants.

Instant A (t = 40 ms): thread 100's timer expires 100 µs late on CPU 1, it is woken 5 µs
later and runs only when the plant's thread (pid 200) leaves CPU 1, 2.1 ms after the instant;
thread 101's timer expires 30 µs late on CPU 0 and it runs at 50 µs. The instant is served at
50 µs, and the second thread saved it.

Instant B (t = 80 ms): both timers expire late (1.5 ms and 1.8 ms: no vCPU ran), so the
instant is late with every timer late.
"""
import unittest

from cotrack.trace import jitter

ORIGIN_NS = 1_700_000_000_000_000_000   # the realtime clock at trace time 1000 s
A, B = ORIGIN_NS + 40_000_000, ORIGIN_NS + 80_000_000


def line(comm, pid, cpu, t_s, event, rest):
    return f"{comm:>16}-{pid:<6} [{cpu:03d}] d..1. {1000 + t_s:.6f}: {event}: {rest}"


def timer(pid, cpu, t_s, addr, due):
    return line("cotrack", pid, cpu, t_s, "hrtimer_start",
                f"hrtimer={addr} function=hrtimer_wakeup expires={due + 1} softexpires={due} mode=ABS was_armed=0")


def expire(pid, cpu, t_s, addr):
    now = ORIGIN_NS + round(t_s * 1e9)
    return line("swapper", 0, cpu, t_s, "hrtimer_expire_entry", f"hrtimer={addr} function=hrtimer_wakeup now={now}")


def wakeup(cpu, t_s, pid):
    return line("swapper", 0, cpu, t_s, "sched_wakeup", f"comm=cotrack pid={pid} prio=120 target_cpu={cpu:03d}")


def switch(cpu, t_s, prev, prev_pid, nxt, nxt_pid):
    return line(prev, prev_pid, cpu, t_s, "sched_switch",
                f"prev_comm={prev} prev_pid={prev_pid} prev_prio=120 prev_state=S ==> "
                f"next_comm={nxt} next_pid={nxt_pid} next_prio=120")


TRACE = [
    "# tracer: nop",
    timer(100, 1, 0.030, "00000000aaaa", A), switch(1, 0.0300, "cotrack", 100, "plant", 200),
    timer(101, 0, 0.030, "00000000bbbb", A), switch(0, 0.0301, "cotrack", 101, "swapper/0", 0),
    expire(100, 1, 0.040100, "00000000aaaa"), wakeup(1, 0.040105, 100),
    expire(101, 0, 0.040030, "00000000bbbb"), wakeup(0, 0.040032, 101),
    switch(0, 0.040050, "swapper/0", 0, "cotrack", 101),
    switch(1, 0.042100, "plant", 200, "cotrack", 100),
    timer(100, 1, 0.050, "00000000cccc", B), timer(101, 0, 0.050, "00000000dddd", B),
    switch(1, 0.0501, "cotrack", 100, "swapper/1", 0), switch(0, 0.0501, "cotrack", 101, "swapper/0", 0),
    expire(100, 1, 0.081500, "00000000cccc"), wakeup(1, 0.081502, 100), switch(1, 0.081600, "swapper/1", 0, "cotrack", 100),
    expire(101, 0, 0.081800, "00000000dddd"), wakeup(0, 0.081802, 101), switch(0, 0.081900, "swapper/0", 0, "cotrack", 101),
]


class JitterTrace(unittest.TestCase):
    def setUp(self):
        self.by = jitter.instants(jitter.parse(TRACE), {100, 101})

    def test_each_wake_up_is_split_into_expiry_wake_and_run(self):
        self.assertEqual(sorted(self.by), [A, B])
        a = {w.tid: w for w in self.by[A]}
        self.assertAlmostEqual(a[100].expired_s, 100e-6, places=9)
        self.assertAlmostEqual(a[100].woken_s, 105e-6, places=7)
        self.assertAlmostEqual(a[100].running_s, 2.1e-3, places=7)
        self.assertAlmostEqual(a[101].expired_s, 30e-6, places=9)
        self.assertAlmostEqual(a[101].running_s, 50e-6, places=7)

    def test_the_task_that_held_the_cpu_is_charged_from_the_wake_up_on(self):
        held = self.by[A][0].held_by if self.by[A][0].tid == 100 else self.by[A][1].held_by
        self.assertAlmostEqual(held["plant/200"], 2.1e-3 - 105e-6, places=7)

    def test_the_summary_counts_the_saved_and_the_vcpu_less_instants(self):
        s = jitter.summary(self.by)
        self.assertEqual(s["instants"], 2)
        self.assertEqual(s["late"], 1)                      # B: 1.6 ms for the first to run
        self.assertAlmostEqual(s["max_s"], 1.6e-3, places=7)
        self.assertEqual(s["saved_by_another_thread"], 1)   # A: 50 µs although the other ran at 2.1 ms
        self.assertEqual(s["late_with_every_timer_late"], 1)
        self.assertEqual(s["held_cpu_s"], {})  # at B the threads' CPUs were idle until they ran

    def test_lines_that_are_not_events_are_skipped(self):
        self.assertEqual(len(jitter.parse(["# tracer: nop", "", "garbage"])), 0)


if __name__ == "__main__":
    unittest.main()
