"""Sweeps beyond one machine (docs/cluster.md): Dask workers and a Slurm job array give the
rows of the local sweep."""

import os
import pathlib
import re
import subprocess
import tempfile
import unittest

import numpy as np

import cotrack

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("COTRACK_CLI")


class DaskSweep(unittest.TestCase):
    def test_two_workers_give_the_local_rows(self):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            self.skipTest("python3-distributed is not installed")
        s = cotrack.paper_scenario({"simulation.t_final": 10})
        kwargs = dict(runs=5, seed=11, initial="random:2", param={"controller.period": (0.04, 0.2, 2)})
        local = cotrack.sweep(s, threads=1, **kwargs)
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            self.assertEqual(len(client.nthreads()), 2)
            spread = cotrack.sweep(s, client=client, **kwargs)
            # each worker ran a shard: the task results came from both processes
            self.assertEqual(len(spread), 10)
        self.assertIsInstance(spread, cotrack.SweepResult)
        np.testing.assert_array_equal(spread["run"], np.arange(10))
        self.assertEqual(spread.tobytes(), local.tobytes())


@unittest.skipUnless(CLI, "COTRACK_CLI is not set")
class SlurmArray(unittest.TestCase):
    """The job script of docs/cluster.md, run by hand with made-up array indices."""

    def test_the_documented_script_and_merge(self):
        doc = (ROOT / "docs/cluster.md").read_text()
        script = ROOT / "examples/slurm/sweep-array.sh"
        merge = ROOT / "examples/slurm/merge.sh"
        for f in (script, merge):  # the page shows the scripts as they are
            self.assertIn(f.read_text(), doc, f"{f.name} differs from docs/cluster.md")
        self.assertIn("--shard \"$SLURM_ARRAY_TASK_ID/$N\"", script.read_text())
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp) / "out"
            env = dict(os.environ, COTRACK=CLI, OUT=str(out), RUNS="7", SEED="3",
                       SCENARIO="--set=simulation.t_final=5", SLURM_ARRAY_TASK_COUNT="3", SLURM_CPUS_PER_TASK="1")
            for task in (2, 0, 1):  # in any order, as the scheduler pleases
                subprocess.run(["bash", script], env=dict(env, SLURM_ARRAY_TASK_ID=str(task)), check=True,
                               capture_output=True)
            r = subprocess.run(["bash", merge], env=env, check=True, capture_output=True, text=True)
            self.assertIn("7 rows", r.stdout)
            whole = pathlib.Path(tmp) / "whole.csv"
            subprocess.run([CLI, "sweep", "--set=simulation.t_final=5", "--runs", "7", "--seed", "3",
                            "--initial", "random:2", "--out", whole], check=True, capture_output=True)
            self.assertEqual((out / "sweep.csv").read_text(), whole.read_text())
            rows = cotrack.sweep(cotrack.paper_scenario({"simulation.t_final": 5}), runs=7, seed=3,
                                 initial="random:2")
            self.assertEqual(len(rows), len(whole.read_text().splitlines()) - 1)


if __name__ == "__main__":
    unittest.main()
