"""`python -m mova ...` is the `mova` command-line tool."""
import sys

from ._cli import main

if __name__ == "__main__":  # stubtest imports every submodule: running the CLI then would exit
    sys.exit(main())
