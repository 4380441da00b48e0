"""``python -m cotrack.plot.sampling_cli DIR``: the sampling figure of ``cotrack analyze``.

DIR holds sampling.csv (and sampling.json) as ``cotrack analyze --plot`` or
``--sweep-period`` writes them; no run folder is needed. Writes DIR/sampling.{png,svg} and
prints their paths. Exit status as ``python -m cotrack.plot``: 0 ok, 2 bad input, 3 missing
packages.
"""

import os
import sys

from cotrack.plot.cli import EXIT_INPUT, EXIT_OK, use_file_backend


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m cotrack.plot.sampling_cli DIR", file=sys.stderr)
        return EXIT_INPUT
    status = use_file_backend("cotrack.plot")
    if status is not None:
        return status
    from cotrack.plot.fig_sampling import sampling_figure
    from cotrack.plot.output import save_figure
    from cotrack.plot.runio import RunDataError, load_sampling

    directory = argv[0]
    try:
        sweep = load_sampling(os.path.join(directory, "sampling.csv"))
    except RunDataError as exc:
        print(f"cotrack.plot: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    for path in save_figure(sampling_figure(sweep), os.path.join(directory, "sampling")):
        print(path, flush=True)
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
