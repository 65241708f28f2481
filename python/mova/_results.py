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
    gyr (N, 3) [rad/s], mag (N, 3) [µT] or None, and what the reader found (see its docstring).

    acc, gyr and mag are the first sensor's, and what the analyses use for it: assign them
    (``rec.acc = calibrated``, ``rec.mag = None``, and ``rec.gyr_unit = 'rad_s'`` after
    converting counts) to analyse something else. imus lists every sensor; imus[1:] are the
    others (imus[0] is only a view of the first as read)."""

    def to_pandas(self) -> Any:
        """A DataFrame indexed by t_s [s] with the columns write_recording_csv writes:
        acc_x_m_s2 … gyr_z_rad_s, mag_x_uT … (acc1_…, acc2_… with several IMUs; the unit part
        is the stored unit, e.g. counts), then the extra columns under their own names."""
        pandas = _pandas()
        imus = getattr(self, "imus", None) or [self]
        columns: Dict[str, Any] = {}
        for i, imu in enumerate(imus):
            number = str(i + 1) if len(imus) > 1 else ""

            def field(name: str, i: int = i, imu: Any = imu) -> Any:
                # The first sensor's arrays and units are the recording's own, as for analyses.
                return getattr(self if i == 0 and hasattr(self, name) else imu, name, None)

            for sensor, default_unit in (("acc", "m_s2"), ("gyr", "rad_s"), ("mag", "uT")):
                samples = field(sensor)
                if samples is None:
                    continue
                unit = field(sensor + "_unit") or default_unit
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


class TremorSpectra(Result):
    """Welch spectra of each axis (tremor_spectra, TremorAnalysis.spectral): keys acc_x … acc_z
    and, with a gyroscope, gyr_x … gyr_z, each {f_hz (F,) [Hz], psd (F,) [unit²/Hz], power
    [unit²] over the band (8.1), dominant_frequency_hz [Hz] (8.2), unit ('m/s^2' or 'rad/s')}.
    ``to_pandas()``: one row per frequency, one PSD column per axis."""

    def to_pandas(self) -> Any:
        pd = _pandas()
        axes = list(self)
        if not axes:
            return pd.DataFrame()
        f_hz = self[axes[0]]["f_hz"]
        table = pd.DataFrame({f"{name}_psd": self[name]["psd"] for name in axes}, index=f_hz)
        table.index.name = "f_hz"
        return table


class HandTremor(Result):
    """The tremor severity of one hand, or of all cycles pooled (Paper IV): hand, cycles
    (indices into TremorAnalysis.cycles), state_radius_mm [mm] (ring width r used, (8.20)),
    d_mean_mm, d_std_mm, d_95_mm [mm] (8.27)-(8.30) and their 95 % intervals *_ci (low, high)
    [mm] (None without a bootstrap), invariant_distribution (M,), transition_matrix (M, M),
    frequency_hz [Hz] (mean of frequency_estimates_hz, (8.15)-(8.17)), kinetic_rms_mm and
    postural_rms_mm [mm]. ``to_dict()`` is the severity's JSON (tremor::to_json)."""


class PosturalTremor(Result):
    """The postural tremor of a phone held with no cycle: amplitude_mm, rms_3d_mm [mm],
    frequency_hz [Hz] over the recording, band_hz (low, high) [Hz], window_s [s] and windows
    [{t_start_s, t_end_s [s], amplitude_mm, rms_3d_mm [mm], frequency_hz [Hz], axis_n (3,)}].
    Not the thesis' d_mean. ``to_pandas()``: one row per window."""

    def to_pandas(self) -> Any:
        pd = _pandas()
        columns = ["t_start_s", "t_end_s", "amplitude_mm", "rms_3d_mm", "frequency_hz"]
        return pd.DataFrame([{c: w[c] for c in columns} for w in self["windows"]], columns=columns)


class TremorAnalysis(Result):
    """The tremor analysis of a phone recording (analyse_tremor, Paper IV; `mova tremor`):
    spectral (TremorSpectra), rate_hz [Hz] analysed, resampled_hz [Hz] or None,
    voluntary_filter, cycles [{start_s, end_s, held_start_s, held_end_s [s], hand}],
    time_domain (False without a gyroscope), all (HandTremor of all cycles pooled, or None),
    hands {'right': HandTremor, 'left': …}, signals (per analysed cycle, held samples: t_s [s],
    p_t2d (N, 2) [m], amplitude_m [m], amplitude_rms_m [m], voluntary_velocity (N, 3) [m/s]),
    warnings [{code, message}], parts, postural (PosturalTremor or None), report.
    ``to_dict()`` is `mova tremor --json` without file, samples, notes, elapsed_s and the
    recording's plausibility warnings. ``to_pandas()``: one row per hand ('right', 'left',
    then 'all' pooled) with the severity in mm and the frequency in Hz."""

    _SEVERITY = [
        "cycles",
        "d_mean_mm",
        "d_mean_mm_ci",
        "d_std_mm",
        "d_std_mm_ci",
        "d_95_mm",
        "d_95_mm_ci",
        "state_radius_mm",
        "frequency_hz",
        "kinetic_rms_mm",
        "postural_rms_mm",
    ]

    def to_pandas(self) -> Any:
        pd = _pandas()
        rows = []
        summaries = list(self["hands"].items())
        if self["all"] is not None:
            summaries.append(("all", self["all"]))
        for hand, summary in summaries:
            row: Dict[str, Any] = {"hand": hand}
            for key in self._SEVERITY:
                value = summary[key]
                if key == "cycles":
                    row["cycles"] = len(value)
                elif key.endswith("_ci"):
                    row[key[:-3] + "_low"] = None if value is None else value[0]
                    row[key[:-3] + "_high"] = None if value is None else value[1]
                else:
                    row[key] = value
            rows.append(row)
        return pd.DataFrame(rows).set_index("hand") if rows else pd.DataFrame()


class JointCentreResult(Result):
    """The joint centre of two IMUs on two links (estimate_joint_centre, Paper II; `mova joint`):
    method, r1, r2 (3,) [m] from the joint centre to each sensor in its own frame,
    joint_in_sensor1, joint_in_sensor2 (3,) [m] (= -r_i), r_std (6,) [m] statistical std of
    [r1; r2], worst_std [m] along the worst-determined direction, cost, samples_used,
    excitation, excitation_sensor1, excitation_sensor2 [m/s² per m], condition,
    well_conditioned, converged, iterations, start_costs, other_minima. ``to_dict()`` is
    `mova joint --json` without file, threshold_rad_s, notes and warnings."""


class AccCalibration(Result):
    """An accelerometer calibration (calibrate_accelerometer, Paper I; `mova calibrate`): D (3, 3)
    and b (3,) [m/s²] of y = D a + b (5.4), their std D_std, b_std, gyro_bias (3,) [rad/s],
    Sigma_acc [m²/s⁴] and Sigma_gyr [rad²/s²] (3, 3), covariance (12, 12), status ('ok',
    'not-converged', 'ill-conditioned', 'inconsistent') and message, iterations, cost,
    converged, static_norm_rms_error [m/s²], still_poses, cost_history, initial_D, initial_b and
    the other keys of the calibration file. ``to_dict()`` is `mova calibrate --json` without
    file, gravity_m_s2, notes, elapsed_s and warnings (D, b as lists of rows)."""


class BalanceTorque(Result):
    """Balance torques by inverse dynamics (estimate_balance_torque, Paper III; `mova torque`):
    states (N, 4) [phi1, phi2 rad, their rates rad/s], torque (N, 2) [N m] at ankle and hip,
    input (N, 2) [N m], F (4, 4), G (4, 2) (the linearised plant (7.13) at Ts), sample_time_s
    [s], windows, model_residual_rms. ``to_dict()`` is the model keys of `mova torque --json`
    (sample_time_s, windows, model_residual_rms, F, G). ``to_pandas()``: one row per sample."""

    def to_pandas(self) -> Any:
        pd = _pandas()
        n = len(self["states"])
        t_s = [k * self["sample_time_s"] for k in range(n)]
        columns = {"phi1_rad": self["states"][:, 0], "phi2_rad": self["states"][:, 1],
                   "dphi1_rad_s": self["states"][:, 2], "dphi2_rad_s": self["states"][:, 3],
                   "torque1_Nm": self["torque"][:, 0], "torque2_Nm": self["torque"][:, 1]}
        table = pd.DataFrame(columns, index=t_s)
        table.index.name = "t_s"
        return table


class TorqueEstimate(Result):
    """Inverse dynamics (estimate_torque, (7.14)-(7.15)): input (N, m) û, torque (N, m) = û - d,
    windows (problems solved), model_residual_rms (state units). No JSON form of its own."""


class Simulation(Result):
    """A simulated recording (simulate, simulate_phone_task; `mova simulate`): t (N,) [s], acc
    [m/s²], gyr [rad/s], mag [µT] (N, 3) measured, true_q (N, 4) wxyz, true_* truth, position
    [m], velocity [m/s], *_bias (N, 3), *_gain (3, 3), g_up_n [m/s²], m_n [µT], *_noise_std,
    rate_hz [Hz], frame, extra_truth (and, for the phone task, cycles, hands, tremor_n, …).
    ``to_dict()`` is `mova simulate --json` without scenario, seed, rate_hz, samples,
    duration_s, frame and output. ``to_pandas()``: the measured samples indexed by t_s."""

    def to_pandas(self) -> Any:
        pd = _pandas()
        columns: Dict[str, Any] = {}
        for name, unit in (("acc", "m_s2"), ("gyr", "rad_s"), ("mag", "uT")):
            values = self[name]
            if values is not None and len(values):
                for i, axis in enumerate("xyz"):
                    columns[f"{name}_{axis}_{unit}"] = values[:, i]
        table = pd.DataFrame(columns, index=self["t"])
        table.index.name = "t_s"
        return table
