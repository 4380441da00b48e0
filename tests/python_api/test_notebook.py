"""examples/paper.ipynb runs from top to bottom (Debian's jupyter-nbconvert and
python3-ipykernel); any cell's error fails the test. The executed copy goes to a temporary
folder, never into the repository."""

import os
import pathlib
import shutil
import subprocess
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]


class PaperNotebook(unittest.TestCase):
    def test_every_cell_runs(self):
        try:
            import nbconvert  # noqa: F401
            import ipykernel  # noqa: F401
        except ImportError:
            self.skipTest("jupyter-nbconvert or python3-ipykernel is not installed")
        with tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, JUPYTER_CONFIG_DIR=os.path.join(tmp, "config"),
                       JUPYTER_DATA_DIR=os.path.join(tmp, "data"), IPYTHONDIR=os.path.join(tmp, "ipython"))
            env.pop("MPLBACKEND", None)  # the kernel's own inline backend
            r = subprocess.run(["/usr/bin/python3", "-m", "nbconvert", "--to", "notebook", "--execute",
                                "--ExecutePreprocessor.timeout=300", "--output-dir", tmp,
                                str(ROOT / "examples/paper.ipynb")],
                               env=env, capture_output=True, text=True, timeout=600)
            self.assertEqual(r.returncode, 0, r.stderr[-3000:])
            import json
            executed = json.loads((pathlib.Path(tmp) / "paper.ipynb").read_text())
            cells = [c for c in executed["cells"] if c["cell_type"] == "code"]
            self.assertTrue(all(c.get("execution_count") for c in cells))
            errors = [o for c in cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
            self.assertEqual(errors, [])


if __name__ == "__main__":
    unittest.main()
