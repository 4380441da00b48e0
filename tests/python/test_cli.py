"""``python3 -m cotrack.plot``: outputs, options, and its exit statuses 2 and 3."""

import contextlib
import io
import os
import shutil
import subprocess
import sys
import unittest
from unittest import mock

import fixtures


def plot(*args, env=None):
    return subprocess.run([fixtures.PYTHON, "-m", "cotrack.plot", *args], capture_output=True,
                          text=True, env=env or fixtures.plot_env(), timeout=600)


def produced(folder):
    return sorted(f for f in os.listdir(folder)
                  if f.endswith((".png", ".svg", ".gif", ".pdf")))


class Rendering(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder, cls.source = fixtures.short_run()

    def test_renders_every_figure_and_prints_each_path(self):
        folder = fixtures.copy_of(self.folder)
        shutil.copy(fixtures.synthetic_sampling(), os.path.join(folder, "sampling.csv"))
        shutil.copy(os.path.splitext(fixtures.synthetic_sampling())[0] + ".json",
                    os.path.join(folder, "sampling.json"))
        has_lyapunov = os.path.exists(os.path.join(folder, "lyapunov.csv"))
        proc = plot(folder)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        printed = proc.stdout.split()
        expected = ["formation.png", "formation.svg", "errors.png", "errors.svg"]
        if has_lyapunov:
            expected += ["lyapunov.png", "lyapunov.svg"]
        expected += ["sampling.png", "sampling.svg", "formation.gif"]
        self.assertEqual([os.path.basename(p) for p in printed], expected)
        for path in printed:
            self.assertTrue(os.path.isfile(path), path)
            self.assertEqual(os.path.dirname(os.path.abspath(path)), os.path.abspath(folder))
        self.assertEqual(produced(folder), sorted(expected))
        self.assertEqual([f for f in os.listdir(folder) if f.startswith(".")], [])

    def test_only_and_formats(self):
        folder = fixtures.copy_of(self.folder)
        proc = plot(folder, "--only", "errors", "--formats", "png")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(proc.stdout.splitlines(), [os.path.join(folder, "errors.png")])
        self.assertEqual(produced(folder), ["errors.png"])

    def test_no_gif_and_missing_optional_inputs_are_skipped(self):
        folder = fixtures.copy_of(fixtures.synthetic_run())
        os.remove(os.path.join(folder, "lyapunov.csv"))
        proc = plot(folder, "--no-gif", "--formats", "svg")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(produced(folder), ["errors.svg", "formation.svg"])
        self.assertIn("lyapunov", proc.stderr)

    def test_sampling_option(self):
        folder = fixtures.copy_of(self.folder)
        proc = plot(folder, "--only", "sampling", "--sampling", fixtures.synthetic_sampling(),
                    "--formats", "png")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(produced(folder), ["sampling.png"])

    def test_help_teaches_with_an_example(self):
        proc = plot("--help")
        self.assertEqual(proc.returncode, 0)
        self.assertIn("example", proc.stdout)
        self.assertIn("python3 -m cotrack.plot out/paper", proc.stdout)
        for option in ("--formats", "--only", "--no-gif", "--sampling"):
            self.assertIn(option, proc.stdout)


class MissingPackages(unittest.TestCase):
    """Exit status 3 and one message naming the Debian packages."""

    def assert_message(self, text):
        self.assertIn("apt-get install python3-matplotlib python3-numpy python3-pil", text)
        self.assertIn("matplotlib", text)

    def test_import_blocked_in_process(self):
        from cotrack.plot import cli
        folder, _ = fixtures.short_run()
        stderr = io.StringIO()
        # None in sys.modules makes `import matplotlib` raise ImportError
        with mock.patch.dict(sys.modules, {"matplotlib": None}), \
                contextlib.redirect_stderr(stderr):
            status = cli.main([folder, "--only", "errors"])
        self.assertEqual(status, 3)
        self.assert_message(stderr.getvalue())
        self.assertEqual(len(stderr.getvalue().strip().splitlines()), 1)

    def test_import_blocked_in_a_subprocess(self):
        shadow = fixtures.scratch_dir("no-matplotlib-")
        os.makedirs(os.path.join(shadow, "matplotlib"))
        with open(os.path.join(shadow, "matplotlib", "__init__.py"), "w") as handle:
            handle.write("raise ImportError('simulated: matplotlib is not installed')\n")
        env = fixtures.plot_env()
        env["PYTHONPATH"] = shadow + os.pathsep + env["PYTHONPATH"]
        folder, _ = fixtures.short_run()
        out = fixtures.copy_of(folder)
        proc = plot(out, env=env)
        self.assertEqual(proc.returncode, 3, proc.stderr)
        self.assert_message(proc.stderr)
        self.assertEqual(proc.stdout, "")
        self.assertEqual(produced(out), [])


class MalformedInput(unittest.TestCase):
    """Exit status 2 and a message naming the file (and line)."""

    @classmethod
    def setUpClass(cls):
        cls.folder, _ = fixtures.short_run()

    def corrupt(self, name, line, text):
        folder = fixtures.copy_of(self.folder)
        path = os.path.join(folder, name)
        with open(path) as handle:
            lines = handle.read().splitlines()
        lines[line - 1] = text
        with open(path, "w") as handle:
            handle.write("\n".join(lines) + "\n")
        return folder

    def assert_rejected(self, folder, *names, args=()):
        proc = plot(folder, *args)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        for name in names:
            self.assertIn(name, proc.stderr)
        self.assertEqual(len(proc.stderr.strip().splitlines()), 1, proc.stderr)
        self.assertEqual(produced(folder), [])
        return proc

    def test_non_number_in_trajectory(self):
        folder = self.corrupt("trajectory.csv", 5, "0.04,3,abc,1,2,3,4")
        self.assert_rejected(folder, "trajectory.csv", "line 5", "abc")

    def test_short_row_in_errors(self):
        folder = self.corrupt("errors.csv", 7, "0.04,2,0.1")
        self.assert_rejected(folder, "errors.csv", "line 7")

    def test_wrong_header(self):
        folder = self.corrupt("trajectory.csv", 1, "time,robot,x,y,theta,v,omega")
        self.assert_rejected(folder, "trajectory.csv", "line 1", "t")

    def test_missing_errors_csv(self):
        folder = fixtures.copy_of(self.folder)
        os.remove(os.path.join(folder, "errors.csv"))
        self.assert_rejected(folder, "errors.csv", "not found")

    def test_robot_missing_from_a_time(self):
        folder = fixtures.copy_of(self.folder)
        path = os.path.join(folder, "trajectory.csv")
        with open(path) as handle:
            lines = handle.read().splitlines()
        del lines[8]  # a follower of the second time
        with open(path, "w") as handle:
            handle.write("\n".join(lines) + "\n")
        self.assert_rejected(folder, "trajectory.csv", "line")

    def test_bad_sampling_csv(self):
        folder = fixtures.copy_of(self.folder)
        bad = os.path.join(folder, "sweep.csv")
        with open(bad, "w") as handle:
            handle.write("period,final_error,max_error,converged\n0.04,0.1,1,maybe\n")
        self.assert_rejected(folder, "sweep.csv", "line 2",
                             args=("--sampling", bad, "--formats", "png"))

    def test_bad_summary_json(self):
        folder = fixtures.copy_of(self.folder)
        with open(os.path.join(folder, "summary.json"), "w") as handle:
            handle.write("{not json")
        self.assert_rejected(folder, "summary.json")

    def test_explicitly_requested_lyapunov_missing(self):
        folder = fixtures.copy_of(self.folder)
        with contextlib.suppress(FileNotFoundError):
            os.remove(os.path.join(folder, "lyapunov.csv"))
        self.assert_rejected(folder, "lyapunov.csv", args=("--only", "lyapunov"))

    def test_bad_option(self):
        proc = plot(self.folder, "--only", "nonsense")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("nonsense", proc.stderr)


if __name__ == "__main__":
    unittest.main()
