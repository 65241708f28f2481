"""`python -m mova ...` is the `mova` command-line tool."""
import sys

from ._cli import main

sys.exit(main())
