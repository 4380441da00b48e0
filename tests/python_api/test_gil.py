"""Every run releases the GIL and honours Ctrl-C; memory does not grow run after run.
Run serially by ctest (RUN_SERIAL): the Ctrl-C checks bound how late KeyboardInterrupt comes."""

import os
import signal
import threading
import time
import unittest

import cotrack
from test_api import VALID


def ticks_during(call):
    """Runs `call()` in this thread while another Python thread records the time every
    millisecond or so; returns how many of its ticks fell in the middle half of the call, and
    the call's length. A call that holds the GIL leaves the other thread no bytecode to run
    until it returns, so none of its ticks can fall inside (only within a switch interval of
    the start, before the call is entered); a call that releases it leaves it ticking."""
    ticks, stop, started = [], threading.Event(), threading.Event()

    def ticker():
        started.set()
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    thread = threading.Thread(target=ticker)
    thread.start()
    started.wait()
    t0 = time.monotonic()
    call()
    t1 = time.monotonic()
    stop.set()
    thread.join()
    quarter = (t1 - t0) / 4
    return sum(1 for t in ticks if t0 + quarter < t < t1 - quarter), t1 - t0


class GilAndSignals(unittest.TestCase):
    """Every run releases the GIL and honours Ctrl-C."""

    def test_another_thread_runs_python_while_a_run_is_in_the_library(self):
        # The method can fail: a builtin that holds the GIL (sum over a range, all in C) leaves
        # the ticker nothing in the middle of its call.
        # It is made long enough (a fifth of a second at least) for its middle half to be far
        # from a switch interval (5 ms) at either end.
        n, span = 5_000_000, 0.0
        while span < 0.2:
            held, span = ticks_during(lambda: sum(range(n)))
            n *= 2
        self.assertEqual(held, 0, f"{held} ticks during a call that holds the GIL ({span:.2f} s)")
        for engine, t_final in (("general", 4000), ("fleet", 400000)):
            with self.subTest(engine):
                s = cotrack.paper_scenario({"simulation.t_final": t_final, "simulation.output_period": 1})
                ticked, span = ticks_during(lambda: cotrack.simulate(s, engine=engine))
                self.assertGreater(ticked, 0, f"no Python ran in the middle {span / 2:.2f} s of a {span:.2f} s run")

    def test_one_scenario_in_many_threads_runs_as_in_one(self):
        # The leader's expressions may not be evaluated by two threads at once: a call that
        # finds the scenario busy runs a copy of it. Every thread's run is the sequential one.
        for engine in ("general", "fleet"):
            s = cotrack.paper_scenario({"simulation.t_final": 20})
            alone = cotrack.simulate(s, engine=engine)
            runs = [None] * 4

            def simulate(k):
                runs[k] = cotrack.simulate(s, engine=engine)

            threads = [threading.Thread(target=simulate, args=(k,)) for k in range(4)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            for run in runs:
                self.assertEqual(run.poses.tobytes(), alone.poses.tobytes())
                self.assertEqual(run.summary, alone.summary)

    def test_a_thousand_runs_grow_memory_by_less_than_a_mebibyte(self):
        s = cotrack.load_scenario(VALID)

        def rss():
            with open("/proc/self/statm") as f:
                return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")

        for _ in range(100):  # warm up: allocator pools, module caches
            cotrack.simulate(s)
        before = rss()
        for _ in range(1000):
            run = cotrack.simulate(s)
        del run
        grown = rss() - before
        self.assertLess(grown, 1 << 20, f"grew by {grown} bytes")

    def interrupted(self, call):
        """Ctrl-C (SIGINT to this process) 0.1 s after `call(progress)` has started running;
        returns how long KeyboardInterrupt took to arrive."""
        started, sent = threading.Event(), []

        def interrupt():
            self.assertTrue(started.wait(30))
            time.sleep(0.1)
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)

        sender = threading.Thread(target=interrupt)
        sender.start()
        with self.assertRaises(KeyboardInterrupt):
            call(lambda fraction: started.set())
            time.sleep(5)  # (not reached: the run takes several seconds)
        raised = time.perf_counter()
        sender.join()
        self.assertTrue(sent)
        return raised - sent[0]

    def test_ctrl_c_interrupts_a_long_run_promptly(self):
        for engine, t_final, dt in (("general", 5000, 0.04), ("fleet", 500000, 4)):  # several seconds each
            with self.subTest(engine):
                s = cotrack.paper_scenario({"simulation.t_final": t_final, "simulation.output_period": dt})
                late = self.interrupted(lambda p: cotrack.simulate(s, engine=engine, progress=p))
                self.assertLess(late, 0.5, "KeyboardInterrupt came late")
        with self.subTest("fleet"):
            late = self.interrupted(lambda p: cotrack.fleet(robots=20000, progress=p, threads=1))
            self.assertLess(late, 0.5)
        with self.subTest("sweep"):
            late = self.interrupted(lambda p: cotrack.sweep(cotrack.paper_scenario(), runs=100000, seed=1,
                                                            threads=1, progress=p))
            self.assertLess(late, 1.0)  # a sweep stops after the run in progress (about 1 ms each)

    def test_a_progress_callback_that_raises_stops_the_run(self):
        seen = []

        def progress(fraction):
            seen.append(fraction)
            if fraction > 0.2:
                raise RuntimeError("enough")

        with self.assertRaisesRegex(RuntimeError, "enough"):
            cotrack.simulate(cotrack.paper_scenario({"simulation.t_final": 2000}), engine="general", progress=progress)
        self.assertLess(seen[-1], 0.5)
        self.assertEqual(seen, sorted(seen))


if __name__ == "__main__":
    unittest.main()
