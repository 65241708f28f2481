"""The console script `mova` (and `python -m mova`): runs the C++ CLI shipped in the package."""
import os
import sys

from ._package import cli_path


def main() -> int:
    """Runs the bundled CLI in place of this process; returns 2 (its usage error) if it can't."""
    try:
        path = cli_path()
    except FileNotFoundError as error:
        print(f"mova: {error}", file=sys.stderr)
        return 2
    if not os.access(path, os.X_OK):
        print(f"mova: {path} is not executable; reinstall the package "
              "(scripts/install-python.sh)", file=sys.stderr)
        return 2
    sys.stdout.flush()
    sys.stderr.flush()
    # argv[0] "mova": the CLI's usage lines then read `mova ...`, not the path inside the package.
    os.execv(path, ["mova", *sys.argv[1:]])  # replaces this process, or raises OSError
