"""``python3 -m cotrack.plot DIR`` — see ``cotrack.plot.cli``."""

import sys

from cotrack.plot.cli import main

if __name__ == "__main__":
    sys.exit(main())
