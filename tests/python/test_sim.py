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


def test_phone_task_truth_and_layout():
    s = mova.simulate_phone_task(seed=4, cycles_per_hand=2, ideal_sensor=True,
                                 left={"amplitude_min_mm": 2.0, "amplitude_max_mm": 3.0})
    n = len(s["t"])
    assert s["cycles"].shape == (4, 2) and s["hands"] == ["right", "right", "left", "left"]
    assert s["tremor_n"].shape == (n, 3) and s["projected_amplitude_m"].shape == (n,)
    held = s["held"] == 1
    # on the table: no tremor, no rotation, no frequency
    assert not s["tremor_n"][~held].any() and not s["true_gyr"][~held].any()
    assert not s["tremor_frequency_hz"][~held].any()
    # the projection onto the plane ⟂ voluntary velocity never exceeds the 3-D tremor
    assert np.all(s["projected_amplitude_m"] <= np.linalg.norm(s["tremor_n"], axis=1) + 1e-15)
    # left hand's envelope in [2, 3] mm where fully faded in (0.3 s inside each cycle)
    t = s["t"]
    inner = np.zeros(n, bool)
    for a, b in s["cycles"][2:]:
        inner |= (t >= a + 0.3) & (t <= b - 0.3)
    env = s["tremor_envelope_m"][inner]
    assert env.min() >= 2e-3 - 1e-15 and env.max() <= 3e-3 + 1e-15
    # the true position's second difference is the true acceleration R(q) f - g_up, at 1 kHz to
    # the central difference's relative error (ωT)²/12 on the tremor's ω²A:
    # (2π·6.5e-3)²/12 · (2π·6.5)² · 5 mm ≈ 1.2e-3 m/s² (a frame mix-up gives ~10 m/s²)
    f = mova.simulate_phone_task(seed=4, cycles_per_hand=1, hand_order=["left"], rate_hz=1000.0,
                                 ideal_sensor=True)
    q = f["true_q"]
    a_n = Rotation.from_quat(q[:, [1, 2, 3, 0]]).apply(f["true_acc"]) - f["g_up_n"]
    dt = 1.0 / f["rate_hz"]
    acc_fd = (f["position"][2:] - 2 * f["position"][1:-1] + f["position"][:-2]) / dt**2
    assert np.abs(acc_fd - a_n[1:-1]).max() < 5e-3
    # extra_truth carries the CSV columns
    assert np.array_equal(s["extra_truth"]["cycle"], s["cycle"])


def test_phone_task_seed_and_errors():
    a = mova.simulate_phone_task(seed=3, cycles_per_hand=1)
    b = mova.simulate_phone_task(seed=3, cycles_per_hand=1)
    assert np.array_equal(a["acc"], b["acc"]) and np.array_equal(a["tremor_n"], b["tremor_n"])
    with pytest.raises(Exception, match="frequency_hz"):
        mova.simulate_phone_task(right={"frequency_hz": 20.0})
    with pytest.raises(mova.Error, match="unknown option 'amp' of TremorProfile; valid: "
                       "amplitude_min_mm"):
        mova.simulate_phone_task(left={"amp": 1.0})
    with pytest.raises(mova.Error, match="unknown option 'cycles' of PhoneTaskOptions; .*; and "
                       "the sensor's: rate_hz"):
        mova.simulate_phone_task(cycles=2)
    with pytest.raises(mova.Error, match="hand_order entry 'unknown' is not a hand"):
        mova.simulate_phone_task(hand_order=["unknown"])
    # PhoneTaskOptions and its TremorProfile are classes with the C++ member names
    options = mova.PhoneTaskOptions(seed=3, cycles_per_hand=1,
                                    right=mova.TremorProfile(frequency_hz=7.0))
    c = mova.simulate_phone_task(options=options)
    d = mova.simulate_phone_task(seed=3, cycles_per_hand=1, right={"frequency_hz": 7.0})
    assert np.array_equal(c.acc, d.acc) and not np.array_equal(c.acc, a.acc)
    right = c.tremor_frequency_hz[(c.hand == 1) & (c.held > 0)]
    assert abs(right.mean() - 7.0) < 0.5  # the profile's f0 ± its drift
    assert "phone-to-ear" in dict(mova.scenario_names())


def test_scenario_options_are_keywords_and_the_result_is_typed():
    by_keywords = mova.simulate("static", seed=4, rate_hz=50.0, duration_s=5.0)
    options = mova.ScenarioOptions(seed=4, rate_hz=50.0, duration_s=5.0)
    by_options = mova.simulate("static", options=options)
    assert np.array_equal(by_keywords.acc, by_options["acc"])
    assert type(by_options).__name__ == "Simulation" and len(by_options.t) == 251
    # to_dict() is the sensor description of `mova simulate --json`
    j = by_options.to_dict()
    np.testing.assert_array_equal(np.array(j["sensor"]["acc"]["gain"]), by_options.acc_gain)
    np.testing.assert_array_equal(j["g_up_n"], by_options.g_up_n)
    pd = pytest.importorskip("pandas")
    table = by_options.to_pandas()
    assert isinstance(table, pd.DataFrame) and table.index.name == "t_s"
    np.testing.assert_array_equal(table["gyr_z_rad_s"].to_numpy(), by_options.gyr[:, 2])
    task = mova.simulate_phone_task(seed=3, cycles_per_hand=1)
    assert type(task).__name__ == "Simulation" and "noise_std" in task.to_dict()


@pytest.mark.parametrize("kwargs, message", [
    ({"seed": "x"}, r"ScenarioOptions.seed must be"),
    ({"rate": 100.0}, r"unknown option 'rate' of ScenarioOptions; valid: seed, rate_hz"),
    ({"rate_hz": -1.0}, r"rate_hz must be > 0"),
    ({"frame": "xyz"}, r"xyz"),
])
def test_bad_scenario_options_are_mova_errors(kwargs, message):
    with pytest.raises(mova.Error, match=message):
        mova.simulate("static", **kwargs)
