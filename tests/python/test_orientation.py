"""mova.estimate_orientation and mova.orientation_errors against SciPy and the simulator."""
import types

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mova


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
    r = mova.estimate_orientation(rec, params={"gyr_midpoint": "true", "rest_detection": "false"})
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
    with pytest.raises(mova.Error, match="unknown orientation option"):
        mova.estimate_orientation(rec, params={"no_such_option": "1"})
    with pytest.raises(mova.Error, match="magnetometer must be"):
        mova.estimate_orientation(rec, magnetometer="compass")
