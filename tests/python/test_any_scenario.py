"""Figures that work on any scenario (issue 19 §5): legends beside the data, log axes with
two labelled ticks, the bound that cannot be drawn said, the Lyapunov checks' reasons, the
settling threshold named, the GIF's width and size cap, the overlay, the multi-lap
formation on scenarios/hexagon.yaml and the exit statuses of `cotrack plot`."""

import dataclasses
import json
import math
import os
import subprocess
import unittest

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from PIL import Image

import fixtures
from cotrack.plot import (errors_figure, load_run, load_sampling, lyapunov_figure, overlay,
                          sampling_figure)
from cotrack.plot import style
from cotrack.plot.animation import MIN_WIDTH_PX, write_formation_gif
from cotrack.plot.fig_formation import formation_figure, marker_length

HEXAGON = os.path.join(fixtures.REPO, "scenarios", "hexagon.yaml")


def drawn(fig):
    FigureCanvasAgg(fig).draw()
    return fig


def by_gid(artists, gid):
    return [a for a in artists if a.get_gid() == gid]


def labelled_ticks(ax, axis="y"):
    """Tick labels with text whose tick lies inside the view (after a draw)."""
    lo, hi = sorted(ax.get_ylim() if axis == "y" else ax.get_xlim())
    target = ax.yaxis if axis == "y" else ax.xaxis
    return [t.get_text() for t in target.get_majorticklabels()
            if t.get_text().strip() and lo * (1 - 1e-9) <= (t.get_position()[1] if axis == "y"
                                                          else t.get_position()[0]) <= hi * (1 + 1e-9)]


class LegendsOutsideTheData(unittest.TestCase):
    def assert_legends_outside(self, fig):
        drawn(fig)
        renderer = fig.canvas.get_renderer()
        count = 0
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            count += 1
            box = legend.get_window_extent(renderer)
            for other in fig.axes:
                if not other.axison:
                    continue
                area = other.get_window_extent(renderer)
                overlap_x = min(box.x1, area.x1) - max(box.x0, area.x0)
                overlap_y = min(box.y1, area.y1) - max(box.y0, area.y0)
                self.assertFalse(overlap_x > 0.5 and overlap_y > 0.5,
                                 f"legend of {ax.get_ylabel()!r} over the data of {other.get_ylabel()!r}")
            # and it is inside the figure
            fbox = fig.bbox
            self.assertLessEqual(box.x1, fbox.x1 + 0.5)
            self.assertGreaterEqual(box.y0, fbox.y0 - 0.5)
        self.assertGreater(count, 0)

    def test_errors(self):
        self.assert_legends_outside(errors_figure(load_run(fixtures.synthetic_run())))

    def test_lyapunov(self):
        self.assert_legends_outside(lyapunov_figure(load_run(fixtures.synthetic_run())))

    def test_sampling(self):
        self.assert_legends_outside(sampling_figure(load_sampling(fixtures.synthetic_sampling())))

    def test_overlay(self):
        run = fixtures.synthetic_run()
        self.assert_legends_outside(overlay([run, run], labels=["a", "b"]))


class LogAxes(unittest.TestCase):
    def test_less_than_a_decade_has_two_labelled_ticks(self):
        from matplotlib.figure import Figure
        for lo, hi in ((2e-3, 8e-3), (1.2, 1.9), (3.1e-5, 3.3e-5), (0.5, 50.0)):
            fig = Figure()
            ax = fig.add_subplot()
            ax.plot([0, 1], [lo, hi])
            ax.set_yscale("log")
            ax.set_ylim(lo, hi)
            style.ensure_log_ticks(ax, "y")
            drawn(fig)
            self.assertGreaterEqual(len(labelled_ticks(ax)), 2, (lo, hi, labelled_ticks(ax)))

    def test_errors_figure_of_a_run_within_one_decade(self):
        run = load_run(fixtures.synthetic_run())
        # errors between 2e-3 and 6e-3: E spans less than a decade
        e = np.full_like(run.errors, 0.0)
        e[:, :, 0] = np.linspace(6e-3, 2e-3, len(run.error_times))[:, None]
        fig = drawn(errors_figure(dataclasses.replace(run, errors=e)))
        ax = fig.axes[3]
        self.assertEqual(ax.get_yscale(), "log")
        self.assertGreaterEqual(len(labelled_ticks(ax)), 2, labelled_ticks(ax))


class UnboundedEnvelope(unittest.TestCase):
    def test_an_infinite_M0_is_said_and_not_drawn(self):
        folder = fixtures.copy_of(fixtures.synthetic_run())
        path = os.path.join(folder, "lyapunov.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        header = lines[0].split(",")
        k = header.index("kexp_bound")
        rows = [line.split(",") for line in lines[1:]]
        for row in rows:
            row[k] = "inf"
        with open(path, "w") as f:
            f.write("\n".join([lines[0]] + [",".join(r) for r in rows]) + "\n")
        fig = lyapunov_figure(load_run(folder))
        bottom = fig.axes[1]
        (bound,) = by_gid(bottom.lines, "kexp-bound")
        self.assertTrue(np.all(np.isnan(bound.get_ydata())))
        (note,) = by_gid(bottom.texts, "kexp-unbounded")
        self.assertIn("cannot be drawn", note.get_text())
        labels = [t.get_text() for t in bottom.get_legend().get_texts()]
        self.assertTrue(any("not drawn" in label for label in labels), labels)

    def test_a_finite_envelope_has_no_note(self):
        fig = lyapunov_figure(load_run(fixtures.synthetic_run()))
        self.assertEqual(by_gid(fig.axes[1].texts, "kexp-unbounded"), [])


class SettlingThreshold(unittest.TestCase):
    def threshold_line(self, folder):
        ax = errors_figure(load_run(folder)).axes[3]
        (line,) = by_gid(ax.lines, "settling-threshold")
        return line.get_ydata()[0], line.get_label()

    def test_read_from_summary(self):
        folder = fixtures.copy_of(fixtures.synthetic_run())
        path = os.path.join(folder, "summary.json")
        with open(path) as f:
            summary = json.load(f)
        summary["settling_threshold"] = 0.05
        with open(path, "w") as f:
            json.dump(summary, f)
        value, label = self.threshold_line(folder)
        self.assertEqual(value, 0.05)
        self.assertIn("0.05", label)
        self.assertNotIn("assumed", label)

    def test_fixed_criterion_when_the_summary_names_none(self):
        folder = fixtures.copy_of(fixtures.synthetic_run())
        path = os.path.join(folder, "summary.json")
        with open(path) as f:
            summary = json.load(f)
        summary.pop("settling_threshold", None)
        with open(path, "w") as f:
            json.dump(summary, f)
        value, label = self.threshold_line(folder)
        self.assertEqual(value, 1e-3)
        self.assertIn("assumed", label)

    def test_sampling_figure_names_the_sweeps_threshold(self):
        folder = fixtures.copy_of(os.path.dirname(fixtures.synthetic_sampling()))
        path = os.path.join(folder, "sampling.json")
        with open(path) as f:
            meta = json.load(f)
        meta["settling_threshold"] = 0.02
        with open(path, "w") as f:
            json.dump(meta, f)
        sweep = load_sampling(os.path.join(folder, "sampling.csv"))
        self.assertEqual(sweep.threshold, 0.02)
        ax = sampling_figure(sweep).axes[0]
        (line,) = by_gid(ax.lines, "settling-threshold")
        self.assertEqual(line.get_ydata()[0], 0.02)
        meta.pop("settling_threshold")
        with open(path, "w") as f:
            json.dump(meta, f)
        ax = sampling_figure(load_sampling(os.path.join(folder, "sampling.csv"))).axes[0]
        (line,) = by_gid(ax.lines, "settling-threshold")
        self.assertIn("assumed", line.get_label())


class GifSize(unittest.TestCase):
    def test_wide_and_within_its_cap(self):
        data = load_run(fixtures.short_run()[0])
        out = fixtures.scratch_dir("gif-wide-")
        for cap in (2_000_000, 150_000):
            path = write_formation_gif(data, os.path.join(out, f"f{cap}.gif"), frames=16,
                                       max_bytes=cap)
            self.assertLessEqual(os.path.getsize(path), cap)
            with Image.open(path) as gif:
                self.assertGreaterEqual(gif.size[0], MIN_WIDTH_PX)
                self.assertGreaterEqual(gif.size[0], 800)
                self.assertGreater(gif.n_frames, 1)
        # a tight cap costs frames (or colours), not pixels
        with Image.open(os.path.join(out, "f150000.gif")) as small, \
                Image.open(os.path.join(out, "f2000000.gif")) as big:
            self.assertEqual(small.size, big.size)
            self.assertLessEqual(small.n_frames, big.n_frames)


class Overlay(unittest.TestCase):
    def test_one_line_per_run_with_its_label(self):
        a = load_run(fixtures.synthetic_run())
        b = load_run(fixtures.synthetic_run(t_final=3.0, lyapunov=False))
        fig = overlay([a, b], labels=["first", "second"])
        ax = fig.axes[0]
        lines = [line for line in ax.lines if (line.get_gid() or "").startswith("overlay-")]
        self.assertEqual([line.get_gid() for line in lines], ["overlay-0", "overlay-1"])
        self.assertEqual([line.get_label() for line in lines], ["first", "second"])
        for line, run in zip(lines, (a, b)):
            np.testing.assert_array_equal(line.get_xdata(), run.error_times)
            np.testing.assert_allclose(line.get_ydata(), np.maximum(run.max_error, 1e-16))
        self.assertNotEqual(lines[0].get_linestyle(), lines[1].get_linestyle())
        self.assertEqual(ax.get_yscale(), "log")
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        self.assertEqual(legend[:2], ["first", "second"])

    def test_a_label_per_run(self):
        run = fixtures.synthetic_run()
        with self.assertRaises(ValueError):
            overlay([run, run], labels=["only one"])


@unittest.skipUnless(fixtures.cli_path(), "COTRACK_CLI is not set")
class PaperLyapunovChecks(unittest.TestCase):
    """On the paper's example (sampled law, T0 = 0.04 s ≥ T1*, r0 = 13.4) every check is
    'not checked': the figure says which hypothesis fails and what the run shows."""

    def test_reasons_on_the_figure(self):
        folder = os.path.join(fixtures.scratch_dir("paper-lyap-"), "paper")
        subprocess.run([fixtures.cli_path(), "run", "--set", "simulation.t_final=10", "--lyapunov",
                        "--out", folder], check=True, capture_output=True)
        run = load_run(folder)
        fig = lyapunov_figure(run)
        (text,) = [t for ax in fig.axes for t in ax.texts if t.get_gid() == "checks"]
        body = text.get_text()
        self.assertIn("continuous law, this run is the sampled law", body)
        self.assertIn("$T_0 < T_1^*$", body)
        rho = run.summary["lyapunov"]["rho"]
        self.assertGreater(rho, 1)
        self.assertIn(f"{rho:.5g} ≥ 1", body)
        self.assertIn("observed: $V_0$ fell at every sampling step", body)
        self.assertIn("$M_0(r_0)$ = ∞", body)
        (note,) = by_gid(fig.axes[1].texts, "kexp-unbounded")


@unittest.skipUnless(fixtures.cli_path(), "COTRACK_CLI is not set")
class HexagonFormation(unittest.TestCase):
    """scenarios/hexagon.yaml: about 7 laps of a 5 m circle."""

    @classmethod
    def setUpClass(cls):
        cls.folder = os.path.join(fixtures.scratch_dir("hexagon-"), "hex")
        subprocess.run([fixtures.cli_path(), "run", HEXAGON, "--out", cls.folder], check=True,
                       capture_output=True)
        cls.data = load_run(cls.folder)
        cls.fig = drawn(formation_figure(cls.data))
        cls.ax = cls.fig.axes[0]

    def test_the_scenario(self):
        self.assertEqual(self.data.num_followers, 6)
        np.testing.assert_allclose(np.linalg.norm(self.data.offsets, axis=1), 1.5, atol=1e-12)
        self.assertEqual(self.data.t_final, 150)
        self.assertEqual(self.data.period, 0.05)
        np.testing.assert_allclose(self.data.inputs[:, 0], [[1.5, 0.3]] * len(self.data.times))

    def test_trails_coloured_by_time_with_a_colour_bar(self):
        trails = [c for c in self.ax.collections if (c.get_gid() or "").startswith("trail-")]
        self.assertEqual(len(trails), 6)
        for trail in trails:
            self.assertIsInstance(trail, LineCollection)
            values = np.asarray(trail.get_array())
            self.assertGreater(values.max() - values.min(), 0.9 * 150)
            self.assertTrue(np.all(np.diff(values) > 0))  # along the path, in time order
        bars = [ax for ax in self.fig.axes if ax.get_gid() == "time-colorbar"]
        self.assertEqual(len(bars), 1)
        self.assertIn("t (s)", bars[0].get_xlabel())

    def test_snapshots_do_not_overlap(self):
        triangles = [p for p in self.ax.patches if (p.get_gid() or "").startswith("robot-")]
        instants = sorted({int(p.get_gid().split("-")[2]) for p in triangles})
        self.assertGreaterEqual(len(instants), 5)
        length = marker_length(self.data.poses[:, :, :2])
        centres = {k: np.array([p.get_xy()[:3].mean(axis=0) for p in triangles
                                if p.get_gid().endswith(f"-{k}")]) for k in instants}
        for a in instants:
            for b in instants:
                if a < b:
                    d = np.linalg.norm(centres[a][:, None] - centres[b][None, :], axis=2)
                    self.assertGreaterEqual(d.min(), 1.3 * length - 1e-9, (a, b))

    def test_the_leaders_circle_is_drawn_once_and_dotted_as_in_the_legend(self):
        (line,) = by_gid(self.ax.lines, "leader-path")
        xy = line.get_xydata()
        drawn_points = np.sum(np.all(np.isfinite(xy), axis=1))
        lap = 2 * math.pi / 0.3 / 0.05  # output times per lap
        self.assertLess(drawn_points, 1.2 * lap)
        self.assertGreater(drawn_points, 0.9 * lap)
        legend = self.ax.get_legend()
        handles = getattr(legend, "legend_handles", None) or legend.legendHandles  # < 3.7
        labels = [t.get_text() for t in legend.get_texts()]
        handle = handles[labels.index("leader path")]
        self.assertEqual(handle.get_linestyle(), line.get_linestyle())
        self.assertEqual(handle._dash_pattern, line._dash_pattern)

    def test_labels_beside_the_markers(self):
        renderer = self.fig.canvas.get_renderer()
        for robot in range(1, 7):
            (label,) = by_gid(self.ax.texts, f"label-{robot}")
            self.assertEqual(label.get_text(), str(robot))
            box = label.get_window_extent(renderer)
            (tri,) = [p for p in self.ax.patches if p.get_gid() == f"robot-{robot}-{label_instant(self.ax)}"]
            centre = self.ax.transData.transform(tri.get_xy()[:3].mean(axis=0))
            self.assertFalse(box.contains(*centre), robot)  # beside, not on top
            self.assertLess(np.hypot(*(np.array([box.x0 + box.x1, box.y0 + box.y1]) / 2 - centre)), 80)


def label_instant(ax):
    return max(int(p.get_gid().split("-")[2]) for p in ax.patches
               if (p.get_gid() or "").startswith("robot-"))


@unittest.skipUnless(fixtures.cli_path(), "COTRACK_CLI is not set")
class PlotCommand(unittest.TestCase):
    def cotrack(self, *args):
        return subprocess.run([fixtures.cli_path(), "plot", *args], capture_output=True, text=True,
                              env=fixtures.plot_env(), timeout=600)

    def test_missing_folder(self):
        missing = os.path.join(fixtures.scratch_dir("plot-"), "nowhere")
        proc = self.cotrack(missing, "--overlay")
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn(missing, proc.stderr)
        self.assertIn("not found", proc.stderr)

    def test_label_count_mismatch(self):
        run = fixtures.short_run()[0]
        proc = self.cotrack(run, run, "--overlay", "--label", "a")
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("1 --label for 2 folders", proc.stderr)
        proc = self.cotrack(run, "--label", "a")
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("--overlay", proc.stderr)

    def test_overlay_written_with_labels(self):
        run = fixtures.short_run()[0]
        stem = os.path.join(fixtures.scratch_dir("plot-ov-"), "both")
        proc = self.cotrack(run, run, "--overlay", "--label", "one", "--label", "two", "--out", stem,
                            "--formats", "png")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(proc.stdout.split(), [stem + ".png"])
        with Image.open(stem + ".png") as png:
            self.assertEqual(png.format, "PNG")

    def test_each_folders_figures(self):
        folder = fixtures.copy_of(fixtures.short_run()[0])
        proc = self.cotrack(folder, "--formats", "png", "--no-gif")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn(os.path.join(folder, "formation.png"), proc.stdout.split())
        self.assertTrue(os.path.isfile(os.path.join(folder, "errors.png")))

    def test_malformed_input_is_2(self):
        folder = fixtures.copy_of(fixtures.short_run()[0])
        with open(os.path.join(folder, "errors.csv"), "w") as f:
            f.write("t,robot\n")
        proc = self.cotrack(folder, "--no-gif")
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("errors.csv", proc.stderr)


if __name__ == "__main__":
    unittest.main()
