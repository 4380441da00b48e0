"""Every run releases the GIL and honours Ctrl-C; memory does not grow run after run.
Run serially by ctest (RUN_SERIAL): the timing compares one run with two in parallel."""

import hashlib
import os
import signal
import threading
import time
import unittest

import cotrack
from test_api import VALID


def best(work, repeat=7):
    """The best wall time of `work()` over `repeat` calls."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        work()
        times.append(time.perf_counter() - t0)
    return min(times)


def best_pair(work, repeat=7):
    """The best wall time of `work()` run by two threads at once."""
    def pair():
        threads = [threading.Thread(target=work) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    return best(pair, repeat)


class GilAndSignals(unittest.TestCase):
    """Every run releases the GIL and honours Ctrl-C."""

    def test_two_threads_take_less_than_one_and_a_half_times_one(self):
        s = cotrack.paper_scenario({"simulation.t_final": 1000})

        def simulate():
            cotrack.simulate(s, engine="general")  # about 50 ms a run

        simulate()  # warm up

        def two():
            spans = []

            def timed():
                t0 = time.perf_counter()
                simulate()
                spans.append((t0, time.perf_counter()))

            t0 = time.perf_counter()
            threads = [threading.Thread(target=timed) for _ in range(2)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            return time.perf_counter() - t0, spans

        # The runs overlap in time whatever the load: a run that held the GIL would keep the
        # other thread from even starting its run until it ended.
        _, spans = two()
        (a0, a1), (b0, b1) = spans
        overlap = min(a1, b1) - max(a0, b0)
        self.assertGreater(overlap, 0.8 * min(a1 - a0, b1 - b0), f"the two runs overlap {overlap:.3f} s only")

        # The wall times. The ratio needs a second core free for the second thread: on a machine
        # busy with other work there is none to measure with, and that is said instead of
        # guessed. Each of ten rounds times a probe known to release the GIL (hashlib on 16 MB)
        # alone and in two threads, then a run alone and two in parallel; the rounds where the
        # probe's two threads took at most 1.3x its one had a free core, and there two runs must
        # take less than 1.5x one (the best of those rounds: the machine is shared).
        data = b"x" * (16 << 20)

        def probe():
            hashlib.sha256(data).digest()

        rounds = []
        for _ in range(10):
            probe_ratio = best_pair(probe, 1) / best(probe, 1)
            rounds.append((probe_ratio, best_pair(simulate, 1) / best(simulate, 1)))
        free = [run_ratio for probe_ratio, run_ratio in rounds if probe_ratio <= 1.3]
        if not free:
            load, cores = os.getloadavg()[0], os.cpu_count() or 1
            self.skipTest(f"no free core to measure two threads with: two threads of hashlib took "
                          f"{min(r[0] for r in rounds):.2f}x one at best (load average {load:.2f} on {cores} cores); "
                          f"the runs did overlap: {overlap:.3f} s")
        self.assertLess(min(free), 1.5, f"two runs in parallel against one, in the rounds with a free core: "
                                        f"{', '.join(f'{r:.2f}' for r in free)}")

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
