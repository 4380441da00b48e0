"""cotrack — Python side of the cotrack toolkit.

Sub-packages:
    cotrack.plot   figures of a run folder written by ``cotrack run``
                   (``python3 -m cotrack.plot DIR``).

Importing ``cotrack`` or ``cotrack.plot`` needs only the standard library; NumPy,
Matplotlib and Pillow are imported when a figure is first asked for.
"""

__all__ = ["plot"]
