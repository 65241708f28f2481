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

__all__ = ["Result", "Recording", "OrientationEstimate", "TimingReport", "FrequencyResponse",
           "PlausibilityWarning", "CareSolution", "Multisine", "GyroscopeUnitCheck"]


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

    def to_pandas(self) -> Any:
        """A DataFrame indexed by t_s [s] with the columns write_recording_csv writes:
        acc_x_m_s2 … gyr_z_rad_s, mag_x_uT … (acc1_…, acc2_… with several IMUs; the unit part
        is the stored unit, e.g. counts), then the extra columns under their own names."""
        pandas = _pandas()
        imus = getattr(self, "imus", None) or [self]
        columns: Dict[str, Any] = {}
        for i, imu in enumerate(imus):
            number = str(i + 1) if len(imus) > 1 else ""
            for sensor, default_unit in (("acc", "m_s2"), ("gyr", "rad_s"), ("mag", "uT")):
                samples = getattr(imu, sensor, None)
                if samples is None:
                    continue
                unit = getattr(imu, sensor + "_unit", None) or default_unit
                for axis, name in enumerate("xyz"):
                    columns[f"{sensor}{number}_{name}_{unit}"] = samples[:, axis]
        for name, values in (getattr(self, "extra", None) or {}).items():
            columns[name] = values
        index = pandas.Index(self.t_s, name="t_s")
        return pandas.DataFrame(columns, index=index)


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


class TimingReport(Result):
    """timing_report(): samples, median_rate_hz [Hz], regular (bool), gaps [{sample, begin_s,
    end_s, duration_s} in s] and streams [{sensor, source, samples, median_rate_hz, regular,
    longest_gap_s, total_gap_s, gaps}]. to_dict() is the "timing" block of mova info --json."""


class FrequencyResponse(Result):
    """estimate_frf(): f_hz (K,) [Hz], H (K, n, n) complex (T = -H phi), condition (K,) of
    S_dphi, segments (periods averaged). to_dict() is mova frf --json without its file keys."""

    def to_pandas(self) -> Any:
        """One row per frequency (index f_hz): H<i><j> (complex) and condition."""
        pandas = _pandas()
        H = self["H"]
        columns: Dict[str, Any] = {}
        for i in range(H.shape[1]):
            for j in range(H.shape[2]):
                columns[f"H{i + 1}{j + 1}"] = H[:, i, j]
        columns["condition"] = self["condition"]
        return pandas.DataFrame(columns, index=pandas.Index(self["f_hz"], name="f_hz"))


class CareSolution(Result):
    """solve_care(): P (n, n) stabilising solution, K = R⁻¹ BᵀP (m, n), residual (‖Riccati
    residual‖_F / max(1, ‖Q‖_F)), closed_loop_abscissa (largest real part of eig(A - B K),
    < 0). No JSON form."""


class Multisine(Result):
    """design_multisine(): f_hz (K,) [Hz], phase_rad (K, channels) [rad], amplitude, period_s
    [s], invert_after_periods; what multisine_sample() takes. No JSON form."""


class GyroscopeUnitCheck(Result):
    """check_gyroscope_unit(): verdict, scale (the factor the stored gyroscope needs), intervals,
    field_intervals, total_rotation_deg, residual_deg, residual_unscaled_deg [deg], reason. No
    JSON form."""


class PlausibilityWarning(Result):
    """A plausibility warning: code (stable identifier), message (naming Python keywords),
    option (the keyword that would change it, or ""), value. to_dict() is its entry in the
    warnings of mova … --json: code, message (in Python's words), and the option as the library
    names it ("ReadOptions::gyr_unit"; the CLI adds its flag) and value when there are any."""


# --- tremor, joint centre, calibration, balance, identification, simulation ----------------
