"""What the oracle tests share: comparing the module's arrays with a reference's, and the CLI
whose --json the results' to_dict() must equal."""

import os
import pathlib

import numpy as np
import pytest

import mova

# Two implementations of the same double-precision formula agree to about this, relative to the
# largest value.
RTOL = 1e-10


def assert_close(actual, expected, rtol=RTOL):
    """Max |actual - expected| <= rtol * max |expected|, with the same shape."""
    actual = np.asarray(actual)
    expected = np.asarray(expected)
    assert actual.shape == expected.shape
    scale = np.max(np.abs(expected))
    err = np.max(np.abs(actual - expected))
    assert err <= rtol * scale, f"max error {err:.3e} > {rtol:.0e} * {scale:.3e}"


def mova_cli():
    """The mova command-line tool: $MOVA_CLI, else the one beside the module (mova.cli_path():
    the installed package's bin/mova, or the build tree's apps/mova/mova)."""
    if os.environ.get("MOVA_CLI"):
        return pathlib.Path(os.environ["MOVA_CLI"])
    try:
        return pathlib.Path(mova.cli_path())
    except FileNotFoundError as error:
        pytest.skip(f"no mova command-line tool ({error}); set MOVA_CLI to it")
