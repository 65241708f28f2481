"""Typed results: dicts of NumPy arrays and numbers with attribute access.

A result is a ``dict`` (so ``r["q_ns"]`` keeps working) whose keys are also attributes
(``r.q_ns``), in the manner of SciPy's ``OptimizeResult``. ``to_dict()`` gives the library's JSON
of the same result: what the CLI writes with ``--json``, without the keys only the CLI adds (the
input file, elapsed time, output paths). The bindings build them with ``make_result`` in
python/result.hpp.
"""
from __future__ import annotations

import copy
import types
from typing import Any, Dict, Optional

__all__ = ["Result", "Recording", "OrientationEstimate"]


class Result(Dict[str, Any]):
    """A result of mova: a dict with attribute access and ``to_dict()``."""

    def __init__(self, values: Dict[str, Any], json: Optional[Any] = None) -> None:
        super().__init__(values)
        # Not a key: kept out of the mapping so that keys() are the result's fields only.
        object.__setattr__(self, "_json", json)

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no field '{name}'; fields: {', '.join(self)}"
            ) from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only (use r['{name}'] = … on a copy)")

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self.keys()))

    def __repr__(self) -> str:
        def describe(value: Any) -> str:
            shape = getattr(value, "shape", None)
            if shape is not None:
                return f"array{tuple(shape)}"
            if isinstance(value, dict):
                return "{" + ", ".join(value) + "}"
            if isinstance(value, list):
                return f"list[{len(value)}]"
            return repr(value)

        fields = ",\n  ".join(f"{k}={describe(v)}" for k, v in self.items())
        return f"{type(self).__name__}(\n  {fields})"

    def __reduce__(self) -> Any:
        return (type(self), (dict(self), self._json))

    def to_dict(self) -> Any:
        """The library's JSON of this result (what ``mova … --json`` writes), a fresh copy."""
        if self._json is None:
            raise NotImplementedError(f"{type(self).__name__} has no JSON form")
        return copy.deepcopy(self._json)

    def to_pandas(self) -> Any:
        """This result as a pandas DataFrame (needs pandas: apt-get install python3-pandas)."""
        raise NotImplementedError(f"{type(self).__name__} has no table form")


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as error:  # pragma: no cover - depends on the machine
        raise ImportError(
            "to_pandas() needs pandas: apt-get install python3-pandas (or pip install pandas)"
        ) from error
    return pandas


class Recording(types.SimpleNamespace):
    """A recording as read_recording returns it: t_s (N,) [s], acc (N, 3) [m/s²] specific force,
    gyr (N, 3) [rad/s], mag (N, 3) [µT] or None, and what the reader found (see its docstring)."""


# The result classes of each area follow, one section per area (bindings name them in
# make_result). Each gives its fields' units in its docstring.

# --- orientation ---------------------------------------------------------------------------


class OrientationEstimate(Result):
    """estimate_orientation's result, one row per sample of the recording.

    t_s (N,) [s]; q_ns (N, 4) [w, x, y, z], rotating sensor coordinates into the navigation frame;
    gyr_bias (N, 3) [rad/s]; orientation_std_rad (N, 3) [rad], the std of the orientation error
    about the navigation frame's axes; flags: dict of (N,) booleans (acc_used, mag_used,
    mag_disturbed, at_rest, acc_saturated, gyr_saturated); init_q_ns (4,), init_gyr_bias (3,)
    [rad/s], init_rest_s (begin, end) [s] or None; magnetometer (the use), smoothed, warnings,
    report. ``to_dict()`` is the summary ``mova orient --json`` writes.
    """

    def to_pandas(self) -> Any:
        """A DataFrame indexed by t_s: qw, qx, qy, qz, gyr_bias_{x,y,z}_rad_s,
        orientation_std_{x,y,z}_rad and one boolean column per flag."""
        pandas = _pandas()
        columns: Dict[str, Any] = {}
        for k, name in enumerate(("qw", "qx", "qy", "qz")):
            columns[name] = self["q_ns"][:, k]
        for k, axis in enumerate("xyz"):
            columns[f"gyr_bias_{axis}_rad_s"] = self["gyr_bias"][:, k]
        for k, axis in enumerate("xyz"):
            columns[f"orientation_std_{axis}_rad"] = self["orientation_std_rad"][:, k]
        columns.update(self["flags"])
        return pandas.DataFrame(columns, index=pandas.Index(self["t_s"], name="t_s"))



# --- io, statistics, signal, control -------------------------------------------------------


# --- tremor, joint centre, calibration, balance, identification, simulation ----------------
