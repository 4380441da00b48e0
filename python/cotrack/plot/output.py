"""Writing figures: to a temporary name in the target folder, then renamed into place,
so a reader never sees a half-written file."""

import contextlib
import os
import tempfile

from cotrack.plot.style import DPI, RC

import matplotlib as mpl

FORMATS = ("png", "svg")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path next to ``path`` (same extension); rename it on success."""
    path = os.fspath(path)
    folder, base = os.path.split(os.path.abspath(path))
    stem, ext = os.path.splitext(base)
    fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".tmp{ext}", dir=folder)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def save_figure(fig, stem, formats=FORMATS, dpi=DPI):
    """Save ``fig`` as ``stem.<fmt>`` for each format; return the paths written.

    The figure keeps its size (no tight bounding box), so a PNG is figsize × dpi pixels.
    """
    written = []
    for fmt in formats:
        path = f"{os.fspath(stem)}.{fmt}"
        with atomic_path(path) as tmp, mpl.rc_context(RC):
            fig.savefig(tmp, format=fmt, dpi=dpi)
        written.append(path)
    return written
