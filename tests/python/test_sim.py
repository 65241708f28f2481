"""mova.simulate: shapes, ground truth consistency, reproducibility."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mova


def test_scenarios_listed():
    names = dict(mova.scenario_names())
    for n in ("static", "rotations", "poses", "random-motion"):
        assert names[n]


def test_static_specific_force_is_g_up_in_sensor_frame():
    s = mova.simulate("static", seed=3, duration_s=30.0, frame="ned")
    n = len(s["t"])
    assert n == 3001 and s["acc"].shape == (n, 3) and s["true_q"].shape == (n, 4)
    q = s["true_q"][0]
    r = Rotation.from_quat([q[1], q[2], q[3], q[0]]).as_matrix()
    g_up = np.array([0.0, 0.0, -9.80665])  # NED: up is -z
    np.testing.assert_allclose(s["true_acc"][0], r.T @ g_up, atol=1e-12)
    # thesis (3.31): y = D f + b + e with the exported D and the per-sample b; what remains is
    # the white noise, whose mean over n samples is within 5σ/√n (0.0027 m/s² here).
    for name in ("acc", "gyr", "mag"):
        resid = s[name] - (s["true_" + name] @ s[name + "_gain"].T + s[name + "_bias"])
        bound = 5 * s[name + "_noise_std"] / np.sqrt(n)
        assert np.all(np.abs(resid.mean(axis=0)) < bound), name
    # the MEMS model's errors are present, so the check above is not trivially passed by D = I
    assert np.abs(s["acc_gain"] - np.eye(3)).max() > 1e-3
    assert np.abs(s["acc_bias"][0]).max() > 0.05
    assert s["mag_disturbed"].shape == (n,) and not s["mag_disturbed"].any()


def test_gyro_integration_matches_truth_with_scipy():
    # SciPy integrates the sensor-frame rate as right-multiplied increments (thesis convention).
    s = mova.simulate("rotations", ideal_sensor=True, rate_hz=1000.0)
    q = s["true_q"]
    r = Rotation.from_quat(q[0, [1, 2, 3, 0]])
    w = s["true_gyr"]
    dt = np.diff(s["t"])
    for k in range(1, len(dt) + 1):
        r = r * Rotation.from_rotvec(0.5 * (w[k - 1] + w[k]) * dt[k - 1])
    ref = Rotation.from_quat(q[-1, [1, 2, 3, 0]])
    assert (r.inv() * ref).magnitude() < 1e-5  # O(T²) trapezoid error at 1 kHz
    # the rotations scenario ends where it started
    assert (Rotation.from_quat(q[0, [1, 2, 3, 0]]).inv() * ref).magnitude() < 1e-12


def test_same_seed_same_arrays():
    a = mova.simulate("random-motion", seed=9, duration_s=10.0)
    b = mova.simulate("random-motion", seed=9, duration_s=10.0)
    c = mova.simulate("random-motion", seed=10, duration_s=10.0)
    assert np.array_equal(a["gyr"], b["gyr"]) and np.array_equal(a["true_q"], b["true_q"])
    assert not np.array_equal(a["gyr"], c["gyr"])


def test_unknown_scenario_lists_valid_names():
    with pytest.raises(Exception, match="random-motion"):
        mova.simulate("no-such-thing")
