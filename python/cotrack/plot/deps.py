"""Checking that the third-party packages the figures need are importable.

Only the standard library is used here, so the check itself cannot fail to import.
"""

import importlib

# import name -> Debian package providing it for /usr/bin/python3
REQUIRED = (
    ("matplotlib", "python3-matplotlib"),
    ("numpy", "python3-numpy"),
    ("PIL", "python3-pil"),
)

INSTALL_HINT = "apt-get install " + " ".join(deb for _, deb in REQUIRED)


class MissingDependencies(ImportError):
    """Raised when one or more of the REQUIRED packages cannot be imported."""

    def __init__(self, missing):
        self.missing = list(missing)  # [(import name, debian package, reason)]
        names = ", ".join(f"{mod} ({deb})" for mod, deb, _ in self.missing)
        super().__init__(
            f"cannot import {names}; install the Debian packages with "
            f"`{INSTALL_HINT}` and run Debian's /usr/bin/python3"
        )


def check_dependencies():
    """Import every REQUIRED package; raise MissingDependencies naming those that fail."""
    missing = []
    for module, debian in REQUIRED:
        try:
            importlib.import_module(module)
        except ImportError as exc:  # includes ModuleNotFoundError
            missing.append((module, debian, str(exc)))
    if missing:
        raise MissingDependencies(missing)
