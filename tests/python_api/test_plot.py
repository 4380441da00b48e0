"""cotrack.plot draws a Run in memory as it draws the run folder of the same run."""

import os
import pathlib
import subprocess
import tempfile
import unittest
import warnings

import numpy as np

import cotrack
import cotrack.plot

CLI = os.environ.get("COTRACK_CLI")


@unittest.skipUnless(CLI, "COTRACK_CLI is not set")
class PlotFromMemory(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        from matplotlib.figure import Figure
        cls.Figure = Figure
        cls.tmp = tempfile.TemporaryDirectory()
        cls.folder = pathlib.Path(cls.tmp.name) / "paper"
        subprocess.run([CLI, "run", "--set", "simulation.t_final=10", "--lyapunov", "--out", cls.folder],
                       check=True, capture_output=True)
        cls.record = cotrack.simulate(cotrack.paper_scenario({"simulation.t_final": 10}), lyapunov=True)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_figures_data_are_the_folders(self):
        memory = cotrack.plot.run_data(self.record)
        folder = cotrack.plot.run_data(self.folder)
        for name in ("times", "poses", "inputs", "error_times", "errors", "bars", "offsets"):
            np.testing.assert_array_equal(getattr(memory, name), getattr(folder, name), name)
        for name in ("name", "law", "kv", "komega", "period", "t_final", "final_max_error",
                     "settling_time", "decay_rate"):
            self.assertEqual(getattr(memory, name), getattr(folder, name), name)
        for key in folder.lyapunov:
            np.testing.assert_array_equal(memory.lyapunov[key], folder.lyapunov[key], key)

    def test_every_figure_from_a_run_and_from_a_folder(self):
        for source in (self.record, self.folder):
            for draw in (cotrack.plot.formation, cotrack.plot.errors, cotrack.plot.lyapunov):
                fig = draw(source)
                self.assertIsInstance(fig, self.Figure)
                self.assertGreater(len(fig.axes), 0)
        # the formation into axes of one's own: the robots' triangles land there
        fig = self.Figure()
        ax = fig.add_subplot()
        self.assertIs(cotrack.plot.formation(self.record, ax=ax), ax)
        self.assertGreater(len([p for p in ax.patches if (p.get_gid() or "").startswith("robot-")]), 0)
        anim = cotrack.plot.animate(self.record, frames=3)
        self.assertEqual(len(list(anim.new_frame_seq())), 3)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # deleted without being shown
            del anim

    def test_overlay_of_runs_in_memory_and_a_folder(self):
        slow = cotrack.simulate(cotrack.paper_scenario({"simulation.t_final": 10, "controller.period": 0.5}))
        fig = cotrack.plot.overlay([self.record, slow, self.folder], labels=["T0 0.04", "T0 0.5", "folder"])
        ax = fig.axes[0]
        lines = [line for line in ax.lines if (line.get_gid() or "").startswith("overlay-")]
        self.assertEqual([line.get_label() for line in lines], ["T0 0.04", "T0 0.5", "folder"])
        # the folder is the same run as the first: the same curve
        np.testing.assert_array_equal(lines[0].get_ydata(), lines[2].get_ydata())
        e = np.linalg.norm(np.asarray(slow.errors), axis=2).max(axis=1)
        np.testing.assert_allclose(lines[1].get_ydata(), np.maximum(e, 1e-16))
        self.assertFalse(np.array_equal(lines[0].get_ydata(), lines[1].get_ydata()))

    def test_the_sampling_figure_of_an_analysis(self):
        report = cotrack.analyze(cotrack.paper_scenario({"simulation.t_final": 10}), empirical=False,
                                 sweep_period=(0.05, 1.0, 3))
        sweep = cotrack.plot.sampling_data(report)
        np.testing.assert_array_equal(sweep.period, np.sort(report["sweep_period"]["period"]))
        self.assertEqual(sweep.T_star, report["sampling"]["T_star"])
        self.assertIsInstance(cotrack.plot.sampling(report, run=self.record), self.Figure)


if __name__ == "__main__":
    unittest.main()
