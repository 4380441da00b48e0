"""Which short run the figure tests use, and that it has the documented layout.

Exactly one of the two ``test_short_run_from_*`` tests runs; the other is skipped with
the reason, so ``-v`` output says whether the real CLI or the NumPy fixture was used.
"""

import json
import os
import unittest

import numpy as np

import fixtures


class ShortRunSource(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder, cls.source = fixtures.short_run()

    def test_short_run_from_cli(self):
        if self.source != "cli":
            self.skipTest("COTRACK_CLI is not an executable: the tests use the NumPy fixture")
        for name in ("trajectory.csv", "errors.csv", "summary.json"):
            self.assertTrue(os.path.isfile(os.path.join(self.folder, name)), name)

    def test_short_run_from_numpy_fixture(self):
        if self.source != "synthetic":
            self.skipTest(f"the tests use the CLI run of {fixtures.cli_path()}")
        for name in ("trajectory.csv", "errors.csv", "summary.json", "lyapunov.csv"):
            self.assertTrue(os.path.isfile(os.path.join(self.folder, name)), name)


class ShortRunLayout(unittest.TestCase):
    """The run folder (either source) is what the figures assume."""

    @classmethod
    def setUpClass(cls):
        cls.folder, cls.source = fixtures.short_run()
        cls.traj = fixtures.read_columns(os.path.join(cls.folder, "trajectory.csv"))
        cls.err = fixtures.read_columns(os.path.join(cls.folder, "errors.csv"))
        with open(os.path.join(cls.folder, "summary.json")) as handle:
            cls.summary = json.load(handle)

    def test_headers(self):
        self.assertEqual(list(self.traj)[:7], ["t", "robot", "x", "y", "theta", "v", "omega"])
        self.assertEqual(list(self.err)[:8],
                         ["t", "robot", "ex", "ey", "etheta", "xbar", "ybar", "thetabar"])

    def test_paper_example_with_four_followers(self):
        robots = np.unique(self.traj["robot"].astype(int))
        self.assertEqual(robots.tolist(), [0, 1, 2, 3, 4])
        self.assertEqual(np.unique(self.err["robot"].astype(int)).tolist(), [1, 2, 3, 4])
        self.assertAlmostEqual(float(self.traj["t"][-1]), 5.0, delta=0.05)
        self.assertEqual(len(self.summary["offsets"]), 4)
        for key in ("scenario", "law", "kv", "komega", "period_s", "t_final_s"):
            self.assertIn(key, self.summary)

    def test_errors_are_offset_shifted_differences(self):
        offsets = np.asarray(self.summary["offsets"], dtype=float)
        t = np.unique(self.traj["t"])
        lead = fixtures.robot_rows(self.traj, 0)
        for i in range(1, 5):
            rows_t = fixtures.robot_rows(self.traj, i)
            rows_e = fixtures.robot_rows(self.err, i)
            common, it, ie = np.intersect1d(np.round(self.traj["t"][rows_t], 9),
                                            np.round(self.err["t"][rows_e], 9),
                                            return_indices=True)
            self.assertGreater(len(common), 0.9 * len(t))
            ex = self.traj["x"][rows_t][it] - self.traj["x"][lead][it] - offsets[i - 1, 0]
            ey = self.traj["y"][rows_t][it] - self.traj["y"][lead][it] - offsets[i - 1, 1]
            np.testing.assert_allclose(self.err["ex"][rows_e][ie], ex, atol=1e-4)
            np.testing.assert_allclose(self.err["ey"][rows_e][ie], ey, atol=1e-4)
            dth = self.traj["theta"][rows_t][it] - self.traj["theta"][lead][it]
            wrapped = np.angle(np.exp(1j * (self.err["etheta"][rows_e][ie] - dth)))
            np.testing.assert_allclose(wrapped, 0.0, atol=1e-4)


if __name__ == "__main__":
    unittest.main()
