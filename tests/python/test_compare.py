"""The compare figure: one median curve per law, bands with several runs, from curves.csv."""

import os
import tempfile
import unittest

import numpy as np

from cotrack.plot.compare import compare_figure, main, read_curves


def write_curves(path, laws, runs, times):
    """Made up: law l, run r has E(t) = (r + 1)·10^(−l·t) and E_2π(t) = E(t)/2."""
    with open(path, "w") as f:
        f.write("law,run,t,error,error_mod2pi\n")
        for l, law in enumerate(laws):
            for r in range(runs):
                for t in times:
                    e = (r + 1) * 10.0 ** (-l * t)
                    f.write(f"{law},{r},{t!r},{e!r},{e / 2!r}\n")


class CompareFigure(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.csv = os.path.join(self.dir.name, "curves.csv")

    def tearDown(self):
        self.dir.cleanup()

    def test_medians_and_bands(self):
        times = [0.0, 0.5, 1.0, 1.5]
        write_curves(self.csv, ["sampled", "kanayama"], 5, times)
        curves = read_curves(self.csv)
        self.assertEqual(list(curves), ["sampled", "kanayama"])
        fig = compare_figure(curves)
        top, bottom = fig.axes
        median = next(line for line in top.lines if line.get_gid() == "median-kanayama")
        # the median of (r + 1)·10^(−t), r = 0..4, is 3·10^(−t)
        np.testing.assert_allclose(median.get_ydata(), 3 * 10.0 ** (-np.array(times)), rtol=1e-12)
        median2 = next(line for line in bottom.lines if line.get_gid() == "median2pi-sampled")
        np.testing.assert_allclose(median2.get_ydata(), [1.5] * 4, rtol=1e-12)
        gids = {a.get_gid() for ax in fig.axes for a in ax.get_children()}
        self.assertTrue({"band-sampled", "band-kanayama", "band2pi-kanayama"} <= gids)
        self.assertEqual(top.get_yscale(), "log")

    def test_one_run_has_no_band(self):
        write_curves(self.csv, ["sampled"], 1, [0.0, 1.0])
        fig = compare_figure(read_curves(self.csv))
        gids = {a.get_gid() for ax in fig.axes for a in ax.get_children()}
        self.assertIn("median-sampled", gids)
        self.assertNotIn("band-sampled", gids)

    def test_main_writes_the_figure_and_refuses_a_bad_file(self):
        write_curves(self.csv, ["sampled", "naive-hold"], 2, [0.0, 1.0])
        self.assertEqual(main([self.dir.name, "--formats", "png"]), 0)
        self.assertTrue(os.path.getsize(os.path.join(self.dir.name, "compare.png")) > 0)
        with open(self.csv, "w") as f:
            f.write("law,run,t,error\nsampled,0,0,1\n")
        self.assertEqual(main([self.dir.name]), 2)
        self.assertEqual(main([self.dir.name, "--formats", "gif"]), 2)


if __name__ == "__main__":
    unittest.main()
