"""The analyses that mova-batch runs: how each one is called, how its options are checked before
any work, and which of its numbers make the headline columns of results.csv.

Each analysis is the library call the CLI command of the same name makes (docs/python.md, "The
CLI's commands in Python"), and fails where the command fails: a mova.Error is bad input or a bad
option (the CLI's exit code 2), a MethodFailure is a method that ran but gave no trustworthy
result (exit code 1), anything else is an internal error (exit code 3).
"""
import math
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional

import mova

EXIT_FAILURE = 1  # the method ran but gave no trustworthy result (the CLI's CommandFailure)
EXIT_BAD_INPUT = 2  # bad input data or a bad option (mova.Error)
EXIT_INTERNAL = 3  # anything else: a bug (please report it)

Json = Any
Row = Dict[str, Any]


class MethodFailure(Exception):
    """The method ran but its result is not trustworthy (the CLI exits 1 for these)."""


class _NotARecording:
    """Passed to an analysis to check its keywords alone: the library checks the options before
    it looks at the recording, and then refuses this object for having no t_s."""


def _probe(function: Callable[..., Any], options: Dict[str, Any]) -> None:
    """Raises mova.Error when function refuses one of options (a name or a value)."""
    try:
        function(_NotARecording(), **options)
    except mova.Error as error:
        if "has no t_s" not in str(error):
            raise
    else:  # pragma: no cover - the library would have to accept an object with no samples
        raise RuntimeError(f"{function.__name__} accepted a recording with no samples")


def _non_finite_key(value: Json, where: str = "") -> Optional[str]:
    """The key path of the first NaN or infinity in a JSON value, or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return where or "(the result)"
    if isinstance(value, dict):
        for key, item in value.items():
            found = _non_finite_key(item, f"{where}.{key}" if where else str(key))
            if found is not None:
                return found
    if isinstance(value, list):
        for index, item in enumerate(value):
            found = _non_finite_key(item, f"{where}[{index}]")
            if found is not None:
                return found
    return None


def _require_finite(result: Json, cause: str) -> None:
    """As the CLI's outputs: a result with non-finite numbers is a failure, not an output."""
    where = _non_finite_key(result)
    if where is not None:
        raise MethodFailure(f"the result holds a non-finite number at {where}: {cause}")


def _interval(row: Row, name: str, interval: Optional[List[float]]) -> None:
    row[f"{name}_low"] = None if interval is None else interval[0]
    row[f"{name}_high"] = None if interval is None else interval[1]


def _with_warnings(result: Json, warnings: List[Json]) -> Json:
    """The result with the recording's plausibility warnings after its own (as the CLI's)."""
    result.setdefault("warnings", [])
    result["warnings"] = list(result["warnings"]) + warnings
    return result


# --- info ----------------------------------------------------------------------------------


def _info_check(options: Dict[str, Any]) -> None:
    unknown = sorted(set(options) - {"gap_periods"})
    if unknown:
        raise mova.Error(f"unknown option '{unknown[0]}' of info; valid: gap_periods")
    if "gap_periods" in options:
        value = options["gap_periods"]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise mova.Error(f"info.gap_periods must be a number > 0 (got {value!r}). Fix: "
                             "give the gap threshold in sample periods, e.g. gap_periods=5")


def _info_run(recording: Any, options: Dict[str, Any], warnings: List[Json]) -> Json:
    timing = mova.timing_report(recording, **options).to_dict()
    stationary = []
    for imu in recording.imus:
        rest = mova.detect_stationary(recording.t_s, imu.acc, imu.gyr)
        stationary.append([segment.to_dict() for segment in rest.segments])
    t_s = recording.t_s
    result = {
        "samples": int(len(t_s)),
        "duration_s": float(t_s[-1] - t_s[0]) if len(t_s) else 0.0,
        "imus": len(recording.imus),
        "magnetometer": recording.mag is not None,
        "format": getattr(recording, "format", ""),
        "timing": timing,
        "stationary": stationary,
        "notes": list(getattr(recording, "notes", []) or []),
        "warnings": warnings,
    }
    _require_finite(result, "the time stamps or sensor values are far outside an IMU's")
    return result


def _info_rows(result: Json) -> List[Row]:
    timing = result["timing"]
    gaps = timing["gaps"]
    first_imu = result["stationary"][0] if result["stationary"] else []
    return [{
        "hand": "",
        "samples": result["samples"],
        "duration_s": result["duration_s"],
        "median_rate_hz": timing["median_rate_hz"],
        "regular": timing["regular"],
        "gaps": len(gaps),
        "longest_gap_s": max((gap["duration_s"] for gap in gaps), default=0.0),
        "stationary_segments": len(first_imu),
        "stationary_s": sum(segment["end_s"] - segment["begin_s"] for segment in first_imu),
        "warnings": len(result["warnings"]),
    }]


# --- orient --------------------------------------------------------------------------------


def _orient_run(recording: Any, options: Dict[str, Any], warnings: List[Json]) -> Json:
    result = _with_warnings(mova.estimate_orientation(recording, **options).to_dict(), warnings)
    _require_finite(result, "the sensor values are far outside an IMU's (check the units)")
    return result


def _orient_rows(result: Json) -> List[Row]:
    bias = result.get("final_gyr_bias_rad_s") or [None, None, None]
    row: Row = {"hand": "", "samples": result["samples"], "magnetometer": result["magnetometer"],
                "smoothed": result["smoothed"]}
    for key in ("share_acc_used", "share_mag_used", "share_mag_disturbed", "share_at_rest"):
        row[key] = result.get(key)
    for axis, value in zip("xyz", bias):
        row[f"final_gyr_bias_{axis}_rad_s"] = value
    row["warnings"] = len(result["warnings"])
    return [row]


# --- tremor --------------------------------------------------------------------------------

_TREMOR_CAUSE = ("the sample rate or the sensor values are far outside a phone's (check the "
                 "units)")


def _tremor_run(recording: Any, options: Dict[str, Any], warnings: List[Json]) -> Json:
    result = _with_warnings(mova.analyse_tremor(recording, **options).to_dict(), warnings)
    _require_finite(result, _TREMOR_CAUSE)
    return result


def _severity_row(hand: str, severity: Json) -> Row:
    """A row of the thesis' severity (8.27)-(8.30) of one hand, or of all cycles pooled."""
    row: Row = {"hand": hand, "cycles": severity.get("cycles_analysed")}
    for name in ("d_mean_mm", "d_std_mm", "d_95_mm"):
        row[name] = severity.get(name)
        _interval(row, name, severity.get(f"{name}_ci"))
    frequency = severity.get("frequency_hz") or {}
    row["frequency_hz"] = frequency.get("mean")
    row["state_radius_mm"] = severity.get("state_radius_mm")
    amplitude = severity.get("amplitude") or {}
    row["kinetic_rms_mm"] = amplitude.get("kinetic_rms_mm")
    row["postural_rms_mm"] = amplitude.get("postural_rms_mm")
    return row


def _tremor_rows(result: Json) -> List[Row]:
    """One row per hand analysed, then 'all' (every cycle pooled, what mova tremor reports
    first) unless one hand did them all; a phone held with no cycle has one 'all' row, with
    its postural tremor."""
    rows = [_severity_row(hand, severity) for hand, severity in result["hands"].items()]
    if len(rows) != 1:  # with one hand, all cycles pooled are that hand's
        rows.append(_severity_row("all", result))
    postural = result.get("postural") or {}
    spectral = result.get("spectral") or {}
    for row in rows:
        row["postural_amplitude_mm"] = postural.get("amplitude_mm")
        row["postural_frequency_hz"] = postural.get("frequency_hz")
        row["dominant_frequency_hz"] = (spectral.get("acc_z") or {}).get("dominant_frequency_hz")
        row["time_domain"] = result["time_domain"]
        row["warnings"] = len(result["warnings"])
    return rows


# --- calibrate -----------------------------------------------------------------------------


def _calibrate_run(recording: Any, options: Dict[str, Any], warnings: List[Json]) -> Json:
    result = _with_warnings(mova.calibrate_accelerometer(recording, **options).to_dict(),
                            warnings)
    if result["status"] != "ok":  # as mova calibrate: exit 1 (the file written but for
        raise MethodFailure(f"calibration {result['status']}: {result['message']}")  # -ill-)
    _require_finite(result, "the accelerometer values are far outside an IMU's (check the unit)")
    return result


def _calibrate_rows(result: Json) -> List[Row]:
    row: Row = {"hand": "", "status": result["status"], "converged": result["converged"],
                "iterations": result["iterations"],
                "static_norm_rms_error_m_s2": result["static_norm_rms_error"]}
    for i, axis in enumerate("xyz"):
        row[f"D_{axis}{axis}"] = result["D"][i][i]
    for i, axis in enumerate("xyz"):
        row[f"b_{axis}_m_s2"] = result["b"][i]
    for i, axis in enumerate("xyz"):
        row[f"gyro_bias_{axis}_rad_s"] = result["gyro_bias"][i]
    return [row]


# --- joint ---------------------------------------------------------------------------------


def _joint_run(recording: Any, options: Dict[str, Any], warnings: List[Json]) -> Json:
    estimate = mova.estimate_joint_centre(recording, **options)
    result = _with_warnings(estimate.to_dict(), warnings)
    if not estimate["well_conditioned"]:  # as mova joint
        raise MethodFailure(
            "the joint centre is not determined by this motion: along its worst direction r is "
            f"uncertain by {1e3 * estimate['worst_std']:.1f} mm (condition number "
            f"{estimate['condition']:.0f}). Fix: move both links about all their axes (swings "
            "in two planes, and circles)")
    if not estimate["converged"]:
        raise MethodFailure(f"the solver did not converge in {estimate['iterations']} "
                            "iterations. Fix: check the recording (two rigid links), or try "
                            "another method")
    _require_finite(result, "the sensor values are far outside an IMU's (check the units)")
    return result


def _joint_rows(result: Json) -> List[Row]:
    row: Row = {"hand": "", "method": result["method"]}
    for name in ("r1", "r2"):
        for axis, value in zip("xyz", result[name]):
            row[f"{name}_{axis}_m"] = value
    row["worst_std_m"] = result["worst_std"]
    row["condition"] = result["condition"]
    row["samples_used"] = result["samples_used"]
    row["converged"] = result["converged"]
    return [row]


@dataclass(frozen=True)
class Analysis:
    """An analysis of mova-batch: the CLI command of this name, called in-process."""

    name: str
    check: Callable[[Dict[str, Any]], None]  # raises mova.Error for a bad option
    run: Callable[[Any, Dict[str, Any], List[Json]], Json]  # the JSON, or raises
    rows: Callable[[Json], List[Row]]  # the headline rows of that JSON
    keywords: str  # where the options are documented


ANALYSES: Dict[str, Analysis] = {
    analysis.name: analysis for analysis in (
        Analysis("info", _info_check, _info_run, _info_rows, "gap_periods (timing_report)"),
        Analysis("orient", lambda o: _probe(mova.estimate_orientation, o), _orient_run,
                 _orient_rows, "help(mova.estimate_orientation), mova.OrientationOptions"),
        Analysis("tremor", lambda o: _probe(mova.analyse_tremor, o), _tremor_run,
                 _tremor_rows, "help(mova.analyse_tremor), mova.TremorOptions"),
        Analysis("calibrate", lambda o: _probe(mova.calibrate_accelerometer, o),
                 _calibrate_run, _calibrate_rows,
                 "help(mova.calibrate_accelerometer), mova.AccCalibrationOptions"),
        Analysis("joint", lambda o: _probe(mova.estimate_joint_centre, o), _joint_run,
                 _joint_rows, "help(mova.estimate_joint_centre), mova.JointOptions"),
    )
}


def check_read_options(options: Dict[str, Any]) -> None:
    """Raises mova.Error for an option read_recording does not have (names and types)."""
    mova.ReadOptions(**options)
