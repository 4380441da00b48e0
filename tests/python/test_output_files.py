"""The written files: PNG size and dpi, SVG size, GIF frames, length and size."""

import os
import re
import unittest
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")

from PIL import Image

import fixtures
from cotrack.plot import errors_figure, formation_figure, load_run, save_figure
from cotrack.plot.animation import MAX_BYTES, MAX_SECONDS, write_formation_gif


def svg_points(value):
    match = re.fullmatch(r"([0-9.]+)(pt)?", value)
    return float(match.group(1))


class StillImages(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder, _ = fixtures.short_run()
        cls.data = load_run(cls.folder)
        cls.out = fixtures.scratch_dir("stills-")

    def check(self, fig, name):
        paths = save_figure(fig, os.path.join(self.out, name), formats=("png", "svg"))
        self.assertEqual([os.path.basename(p) for p in paths], [f"{name}.png", f"{name}.svg"])
        width_in, height_in = fig.get_size_inches()
        with Image.open(paths[0]) as png:
            self.assertEqual(png.format, "PNG")
            self.assertEqual(png.size, (round(width_in * 300), round(height_in * 300)))
            dpi = png.info.get("dpi")
            self.assertIsNotNone(dpi)
            self.assertAlmostEqual(dpi[0], 300, delta=0.5)
            self.assertAlmostEqual(dpi[1], 300, delta=0.5)
        root = ET.parse(paths[1]).getroot()
        self.assertTrue(root.tag.endswith("svg"), root.tag)
        self.assertAlmostEqual(svg_points(root.get("width")), width_in * 72, delta=0.01)
        self.assertAlmostEqual(svg_points(root.get("height")), height_in * 72, delta=0.01)
        leftovers = [f for f in os.listdir(self.out) if f.startswith(".")]
        self.assertEqual(leftovers, [])

    def test_formation_png_and_svg(self):
        self.check(formation_figure(self.data), "formation")

    def test_errors_png_and_svg(self):
        self.check(errors_figure(self.data), "errors")


class Gif(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder, _ = fixtures.short_run()
        cls.data = load_run(cls.folder)
        cls.out = fixtures.scratch_dir("gif-")

    def check_gif(self, path, max_bytes=MAX_BYTES):
        self.assertLessEqual(os.path.getsize(path), max_bytes)
        self.assertLessEqual(os.path.getsize(path), 2_000_000)
        with Image.open(path) as gif:
            self.assertEqual(gif.format, "GIF")
            self.assertGreater(gif.n_frames, 1)
            total = 0
            for k in range(gif.n_frames):
                gif.seek(k)
                total += gif.info.get("duration", 0)
            self.assertGreater(total, 0)
            self.assertLessEqual(total, 15_000)
            self.assertLessEqual(total, MAX_SECONDS * 1000)
            return gif.n_frames

    def test_gif_frames_duration_and_size(self):
        path = write_formation_gif(self.data, os.path.join(self.out, "formation.gif"))
        self.check_gif(path)

    def test_gif_is_shrunk_to_fit_a_small_budget(self):
        budget = 150_000
        path = write_formation_gif(self.data, os.path.join(self.out, "small.gif"),
                                   max_bytes=budget, frames=60)
        frames = self.check_gif(path, max_bytes=budget)
        self.assertGreater(frames, 1)
        self.assertEqual([f for f in os.listdir(self.out) if f.startswith(".")], [])

    def test_gif_respects_max_seconds(self):
        path = write_formation_gif(self.data, os.path.join(self.out, "short.gif"),
                                   max_seconds=2.0, fps=10, frames=500, dpi=40)
        with Image.open(path) as gif:
            self.assertLessEqual(gif.n_frames, 20)


if __name__ == "__main__":
    unittest.main()
