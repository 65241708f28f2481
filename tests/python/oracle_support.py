"""What the oracle tests share: comparing the module's arrays with a reference's."""

import numpy as np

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
