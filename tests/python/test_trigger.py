"""The trigger figure: one curve per predictor, the periodic point, from scripts/trigger's CSV."""

import os
import tempfile
import unittest

import numpy as np

from cotrack.plot.trigger import main, read_trigger, trigger_figure


class TriggerFigure(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.csv = os.path.join(self.dir.name, "trigger.csv")
        with open(self.csv, "w") as f:
            f.write("predictor,c0,final_error,settling_time_s,messages_per_robot_s\n")
            f.write("periodic,0,1e-5,74,37.5\n")
            for c0, m, e in ((0.1, 7.5, 0.5), (0.001, 16.3, 0.007), (0.01, 11.3, 0.06)):
                f.write(f"leader,{c0},{e},,{m}\n")
            f.write("hold,0.1,1.1,,16.4\n")

    def tearDown(self):
        self.dir.cleanup()

    def test_curves_sorted_by_c0(self):
        data = read_trigger(self.csv)
        self.assertEqual([r[0] for r in data["leader"]], [0.001, 0.01, 0.1])
        fig = trigger_figure(data)
        ax = fig.axes[0]
        leader = next(line for line in ax.lines if line.get_gid() == "trigger-leader")
        np.testing.assert_array_equal(leader.get_xdata(), [16.3, 11.3, 7.5])
        np.testing.assert_array_equal(leader.get_ydata(), [0.007, 0.06, 0.5])
        periodic = next(line for line in ax.lines if line.get_gid() == "periodic")
        np.testing.assert_array_equal(periodic.get_xdata(), [37.5])
        self.assertEqual((ax.get_xscale(), ax.get_yscale()), ("log", "log"))

    def test_main(self):
        out = os.path.join(self.dir.name, "t.png")
        self.assertEqual(main([self.csv, "--out", out]), 0)
        self.assertTrue(os.path.getsize(out) > 0)
        with open(self.csv, "w") as f:
            f.write("predictor,c0\nhold,1\n")
        self.assertEqual(main([self.csv, "--out", out]), 2)


if __name__ == "__main__":
    unittest.main()
