"""mova: inertial sensors for human movement analysis.

Arrays are NumPy arrays in SI units (m/s², rad/s, s, Hz); quaternions are [w, x, y, z].

Errors: every bad input or setting raises ``mova.Error`` (a ``ValueError``) with a message that
names the Python argument or keyword. An argument of the wrong type or shape, which pybind11
rejects before any C++ runs, raises ``mova.ArgumentError``: a ``mova.Error`` that is also a
``TypeError``, so that ``except TypeError`` (what NumPy and SciPy raise for wrong types) and
``except mova.Error`` both catch it.
"""
import functools as _functools

import numpy as _np

from . import _mova
from ._mova import *  # noqa: F401,F403
from ._mova import ArgumentError, Error, __version__  # noqa: F401
from ._package import cli_path, sample_data_dir  # noqa: F401
from ._results import Recording, Result  # noqa: F401  (for isinstance; results are dicts)
from .conversions import *  # noqa: F401,F403


_ndarray = _np.ndarray


def _complex_argument(name, args, kwargs):
    """The ArgumentError for a complex array among the arguments, or None. NumPy would drop the
    imaginary part converting it to float64, with only a warning; no function of mova takes
    one."""
    for where, value in (*enumerate(args), *kwargs.items()):
        if type(value) is _ndarray and value.dtype.kind == "c":
            what = f"argument {where + 1}" if isinstance(where, int) else where
            return ArgumentError(
                f"{name}(): {what} is a complex array ({value.dtype}); mova takes real arrays. "
                "Fix: pass its .real, .imag or abs()")
    return None


def _raises_mova_errors(function):
    """function, with a TypeError raised by the extension itself (pybind11's "incompatible
    function arguments", or a C++ argument check) re-raised as mova.ArgumentError."""
    name = function.__name__

    @_functools.wraps(function)
    def call(*args, **kwargs):
        # The common case costs a type test per argument; the error is built only when needed.
        for value in args:
            if type(value) is _ndarray and value.dtype.kind == "c":
                raise _complex_argument(name, args, kwargs)
        if kwargs:
            for value in kwargs.values():
                if type(value) is _ndarray and value.dtype.kind == "c":
                    raise _complex_argument(name, args, kwargs)
        try:
            return function(*args, **kwargs)
        except TypeError as error:
            # Raised inside Python code the function called back (a frame below this one):
            # not an argument mismatch of ours, left as it is.
            if error.__traceback__ is not None and error.__traceback__.tb_next is not None:
                raise
            raise ArgumentError(str(error)) from None

    # Found as mova.<name> (pybind11 says PyCapsule.<name>), so that pickle and multiprocessing
    # can send it by reference.
    call.__module__, call.__qualname__ = __name__, name
    return call


def _wrap_module_functions():
    builtin = type(_mova.read_recording)
    for name in dir(_mova):
        value = getattr(_mova, name)
        if not name.startswith("_") and isinstance(value, builtin):
            globals()[name] = _raises_mova_errors(value)


_wrap_module_functions()
del _wrap_module_functions
