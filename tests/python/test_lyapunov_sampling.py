"""The Lyapunov and sampling figures, checked by content."""

import json
import os
import shutil
import unittest

import matplotlib

matplotlib.use("Agg")

import numpy as np

import fixtures
from cotrack.plot import load_run, load_sampling, lyapunov_figure, sampling_figure


def by_gid(lines, gid):
    return [line for line in lines if line.get_gid() == gid]


class LyapunovFigure(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        folder, source = fixtures.short_run()
        if not os.path.exists(os.path.join(folder, "lyapunov.csv")):
            folder = fixtures.synthetic_run()  # a plain CLI run may not write it
        cls.folder = folder
        cls.data = load_run(folder)
        cls.csv = fixtures.read_columns(os.path.join(folder, "lyapunov.csv"))
        cls.fig = lyapunov_figure(cls.data)

    def test_functions_on_a_log_scale(self):
        top = self.fig.axes[0]
        self.assertEqual(top.get_yscale(), "log")
        for key in ("V0", "W1", "Omega"):
            (line,) = by_gid(top.lines, key)
            np.testing.assert_allclose(line.get_xdata(), self.csv["t"])
            expected = np.where(self.csv[key] > 1e-300, self.csv[key], np.nan)
            np.testing.assert_allclose(line.get_ydata(), expected)
        labels = [t.get_text() for t in top.get_legend().get_texts()]
        self.assertEqual(labels, ["$V_0$", "$W_1$", r"$\Omega$"])

    def test_envelope_against_the_norm(self):
        bottom = self.fig.axes[1]
        self.assertEqual(bottom.get_yscale(), "log")
        (norm,) = by_gid(bottom.lines, "norm")
        (bound,) = by_gid(bottom.lines, "kexp-bound")
        np.testing.assert_allclose(norm.get_ydata(), self.csv["norm"])
        np.testing.assert_allclose(bound.get_ydata(), self.csv["kexp_bound"])
        self.assertEqual(bottom.get_xlabel(), "t (s)")

    def test_needs_lyapunov_csv(self):
        run = load_run(self.folder, lyapunov=False)
        with self.assertRaises(ValueError):
            lyapunov_figure(run)


def vertical_lines(ax):
    """Lines whose x data are constant (axvline) — the limit markers."""
    out = []
    for line in ax.lines:
        x = np.asarray(line.get_xdata(), dtype=float)
        if len(x) == 2 and x[0] == x[1]:
            out.append(line)
    return out


class SamplingFigure(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.csv_path = fixtures.synthetic_sampling()
        cls.csv = fixtures.read_columns(cls.csv_path)
        with open(os.path.splitext(cls.csv_path)[0] + ".json") as handle:
            cls.meta = json.load(handle)

    def test_log_log_with_one_line_per_limit(self):
        sweep = load_sampling(self.csv_path)
        ax = sampling_figure(sweep).axes[0]
        self.assertEqual(ax.get_xscale(), "log")
        self.assertEqual(ax.get_yscale(), "log")
        limits = {k: v for k, v in self.meta.items()
                  if k in ("T_star", "theta_limit", "empirical_limit") and v is not None}
        self.assertGreaterEqual(len(limits), 2)
        lines = vertical_lines(ax)
        self.assertEqual(len(lines), len(limits))
        for key, value in limits.items():
            (line,) = by_gid(ax.lines, f"limit-{key}")
            self.assertAlmostEqual(line.get_xdata()[0], value)
            self.assertIn(line, lines)
            self.assertTrue(line.get_label() and not line.get_label().startswith("_"))
        lo, hi = ax.get_xlim()
        self.assertLess(lo, min(limits.values()))
        self.assertGreater(hi, max(limits.values()))
        self.assertIn("T_0", ax.get_xlabel())

    def test_final_error_data(self):
        sweep = load_sampling(self.csv_path)
        ax = sampling_figure(sweep).axes[0]
        (line,) = by_gid(ax.lines, "final-error")
        order = np.argsort(self.csv["period"])
        np.testing.assert_allclose(line.get_xdata(), self.csv["period"][order])
        finite = np.isfinite(self.csv["final_error"][order])
        np.testing.assert_allclose(np.asarray(line.get_ydata())[finite],
                                   np.maximum(self.csv["final_error"][order][finite], 1e-16))

    def test_null_limits_are_skipped(self):
        folder = fixtures.scratch_dir("sampling-null-")
        shutil.copy(self.csv_path, os.path.join(folder, "sampling.csv"))
        meta = dict(self.meta, theta_limit=None, empirical_limit=None)
        with open(os.path.join(folder, "sampling.json"), "w") as handle:
            json.dump(meta, handle)
        ax = sampling_figure(load_sampling(os.path.join(folder, "sampling.csv"))).axes[0]
        self.assertEqual([line.get_gid() for line in vertical_lines(ax)], ["limit-T_star"])

    def test_without_sampling_json_no_limits(self):
        folder = fixtures.scratch_dir("sampling-nojson-")
        shutil.copy(self.csv_path, os.path.join(folder, "sampling.csv"))
        ax = sampling_figure(load_sampling(os.path.join(folder, "sampling.csv"))).axes[0]
        self.assertEqual(vertical_lines(ax), [])
        self.assertEqual(ax.get_xscale(), "log")


if __name__ == "__main__":
    unittest.main()
