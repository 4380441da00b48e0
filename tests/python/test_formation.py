"""The formation figure, checked by its content against the run's CSV."""

import os
import unittest

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.patches import Polygon

import fixtures
from cotrack.plot import formation_figure, load_run, robot_color
from cotrack.plot.fig_formation import instant_indices, snapshot_indices
from cotrack.plot.style import OKABE_ITO


def by_gid(artists, prefix):
    return [a for a in artists if (a.get_gid() or "").startswith(prefix)]


class FormationFigure(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder, cls.source = fixtures.short_run()
        cls.data = load_run(cls.folder)
        cls.csv = fixtures.read_columns(os.path.join(cls.folder, "trajectory.csv"))
        cls.n = len(np.unique(cls.csv["robot"])) - 1
        cls.fig = formation_figure(cls.data)
        cls.ax = cls.fig.axes[0]

    def positions(self, robot):
        rows = fixtures.robot_rows(self.csv, robot)
        return np.column_stack([self.csv["x"][rows], self.csv["y"][rows]])

    def test_one_leader_line_equal_to_leader_positions(self):
        lines = by_gid(self.ax.lines, "leader-path")
        self.assertEqual(len(lines), 1)
        np.testing.assert_allclose(lines[0].get_xydata(), self.positions(0), rtol=0, atol=1e-12)
        self.assertEqual(matplotlib.colors.to_hex(lines[0].get_color()), robot_color(0).lower())
        self.assertNotEqual(lines[0].get_linestyle(), "-")  # dotted, as in the paper

    def test_one_centroid_line_equal_to_followers_mean(self):
        lines = by_gid(self.ax.lines, "centroid-path")
        self.assertEqual(len(lines), 1)
        mean = np.mean([self.positions(i) for i in range(1, self.n + 1)], axis=0)
        np.testing.assert_allclose(lines[0].get_xydata(), mean, rtol=0, atol=1e-12)
        self.assertEqual(lines[0].get_linestyle(), "-")

    def test_a_triangle_per_robot_per_instant(self):
        triangles = by_gid(self.ax.patches, "robot-")
        instants = len(snapshot_indices(self.data.times, self.data.poses, 6))
        self.assertEqual(instants, 6)
        self.assertEqual(len(triangles), (self.n + 1) * instants)
        for tri in triangles:
            self.assertIsInstance(tri, Polygon)
            self.assertEqual(len(tri.get_xy()), 4)  # 3 corners, closed

    def test_triangles_sit_on_the_robots_and_point_along_theta(self):
        times = np.unique(self.csv["t"])
        for k, j in enumerate(snapshot_indices(self.data.times, self.data.poses, 6)):
            for robot in range(self.n + 1):
                (tri,) = by_gid(self.ax.patches, f"robot-{robot}-{k}")
                corners = tri.get_xy()[:3]
                rows = fixtures.robot_rows(self.csv, robot)
                x, y, th = (self.csv[c][rows][j] for c in ("x", "y", "theta"))
                self.assertAlmostEqual(self.data.times[j], times[j])
                np.testing.assert_allclose(corners.mean(axis=0), [x, y], atol=1e-9)
                nose = corners[0] - corners.mean(axis=0)
                self.assertAlmostEqual(np.arctan2(nose[1], nose[0]),
                                       np.arctan2(np.sin(th), np.cos(th)), places=9)
                self.assertEqual(matplotlib.colors.to_hex(tri.get_facecolor()),
                                 robot_color(robot).lower())

    def test_start_and_end_instants_are_shown(self):
        idx = snapshot_indices(self.data.times, self.data.poses, 6)
        self.assertEqual(idx[0], 0)
        self.assertEqual(idx[-1], len(self.data.times) - 1)
        (start,) = by_gid(self.ax.lines, "start-poses")
        np.testing.assert_allclose(start.get_xydata(),
                                   [self.positions(r)[0] for r in range(self.n + 1)])

    def test_formation_polygon_joins_the_followers_at_each_instant(self):
        polygons = by_gid(self.ax.patches, "formation-")
        self.assertEqual(len(polygons), 6)
        idx = snapshot_indices(self.data.times, self.data.poses, 6)
        for k, poly in enumerate(polygons):
            corners = poly.get_xy()[:-1]
            self.assertEqual(len(corners), self.n)
            expected = {tuple(np.round(self.positions(i)[idx[k]], 9))
                        for i in range(1, self.n + 1)}
            self.assertEqual({tuple(np.round(c, 9)) for c in corners}, expected)

    def test_axes_equal_labelled_in_metres_with_legend_and_title(self):
        self.assertEqual(self.ax.get_aspect(), 1.0)
        self.assertIn("(m)", self.ax.get_xlabel())
        self.assertIn("(m)", self.ax.get_ylabel())
        labels = [t.get_text() for t in self.ax.get_legend().get_texts()]
        self.assertIn("leader path", labels)
        self.assertTrue(any("centroid" in label for label in labels))
        title = self.ax.get_title()
        self.assertIn(self.data.name, title)
        self.assertIn("$k_v$", title)
        self.assertIn(r"$k_\omega$", title)

    def test_instants_can_be_chosen(self):
        fig = formation_figure(self.data, instants=3)
        triangles = by_gid(fig.axes[0].patches, "robot-")
        self.assertEqual(len(triangles), 3 * (self.n + 1))


class Titles(unittest.TestCase):
    def test_sampled_law_names_the_period(self):
        from cotrack.plot import run_title
        self.assertEqual(run_title(name="paper", law="sampled", kv=1.0, komega=0.5, period=0.04),
                         r"paper — sampled law, $k_v$=1, $k_\omega$=0.5, $T_0$=0.04 s")

    def test_continuous_law_has_no_period(self):
        from cotrack.plot import run_title
        self.assertEqual(run_title(name="ring", law="continuous", kv=2, komega=1, period=0.04),
                         r"ring — continuous law, $k_v$=2, $k_\omega$=1")


class RobotColours(unittest.TestCase):
    def test_okabe_ito_and_distinct(self):
        palette = {c.lower() for c in OKABE_ITO.values()}
        colours = [robot_color(i).lower() for i in range(0, 7)]
        self.assertTrue(set(colours) <= palette)
        self.assertEqual(len(set(colours)), len(colours))
        self.assertEqual(robot_color(0).lower(), OKABE_ITO["vermillion"].lower())


if __name__ == "__main__":
    unittest.main()


class FormationFigureBodies(unittest.TestCase):
    """Close approaches and the arena of summary.json's `bodies` are marked."""

    @classmethod
    def setUpClass(cls):
        import json

        folder, _ = fixtures.short_run()
        cls.folder = fixtures.copy_of(folder)
        path = os.path.join(cls.folder, "summary.json")
        with open(path) as f:
            summary = json.load(f)
        summary["bodies"] = {
            "min_distance_m": 0.1, "min_distance_at_s": 1.0, "min_distance_pair": [1, 3],
            "safety_radius_m": 0.3,
            "close_approaches": {"count": 2, "first_time_s": 0.5, "first_pair": [1, 3], "list": [
                {"pair": [1, 3], "from_s": 0.5, "to_s": 1.5, "min_distance_m": 0.1, "min_at_s": 1.01},
                {"pair": [2, 4], "from_s": 2.0, "to_s": None, "min_distance_m": 0.2, "min_at_s": 3.0},
            ]},
            "arena": {"x": [-3, 3], "y": [-7, 2], "time_outside_s": [0, 0, 0, 0]},
        }
        with open(path, "w") as f:
            json.dump(summary, f)
        cls.data = load_run(cls.folder)
        cls.ax = formation_figure(cls.data).axes[0]

    def test_each_close_approach_joins_its_pair_at_its_closest_output(self):
        marks = by_gid(self.ax.lines, "close-")
        self.assertEqual(sorted(m.get_gid() for m in marks), ["close-0", "close-1"])
        times = np.asarray(self.data.times)
        for mark, (i, j, at) in zip(sorted(marks, key=lambda m: m.get_gid()), [(1, 3, 1.01), (2, 4, 3.0)]):
            k = int(np.argmin(np.abs(times - at)))
            expected = np.array([self.data.poses[k, i, :2], self.data.poses[k, j, :2]])
            np.testing.assert_allclose(mark.get_xydata(), expected, rtol=0, atol=1e-12)

    def test_the_arena_is_drawn(self):
        arena = by_gid(self.ax.patches, "arena")
        self.assertEqual(len(arena), 1)
        self.assertEqual(arena[0].get_xy(), (-3, -7))
        self.assertEqual(arena[0].get_width(), 6)
        self.assertEqual(arena[0].get_height(), 9)

    def test_a_run_without_bodies_has_no_marks(self):
        folder, _ = fixtures.short_run()
        ax = formation_figure(load_run(folder)).axes[0]
        self.assertEqual(by_gid(ax.lines, "close-"), [])
        self.assertEqual(by_gid(ax.patches, "arena"), [])
