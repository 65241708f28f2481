"""mova.estimate_orientation and mova.orientation_errors against SciPy, the simulator, the CLI."""
import json
import re
import subprocess
import types

import pickle

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mova
from oracle_support import mova_cli


def to_scipy(q_wxyz):
    q = np.asarray(q_wxyz)
    return Rotation.from_quat(q[..., [1, 2, 3, 0]])


def test_orientation_errors_match_broad_formulas_with_scipy():
    # BROAD's broad_utils: q_err = q_est * q_ref^-1 in the earth frame; heading 2 atan(|z/w|),
    # inclination 2 acos(sqrt(w^2 + z^2)), total 2 acos(|w|). Composed here with SciPy.
    rng = np.random.default_rng(4)
    ref = Rotation.random(500, random_state=5)
    err = Rotation.from_rotvec(rng.normal(scale=0.1, size=(500, 3)))
    est = err * ref
    q_ref = ref.as_quat()[:, [3, 0, 1, 2]]
    q_est = est.as_quat()[:, [3, 0, 1, 2]]
    e = (est * ref.inv()).as_quat()  # x y z w
    w, z = np.abs(e[:, 3]), np.abs(e[:, 2])
    total = np.degrees(2 * np.arccos(np.clip(w, 0, 1)))
    heading = np.degrees(2 * np.arctan(z / w))
    incl = np.degrees(2 * np.arccos(np.clip(np.sqrt(w**2 + z**2), 0, 1)))
    got = mova.orientation_errors(q_est, q_ref)
    assert got["samples"] == 500
    rms = lambda a: np.sqrt(np.mean(a**2))  # noqa: E731
    assert got["total_rmse_deg"] == pytest.approx(rms(total), rel=1e-9)
    assert got["heading_rmse_deg"] == pytest.approx(rms(heading), rel=1e-9)
    assert got["inclination_rmse_deg"] == pytest.approx(rms(incl), rel=1e-6)
    mask = [k % 2 == 0 for k in range(500)]
    assert mova.orientation_errors(q_est, q_ref, mask)["samples"] == 250


def test_ideal_rotations_recovered_within_a_thousandth_of_a_degree():
    s = mova.simulate("rotations", rate_hz=200.0, ideal_sensor=True)
    rec = types.SimpleNamespace(t_s=s["t"], acc=s["acc"], gyr=s["gyr"], mag=s["mag"])
    # The simulator's rate is instantaneous: integrate it with the mid-point rule.
    r = mova.estimate_orientation(rec, gyr_midpoint=True, rest_detection=False)
    assert r["q_ns"].shape == (len(s["t"]), 4)
    angle = (to_scipy(r["q_ns"]) * to_scipy(s["true_q"]).inv()).magnitude()
    assert np.degrees(angle).max() < 1e-3
    assert r["flags"]["acc_used"].mean() > 0.99
    assert r["init_rest_s"] is not None


def test_smoothed_and_six_d_run_and_bad_options_raise():
    s = mova.simulate("random-motion", seed=2)
    rec = types.SimpleNamespace(t_s=s["t"], acc=s["acc"], gyr=s["gyr"], mag=s["mag"])
    r6 = mova.estimate_orientation(rec, magnetometer="none", smooth=True)
    assert r6["smoothed"] and r6["magnetometer"] == "none"
    tilt = to_scipy(r6["q_ns"]).apply([0, 0, 1], inverse=True)  # up in the sensor frame
    true_tilt = to_scipy(s["true_q"]).apply([0, 0, 1], inverse=True)
    incl = np.degrees(np.arccos(np.clip(np.sum(tilt * true_tilt, axis=1), -1, 1)))
    assert np.sqrt(np.mean(incl**2)) < 2.0  # MEMS: 10 mg acc bias alone tilts by up to 0.8°
    assert mova.estimate_orientation(rec, thesis=True)["magnetometer"] == "vector"
    thesis = mova.OrientationOptions.thesis(magnetometer="none")
    assert mova.estimate_orientation(rec, thesis).magnetometer == "none"
    with pytest.raises(mova.Error, match="unknown option 'no_such_option' of OrientationOptions; "
                                         "valid: frame, magnetometer, initial_pose, "):
        mova.estimate_orientation(rec, no_such_option=1)
    with pytest.raises(mova.Error, match="unknown magnetometer use 'compass'"):
        mova.estimate_orientation(rec, magnetometer="compass")
    with pytest.raises(mova.Error, match="OrientationOptions.acc_gate_rel must be of type float"):
        mova.estimate_orientation(rec, acc_gate_rel="wide")
    with pytest.raises(mova.Error, match="thesis=True or options, not both"):
        mova.estimate_orientation(rec, thesis, thesis=True)


def test_options_keywords_repr_equality_and_pickle():
    o = mova.OrientationOptions(frame="ned", smooth=True, stationary={"window_s": 1.0})
    assert o.frame == "ned" and o.smooth and o.stationary.window_s == 1.0
    assert o == pickle.loads(pickle.dumps(o)) and o != mova.OrientationOptions()
    assert o.to_dict()["stationary"]["window_s"] == 1.0
    assert len(o.to_dict()) == 33  # every member of the C++ struct (orientation/options.hpp)
    assert repr(o).startswith("OrientationOptions(frame='ned', magnetometer='heading'")
    t = mova.OrientationOptions.thesis(acc_gate_rel=0.1)
    assert (t.magnetometer, t.estimate_bias, t.acc_lowpass_tau_s, t.acc_gate_rel) == (
        "vector", False, 0.0, 0.1)  # thesis 3.2: full vector, 3 states, raw accelerometer
    with pytest.raises(mova.Error, match="acc_gate_rel"):
        mova.OrientationOptions(acc_gate_rel=0.0).validate()


def test_to_pandas_has_one_row_per_sample():
    pandas = pytest.importorskip("pandas")
    s = mova.simulate("rotations", rate_hz=50.0)
    rec = types.SimpleNamespace(t_s=s["t"], acc=s["acc"], gyr=s["gyr"], mag=s["mag"])
    r = mova.estimate_orientation(rec)
    df = r.to_pandas()
    assert isinstance(df, pandas.DataFrame) and df.index.name == "t_s"
    assert len(df) == len(s["t"]) and np.array_equal(df.index.to_numpy(), r.t_s)
    assert np.array_equal(df[["qw", "qx", "qy", "qz"]].to_numpy(), r.q_ns)
    assert np.array_equal(df["gyr_bias_z_rad_s"].to_numpy(), r.gyr_bias[:, 2])
    assert np.array_equal(df["orientation_std_x_rad"].to_numpy(), r.orientation_std_rad[:, 0])
    assert df["acc_used"].dtype == bool and np.array_equal(df["at_rest"], r.flags["at_rest"])


# Keys `mova orient --json` adds that only a command line has (the input and output files, the
# recording's notes, the thesis flag it was given, the time it took).
CLI_ONLY_KEYS = {"file", "output", "notes", "thesis_filter", "elapsed_s"}


def python_wording(message):
    """The CLI names options by their flags (--acc-unit), Python by their keywords (acc_unit)."""
    return re.sub(r"--([a-z][a-z-]*)", lambda m: m.group(1).replace("-", "_"), message)


@pytest.mark.parametrize("cli_args, kwargs", [
    (["--smooth", "--param", "acc_gate_rel=0.08"], {"smooth": True, "acc_gate_rel": 0.08}),
    (["--thesis", "--frame", "ned"], {"thesis": True, "frame": "ned"}),
    (["--no-mag"], {"magnetometer": "none"}),
])
def test_to_dict_is_the_cli_json(tmp_path, cli_args, kwargs):
    cli = mova_cli()
    # Random motion from 6 s on: no initial rest, and a field the reference disagrees with, so
    # that the library warns (the warnings are compared too).
    s = mova.simulate("random-motion", seed=3)
    keep = s["t"] >= 6.0
    path = tmp_path / "motion.csv"
    mova.write_recording_csv(path, types.SimpleNamespace(
        t_s=s["t"][keep], acc=s["acc"][keep], gyr=s["gyr"][keep], mag=s["mag"][keep]))
    out = tmp_path / "summary.json"
    subprocess.run([str(cli), "orient", str(path), "-o", str(tmp_path / "q.csv"), "--json",
                    str(out)] + cli_args, check=True, capture_output=True)
    expected = json.loads(out.read_text())
    rec = mova.read_recording(path)
    if kwargs.get("magnetometer") == "none":  # --no-mag also leaves the magnetometer unread
        rec.mag = None
    got = mova.estimate_orientation(rec, **kwargs).to_dict()
    assert set(expected) - set(got) == CLI_ONLY_KEYS
    # The library's warnings are the CLI's of code "orientation"; the others (plausibility of the
    # recording) are the CLI's own, mova.check_plausibility in Python.
    library_warnings = [python_wording(w["message"]) for w in expected.pop("warnings")
                        if w["code"] == "orientation"]
    assert got.pop("warnings") == library_warnings
    for key in CLI_ONLY_KEYS:
        del expected[key]
    assert got == expected  # the same numbers, exactly: one summary_to_json for both
    if "smooth" in kwargs:
        assert len(library_warnings) == 2  # the test compares real warnings
