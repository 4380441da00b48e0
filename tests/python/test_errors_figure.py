"""The error figure, checked by its content against errors.csv."""

import os
import unittest

import matplotlib

matplotlib.use("Agg")

import numpy as np

import fixtures
from cotrack.plot import errors_figure, formation_figure, load_run, robot_color


def by_gid(lines, prefix):
    return [line for line in lines if (line.get_gid() or "").startswith(prefix)]


class ErrorsFigure(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder, cls.source = fixtures.short_run()
        cls.data = load_run(cls.folder)
        cls.csv = fixtures.read_columns(os.path.join(cls.folder, "errors.csv"))
        cls.n = len(np.unique(cls.csv["robot"]))
        cls.fig = errors_figure(cls.data)
        cls.axes = cls.fig.axes

    def test_four_panels_sharing_time(self):
        self.assertEqual(len(self.axes), 4)
        for ax in self.axes[1:]:
            self.assertTrue(self.axes[0].get_shared_x_axes().joined(self.axes[0], ax))
        self.assertEqual(self.axes[-1].get_xlabel(), "t (s)")

    def test_three_error_lines_per_follower_equal_to_csv(self):
        all_lines = [line for ax in self.axes for line in ax.lines]
        self.assertEqual(len(by_gid(all_lines, "error-")), 3 * self.n)
        for panel, key in enumerate(("ex", "ey", "etheta")):
            lines = by_gid(self.axes[panel].lines, f"error-{key}-")
            self.assertEqual(len(lines), self.n)
            for i in range(1, self.n + 1):
                (line,) = by_gid(lines, f"error-{key}-{i}")
                rows = fixtures.robot_rows(self.csv, i)
                np.testing.assert_allclose(line.get_xdata(), self.csv["t"][rows], atol=1e-12)
                np.testing.assert_allclose(line.get_ydata(), self.csv[key][rows], atol=1e-12)
                self.assertEqual(matplotlib.colors.to_hex(line.get_color()),
                                 robot_color(i).lower())

    def test_max_error_line_on_log_scale(self):
        lines = by_gid(self.axes[3].lines, "max-error")
        self.assertEqual(len(lines), 1)
        norms = []
        for i in range(1, self.n + 1):
            rows = fixtures.robot_rows(self.csv, i)
            norms.append(np.sqrt(self.csv["ex"][rows] ** 2 + self.csv["ey"][rows] ** 2
                                 + self.csv["etheta"][rows] ** 2))
        expected = np.maximum(np.max(norms, axis=0), 1e-16)
        np.testing.assert_allclose(lines[0].get_ydata(), expected, rtol=1e-12)
        self.assertEqual(self.axes[3].get_yscale(), "log")
        for ax in self.axes[:3]:
            self.assertEqual(ax.get_yscale(), "linear")

    def test_axes_labelled_with_mathtext(self):
        labels = [ax.get_ylabel() for ax in self.axes]
        self.assertIn("$e_x$", labels[0])
        self.assertIn("$e_y$", labels[1])
        self.assertIn(r"$e_\theta$", labels[2])
        self.assertTrue(labels[3])
        self.assertIn(self.data.name, self.fig._suptitle.get_text())

    def test_same_colours_as_the_formation_figure(self):
        formation = formation_figure(self.data).axes[0]
        for i in range(1, self.n + 1):
            (tri,) = [p for p in formation.patches if p.get_gid() == f"robot-{i}-0"]
            (line,) = by_gid(self.axes[0].lines, f"error-ex-{i}")
            self.assertEqual(matplotlib.colors.to_hex(tri.get_facecolor()),
                             matplotlib.colors.to_hex(line.get_color()))


if __name__ == "__main__":
    unittest.main()
