"""The robustness figure: quantiles, breaking point and marks drawn from a sweep CSV."""

import os
import tempfile
import unittest

import numpy as np

from cotrack.plot.robustness import breaking_point, main, read_sweep, robustness_figure


def write_sweep(path, key, values, runs):
    """A made-up sweep: at value v, run r has final error (r + 1)·10^(v − 3), settles at
    10·(r + 1) s unless v ≥ 2 (never), diverges never."""
    with open(path, "w") as f:
        f.write(f"run,seed,{key},final_error,settling_time,decay_rate,diverged\n")
        n = 0
        for v in values:
            for r in range(runs):
                settle = "" if v >= 2 else repr(10.0 * (r + 1))
                f.write(f"{n},{n},{v!r},{(r + 1) * 10.0 ** (v - 3)!r},{settle},0.1,0\n")
                n += 1


class RobustnessFigure(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.csv = os.path.join(self.dir.name, "study.csv")
        write_sweep(self.csv, "network.loss", [0.0, 1.0, 2.0, 3.0], 9)

    def tearDown(self):
        self.dir.cleanup()

    def test_groups_and_median(self):
        data = read_sweep(self.csv)
        self.assertEqual(data.key, "network.loss")
        np.testing.assert_array_equal(data.values, [0.0, 1.0, 2.0, 3.0])
        fig = robustness_figure(data, nominal=0.0, break_at=0.05, horizon=100.0)
        top = fig.axes[0]
        median = next(line for line in top.lines if line.get_gid() == "final-median")
        # the median of (r + 1)·10^(v−3), r = 0..8, is 5·10^(v−3)
        np.testing.assert_allclose(median.get_ydata(), 5 * 10.0 ** (data.values - 3), rtol=1e-12)
        bottom = fig.axes[1]
        settle = next(line for line in bottom.lines if line.get_gid() == "settle-median")
        np.testing.assert_allclose(settle.get_ydata(), [50, 50, 100, 100])  # never settles → horizon
        gids = {a.get_gid() for ax in fig.axes for a in ax.get_children()}
        self.assertTrue({"final-band", "nominal", "breaking-point"} <= gids)

    def test_breaking_point_is_the_first_value_whose_median_exceeds(self):
        data = read_sweep(self.csv)
        self.assertEqual(breaking_point(data, 0.04), 1.0)  # medians 0.005, 0.05, 0.5, 5: 0.05 > 0.04 first
        self.assertEqual(breaking_point(data, 0.05), 2.0)  # "exceeds": 0.05 is not above 0.05
        self.assertIsNone(breaking_point(data, 10.0))

    def test_log_x_axis(self):
        data = read_sweep(self.csv)
        self.assertEqual(robustness_figure(data).axes[1].get_xscale(), "linear")
        self.assertRaises(ValueError, robustness_figure, data, logx=True)  # the grid has 0
        pos = os.path.join(self.dir.name, "noise.csv")
        write_sweep(pos, "sensing.noise", [1e-4, 1e-3, 1e-2], 3)
        fig = robustness_figure(read_sweep(pos), logx=True)
        self.assertEqual([ax.get_xscale() for ax in fig.axes], ["log", "log"])
        self.assertEqual(main([self.csv, "--out", os.path.join(self.dir.name, "y.png"), "--logx"]), 2)

    def test_command_line_writes_the_figure_and_reports_bad_input(self):
        out = os.path.join(self.dir.name, "loss.png")
        self.assertEqual(main([self.csv, "--out", out, "--nominal", "0"]), 0)
        self.assertGreater(os.path.getsize(out), 1000)
        bad = os.path.join(self.dir.name, "bad.csv")
        with open(bad, "w") as f:
            f.write("run,seed,final_error,settling_time,decay_rate,diverged\n0,0,1,,0,0\n")
        self.assertEqual(main([bad, "--out", os.path.join(self.dir.name, "x.png")]), 2)
        self.assertFalse(os.path.exists(os.path.join(self.dir.name, "x.png")))


if __name__ == "__main__":
    unittest.main()
