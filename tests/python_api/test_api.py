"""The Python module against the command line: the same numbers, bit for bit, and the same
refusals with the same messages (docs/python.md). Needs COTRACK_CLI (the cotrack executable)
and cotrack._core importable (tests/python_api/CMakeLists.txt sets both)."""

import csv
import json
import math
import os
import pathlib
import pickle
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import warnings

import numpy as np

import cotrack

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("COTRACK_CLI")
TABLE = json.loads((ROOT / "tests/cli/data/bad_inputs.json").read_text())
VALID = "".join(TABLE["valid"])


def cli(*args, check=True):
    """Runs the cotrack executable; returns (status, stdout, stderr)."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and r.returncode not in (0, 1):
        raise AssertionError(f"cotrack {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
    return r.returncode, r.stdout, r.stderr


def read_csv(path):
    """(header, rows as lists of floats; an empty cell is NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(c) if c != "" else math.nan for c in row] for row in rows[1:]]


def same_bits(test, a, b, what):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    test.assertEqual(a.shape, b.shape, what)
    # bit for bit: the doubles' bytes, NaN included
    if not np.array_equal(a.view(np.uint64), b.view(np.uint64)):
        k = np.argmax(a.view(np.uint64).ravel() != b.view(np.uint64).ravel())
        test.fail(f"{what}: first difference at flat index {k}: {a.ravel()[k]!r} != {b.ravel()[k]!r}")


@unittest.skipUnless(CLI, "COTRACK_CLI is not set")
class SimulateIsTheCli(unittest.TestCase):
    """simulate() equals the CLI's CSV rows bit for bit (and summary.json)."""

    def check_run(self, cli_args, run):
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp) / "out"
            cli("run", *cli_args, "--out", out)
            _, traj = read_csv(out / "trajectory.csv")
            _, errs = read_csv(out / "errors.csv")
            n, nodes = run.poses.shape[:2]
            traj = np.asarray(traj).reshape(n, nodes, 7)
            same_bits(self, traj[:, 0, 0], run.t, "t")
            np.testing.assert_array_equal(traj[0, :, 1], run.robot_ids)
            same_bits(self, traj[:, :, 2:5], run.poses, "poses")
            same_bits(self, traj[:, :, 5:7], run.inputs, "inputs")
            errs = np.asarray(errs).reshape(n, nodes - 1, 8)
            same_bits(self, errs[:, :, 2:5], run.errors, "errors")
            same_bits(self, errs[:, :, 5:8], run.bar_errors, "bar_errors")
            summary = json.loads((out / "summary.json").read_text())
            self.assertEqual(summary, run.summary)
            if (out / "lyapunov.csv").exists():
                header, rows = read_csv(out / "lyapunov.csv")
                rows = np.asarray(rows)
                self.assertIsNotNone(run.lyapunov)
                for k, name in enumerate(header):
                    same_bits(self, rows[:, k], run.lyapunov[name], f"lyapunov {name}")
            else:
                self.assertIsNone(run.lyapunov)
            return summary

    def test_the_paper_with_lyapunov(self):
        run = cotrack.simulate(cotrack.paper_scenario({"simulation.t_final": 20}), lyapunov=True)
        summary = self.check_run(["--set", "simulation.t_final=20", "--lyapunov"], run)
        self.assertTrue(summary["lyapunov"]["available"])
        self.assertIs(run.commanded, run.inputs)  # no drive: the commands are the inputs
        self.assertEqual(run.poses.shape, (501, 5, 3))

    def test_each_engine(self):
        for engine in ("general", "fleet"):
            with self.subTest(engine):
                run = cotrack.simulate(cotrack.paper_scenario({"simulation.t_final": 10}), engine=engine)
                self.assertEqual(run.engine, engine)
                self.assertEqual(run.engine_why, f"--engine {engine}: asked for")
                summary = self.check_run(["--set", "simulation.t_final=10", "--engine", engine], run)
                self.assertEqual(summary.get("run_engine", "general"), engine)
        # auto says why too, whichever engine it takes (never an empty string)
        self.assertTrue(cotrack.simulate(cotrack.paper_scenario({"simulation.t_final": 1})).engine_why.startswith("auto: "))
        lossy = cotrack.paper_scenario({"simulation.t_final": 1, "network.loss": 0.1})
        self.assertTrue(cotrack.simulate(lossy).engine_why.startswith("network.loss: "))

    def test_a_file_with_the_continuous_law_and_an_override(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = pathlib.Path(tmp) / "valid.yaml"
            path.write_text(VALID)
            s = cotrack.load_scenario(path, {"controller.law": "continuous", "simulation.t_final": 3})
            self.check_run([path, "--set", "controller.law=continuous", "--set", "simulation.t_final=3"],
                           cotrack.simulate(s))

    def test_a_lossy_network_and_a_drive(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = pathlib.Path(tmp) / "lossy.yaml"
            path.write_text(VALID + "seed: 5\nnetwork:\n  loss: 0.3\ndrive: turtlebot3-burger\n")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the leader may be faster than the burger's wheels
                run = cotrack.simulate(path)
            summary = self.check_run([path], run)
            self.assertIn("drive", summary)
            # the burger's wheels saturate the laws' commands: what was applied is not what was asked
            self.assertEqual(run.commanded.shape, run.inputs.shape)
            self.assertFalse(np.array_equal(run.commanded, run.inputs))
            self.assertGreater(summary["network"]["total"]["lost"], 0)

    def test_a_diverging_run_keeps_its_outputs(self):
        s = cotrack.paper_scenario({"controller.komega": 1e6})
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            run = cotrack.simulate(s)
        self.assertTrue(run.diverged)
        self.assertTrue(any("beyond the heading limit" in str(w.message) for w in caught))
        summary = self.check_run(["--set", "controller.komega=1e6"], run)
        self.assertTrue(summary["diverged"])

    def test_a_run_diverging_below_the_heading_limit_says_so_as_the_cli_does(self):
        # The hexagon of issue 19 at T0 = 1.6 s, below its heading limit 1.62 s: no note
        # before the run, but the one divergence rule (E above simulation.divergence_bound)
        # stops it on both engines, as `cotrack run` does, at the same time.
        path = ROOT / "tests/cli/data/hexagon.yaml"
        sets = {"controller.period": 1.6, "simulation.output_period": 1.6,
                "analysis.threshold": "{relative: 0.01}"}
        for engine in ("general", "fleet"):
            with self.subTest(engine):
                run = cotrack.simulate(cotrack.load_scenario(path, sets), engine=engine)
                self.assertTrue(run.diverged)
                self.assertEqual(run.summary["diverged_at_s"], run.diverged_at_s)
                self.assertGreater(run.diverged_at_s, run.t[-1])
                self.assertIn("divergence_bound", run.summary["diverged_reason"])
                self.assertAlmostEqual(run.summary["settling_threshold"], 0.03, places=15)
                summary = self.check_run([path, "--engine", engine] +
                                         [a for k, v in sets.items() for a in ("--set", f"{k}={v}")], run)
                self.assertTrue(summary["diverged"])


@unittest.skipUnless(CLI, "COTRACK_CLI is not set")
class AnalyzeAndSweepAreTheCli(unittest.TestCase):
    def test_analyze_equals_json(self):
        for text, sets, empirical in ((VALID, [], False), (cotrack.paper_scenario().to_yaml(),
                                                            [], True)):
            with tempfile.TemporaryDirectory() as tmp:
                path = pathlib.Path(tmp) / "scenario.yaml"
                path.write_text(text)
                out = pathlib.Path(tmp) / "report.json"
                args = ["analyze", path, "--json", out] + [a for s in sets for a in ("--set", s)]
                cli(*args, *([] if empirical else ["--no-empirical"]))
                report = cotrack.analyze(cotrack.load_scenario(path, sets), empirical=empirical)
                self.assertEqual(report, json.loads(out.read_text()))

    def test_analyze_sweep_period_equals_sampling_csv(self):
        with tempfile.TemporaryDirectory() as tmp:
            cli("analyze", "--set", "simulation.t_final=10", "--no-empirical", "--sweep-period", "0.05:1.5:4",
                "--out", tmp)
            report = cotrack.analyze(cotrack.paper_scenario({"simulation.t_final": 10}), empirical=False,
                                     sweep_period=(0.05, 1.5, 4))
            _, rows = read_csv(pathlib.Path(tmp) / "sampling.csv")
            rows = np.asarray(rows)
            sweep = report["sweep_period"]
            for k, name in enumerate(("period", "final_error", "max_error", "converged")):
                same_bits(self, rows[:, k], np.asarray(sweep[name], dtype=float), name)

    def test_fleet_equals_record_csv_and_summary_json(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp) / "big"
            cli("fleet", "--robots", 300, "--record", "0,1,299", "--set", "simulation.t_final=5", "--seed", 4,
                "--threads", 2, "--out", out)
            run = cotrack.fleet(robots=300, record=[0, 1, 299], scenario=cotrack.paper_scenario(
                {"simulation.t_final": 5}), seed=4, threads=1)
            _, rows = read_csv(out / "record.csv")
            rows = np.asarray(rows).reshape(len(run.t), 3, 5)
            same_bits(self, rows[:, 0, 0], run.t, "t")
            same_bits(self, rows[:, :, 2:5], run.poses, "poses")
            self.assertEqual(run.recorded, [0, 1, 299])
            summary = json.loads((out / "summary.json").read_text())
            for timing in ("wall_s", "ns_per_robot_interval", "threads"):  # the clock's and the request's
                summary.pop(timing), run.summary.pop(timing)
            self.assertEqual(summary, run.summary)  # the same bits for any thread count

    def test_sweep_equals_the_csv(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = pathlib.Path(tmp) / "valid.yaml"
            path.write_text(VALID)
            out = pathlib.Path(tmp) / "sweep.csv"
            cli("sweep", path, "--runs", 3, "--seed", 7, "--initial", "random:2", "--param",
                "controller.period=0.05:0.2:2:log", "--threads", 2, "--out", out)
            rows = cotrack.sweep(path, runs=3, seed=7, initial=2.0,
                                 param={"controller.period": (0.05, 0.2, 2, "log")}, threads=2)
            header, expected = read_csv(out)
            self.assertEqual(rows.columns, header)
            self.assertEqual(len(rows), 6)
            expected = np.asarray(expected)
            for k, name in enumerate(header):
                same_bits(self, expected[:, k], np.asarray(rows[name], dtype=float), name)
            # a shard is the rows r ≡ I (mod M)
            part = cotrack.sweep(path, runs=3, seed=7, initial="random:2",
                                 param="controller.period=0.05:0.2:2:log", shard=(1, 2))
            self.assertEqual(part.tobytes(), rows[1::2].tobytes())
            if _has_pandas():
                self.assertEqual(list(rows.to_frame().columns), header)


def _has_pandas():
    try:
        import pandas  # noqa: F401
        return True
    except ImportError:
        return False


@unittest.skipUnless(CLI, "COTRACK_CLI is not set")
class BadInputIsTheCli(unittest.TestCase):
    """Every bad input of tests/cli raises InputError with the CLI's message."""

    def cli_message(self, *args):
        status, _, err = cli(*args, check=False)
        self.assertEqual(status, 2, err)
        self.assertTrue(err.startswith("cotrack: error: ") and err.count("\n") == 1, err)
        return err[len("cotrack: error: "):-1]

    def test_the_table_of_bad_inputs(self):
        with tempfile.TemporaryDirectory() as tmp:
            for case in TABLE["cases"]:
                with self.subTest(case["name"]):
                    yaml = (VALID.replace(case["edit"][0], case["edit"][1], 1) if "edit" in case
                            else VALID + case["append"])
                    path = pathlib.Path(tmp) / (case["name"] + ".yaml")
                    path.write_text(yaml)
                    message = self.cli_message("run", path, "--out", pathlib.Path(tmp) / "out")
                    with self.assertRaises(cotrack.InputError) as caught:
                        cotrack.simulate(cotrack.load_scenario(path))
                    e = caught.exception
                    self.assertEqual(str(e), message)
                    self.assertEqual((e.file, e.line, e.key), (str(path), case["line"], case["key"]))
                    self.assertIn(case["fragment"], e.message)
                    # the same document as text names "<text>" instead of the file
                    with self.assertRaises(cotrack.InputError) as caught:
                        cotrack.load_scenario(yaml)
                    self.assertEqual(caught.exception.file, "<text>")
                    self.assertEqual(caught.exception.line, case["line"])

    def test_the_other_refusals(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = pathlib.Path(tmp) / "valid.yaml"
            path.write_text(VALID)
            lossy = pathlib.Path(tmp) / "lossy.yaml"
            lossy.write_text(VALID + "network:\n  loss: 0.3\n")
            out = pathlib.Path(tmp) / "out"
            cases = [
                (["run", path, "--set", "network.loss=1.5"],
                 lambda: cotrack.load_scenario(path, {"network.loss": 1.5})),
                (["run", path, "--set", "controller.perod=0.1"],
                 lambda: cotrack.load_scenario(path, ["controller.perod=0.1"])),
                (["run", lossy, "--set", "controller.law=continuous"],
                 lambda: cotrack.simulate(cotrack.load_scenario(lossy, {"controller.law": "continuous"}))),
                (["validate", pathlib.Path(tmp) / "nope.yaml"],
                 lambda: cotrack.load_scenario(pathlib.Path(tmp) / "nope.yaml")),
                (["run", tmp], lambda: cotrack.load_scenario(tmp)),
                (["analyze", path, "--set", "network.delay=0.01"],
                 lambda: cotrack.analyze(cotrack.load_scenario(path, {"network.delay": 0.01}))),
                (["analyze", path, "--sweep-period", "2:1:4"],
                 lambda: cotrack.analyze(path, sweep_period="2:1:4")),
                (["run", "--set", "controller.law=kanayama", "--lyapunov"],
                 lambda: cotrack.simulate(cotrack.paper_scenario({"controller.law": "kanayama"}), lyapunov=True)),
                (["sweep", path, "--runs", 2, "--param", "controller.period=0.1", "--out", out],
                 lambda: cotrack.sweep(path, runs=2, seed=0, param="controller.period=0.1")),
                (["sweep", path, "--runs", 2, "--initial", "disc:1", "--out", out],
                 lambda: cotrack.sweep(path, runs=2, seed=0, initial="disc:1")),
                (["sweep", path, "--runs", 2000000, "--out", out],
                 lambda: cotrack.sweep(path, runs=2000000, seed=0)),
                (["sweep", path, "--runs", 2, "--shard", "3/2", "--out", out],
                 lambda: cotrack.sweep(path, runs=2, seed=0, shard=(3, 2))),
                (["sweep", path, "--runs", 2, "--graph", "tree", "--out", out],
                 lambda: cotrack.sweep(path, runs=2, seed=0, graph="tree")),
                (["run", "--set", "controller.law=continuous", "--engine", "fleet", "--out", out],
                 lambda: cotrack.simulate(cotrack.paper_scenario({"controller.law": "continuous"}), engine="fleet")),
                (["fleet", "--robots", 10, "--record", "0,11", "--out", out],
                 lambda: cotrack.fleet(robots=10, record=[0, 11])),
                (["fleet", "--set", "safety.radius=0.1", "--out", out],
                 lambda: cotrack.fleet(cotrack.paper_scenario({"safety.radius": 0.1}))),
                (["run", "--set", "simulation.output_period=1e-9", "--out", out],
                 lambda: cotrack.simulate(cotrack.paper_scenario({"simulation.output_period": 1e-9}))),
            ]
            for args, call in cases:
                with self.subTest(" ".join(map(str, args))):
                    message = self.cli_message(*args)
                    with self.assertRaises(cotrack.InputError) as caught:
                        call()
                    self.assertEqual(str(caught.exception), message)


class Scenarios(unittest.TestCase):
    def test_sources_overrides_yaml_and_pickle(self):
        paper = cotrack.paper_scenario()
        self.assertEqual(paper.source, "<embedded paper scenario>")
        self.assertEqual(paper.num_robots, 4)
        self.assertEqual(list(paper.robot_ids), [0, 1, 2, 3, 4])
        faster = paper.with_overrides({"controller.period": 0.1, "simulation.t_final": 2})
        self.assertEqual(faster.period_s, 0.1)
        self.assertEqual(paper.period_s, 0.04)  # a new scenario; the old one is unchanged
        again = cotrack.load_scenario(faster.to_yaml())
        self.assertEqual(again.period_s, 0.1)
        a, b = cotrack.simulate(faster), cotrack.simulate(again)
        same_bits(self, a.poses, b.poses, "a scenario read back from to_yaml() runs the same")
        c = cotrack.simulate(pickle.loads(pickle.dumps(faster)))
        same_bits(self, a.poses, c.poses, "a pickled scenario runs the same")
        d = cotrack.load_scenario({"name": "dict", "leader": {"pose": [0, 0, 0], "v": 1, "omega": 0.5},
                                   "robots": [{"id": 1, "pose": [1, 0, 0]}], "graph": {"edges": [[0, 1]]},
                                   "controller": {"law": "sampled", "kv": 1, "komega": 0.5, "period": 0.1},
                                   "simulation": {"t_final": 1}})
        self.assertEqual((d.name, d.source, d.num_robots), ("dict", "<dict>", 1))
        outputs = int(round(d.t_final_s / d.output_period_s)) + 1
        self.assertEqual(cotrack.simulate(d).poses.shape, (outputs, 2, 3))
        with self.assertRaises(ValueError):
            cotrack.simulate(paper, engine="warp")

    def test_to_frame(self):
        if not _has_pandas():
            self.skipTest("pandas is not installed")
        run = cotrack.simulate(cotrack.paper_scenario({"simulation.t_final": 1}))
        frame = run.to_frame()
        self.assertEqual(len(frame), len(run.t) * 5)
        self.assertEqual(list(frame.columns[:7]), ["t", "robot", "x", "y", "theta", "v", "omega"])
        self.assertTrue(np.isnan(frame["ex"][0]))  # the leader has no error
        self.assertEqual(frame["x"][6], run.poses[1, 1, 0])


if __name__ == "__main__":
    unittest.main()
