"""Paper III from Python, against NumPy/SciPy computations written here from the thesis:
the linearised double pendulum (2.16)-(2.30) by finite differences of (2.19), its ZOH model
against scipy.signal.cont2discrete, the torque problem (7.14) against numpy.linalg.lstsq, and
the input nonlinearity (7.11)-(7.12)."""
import numpy as np
import pytest
import scipy.signal

import mova


def eom_acceleration(p, phi, dphi, torque, g=9.81):
    """(2.19) written from (2.16) with NumPy."""
    m1, l1, c1, i1 = (p["legs"][k] for k in ("mass_kg", "length_m", "com_m", "inertia_kg_m2"))
    m2, c2, i2 = (p["trunk"][k] for k in ("mass_kg", "com_m", "inertia_kg_m2"))
    delta = phi[0] - phi[1]
    M = np.array([[m1 * c1**2 + m2 * l1**2 + i1, m2 * l1 * c2 * np.cos(delta)],
                  [m2 * l1 * c2 * np.cos(delta), m2 * c2**2 + i2]])
    C = np.array([[0, m2 * l1 * c2 * dphi[1] * np.sin(delta)],
                  [-m2 * l1 * c2 * dphi[0] * np.sin(delta), 0]])
    G = np.array([-(m1 * c1 + m2 * l1) * g * np.sin(phi[0]), -m2 * g * c2 * np.sin(phi[1])])
    D = np.array([[1, -1], [0, 1]])
    return np.linalg.solve(M, D @ torque - C @ dphi - G)


def test_linearisation_and_zoh_against_numpy_and_scipy():
    p = mova.double_pendulum_model(75.0, 1.80, 0.01)
    h = 1e-6
    for j in range(6):
        z = np.zeros(6)
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        col = (eom_acceleration(p, zp[:2], zp[2:4], zp[4:]) -
               eom_acceleration(p, zm[:2], zm[2:4], zm[4:])) / (2 * h)
        ours = p["A"][2:, j] if j < 4 else p["B"][2:, j - 4]
        np.testing.assert_allclose(ours, col, rtol=1e-6, atol=1e-6)
    F, G, *_ = scipy.signal.cont2discrete((p["A"], p["B"], np.eye(4), np.zeros((4, 2))), 0.01)
    np.testing.assert_allclose(p["F"], F, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(p["G"], G, rtol=1e-12, atol=1e-16)


def test_torque_problem_equals_numpy_lstsq():
    p = mova.double_pendulum_model(75.0, 1.80, 0.01)
    F, G = p["F"], p["G"]
    rng = np.random.default_rng(7)
    n, lam = 120, 1e-4
    y = np.cumsum(rng.normal(0, 1e-3, (n, 4)), axis=0)
    d = rng.normal(0, 5, (n, 2))
    rows = []
    rhs = []
    for t in range(n - 1):  # (7.14): G u_t = y_{t+1} - F y_t and lambda (u_{t+1} - u_t) = 0
        block = np.zeros((4, 2 * n))
        block[:, 2 * t:2 * t + 2] = G
        rows.append(block)
        rhs.append(y[t + 1] - F @ y[t])
    for t in range(n - 1):
        block = np.zeros((2, 2 * n))
        block[:, 2 * t:2 * t + 2] = -lam * np.eye(2)
        block[:, 2 * t + 2:2 * t + 4] = lam * np.eye(2)
        rows.append(block)
        rhs.append(np.zeros(2))
    u_ref = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0].reshape(n, 2)
    ours = mova.estimate_torque(F, G, y, d, smoothing=lam)
    np.testing.assert_allclose(ours["input"], u_ref, rtol=0, atol=1e-8 * np.abs(u_ref).max())
    np.testing.assert_allclose(ours["torque"], ours["input"] - d, atol=1e-12)


def test_sigmoid_against_the_thesis_formula():
    phi = np.linspace(-0.6, 0.6, 101)
    K, b, phi0 = 1.2, 5.0, np.deg2rad(10)
    prime = np.abs(phi) / phi0 * (b - np.log(K - 1))
    expected = np.exp(prime - b) / (np.exp(prime - b) + 1) * K * phi
    np.testing.assert_allclose(mova.sigmoid_nonlinearity(phi), expected, rtol=1e-13, atol=1e-16)


def test_balance_simulation_and_torque_from_python():
    rec = mova.simulate_balance(seed=4, duration_s=40.0)
    assert len(rec.imus) == 2 and rec.t_s.shape == (4001,)
    r = mova.estimate_balance_torque(rec)
    truth = np.column_stack([rec.extra["T1_Nm"], rec.extra["T2_Nm"]])[:-1]
    est = r["torque"][:-1]
    fit = 100 * (1 - np.linalg.norm(truth - est, axis=0) /
                 np.linalg.norm(truth - truth.mean(axis=0), axis=0))
    assert fit[0] > 80 and fit[1] > 90, fit
    servo = mova.simulate_servo(seed=2, nonlinear=True)
    u = servo.extra["u_V"]
    assert np.all((u == 0) | ((np.abs(u) >= 0.02 - 1e-12) & (np.abs(u) <= 0.8 + 1e-12)))


def test_options_are_keywords_and_the_result_is_typed():
    rec = mova.simulate_balance(seed=4, duration_s=20.0)
    # The keywords of before (smoothing, window, overlap, acc_variance) name the members.
    by_alias = mova.estimate_balance_torque(rec, smoothing=3e-4, window=500, overlap=40,
                                            acc_variance=2.0)
    options = mova.BalanceTorqueOptions(
        solver={"smoothing": 3e-4, "window_samples": 500, "overlap_samples": 40},
        acc_noise_variance_m2_s4=2.0)
    by_member = mova.estimate_balance_torque(rec, options=options)
    np.testing.assert_array_equal(by_alias.torque, by_member.torque)
    assert type(by_member).__name__ == "BalanceTorque"
    # 2001 samples in windows of 500 overlapping by 40 start at 0, 460, 920, 1380; the last takes
    # the remaining 621 (<= 1.5 windows, src/sysid/inverse_dynamics.cpp): 4 problems
    assert by_member.windows == 4 and by_member.to_dict()["windows"] == 4
    np.testing.assert_array_equal(np.array(by_member.to_dict()["F"]), by_member.F)
    pd = pytest.importorskip("pandas")
    table = by_member.to_pandas()
    np.testing.assert_array_equal(table["torque2_Nm"].to_numpy(), by_member.torque[:, 1])
    assert table.index[1] == pytest.approx(by_member.sample_time_s)
    # BalanceOptions: members and the keywords of before
    a = mova.simulate_balance(seed=3, duration_s=5.0, nonlinear_plant=True)
    b = mova.simulate_balance(options=mova.BalanceOptions(seed=3, duration_s=5.0,
                                                          linear_plant=False))
    np.testing.assert_array_equal(a.imus[1].acc, b.imus[1].acc)
    c = mova.simulate_balance(seed=3, duration_s=5.0)
    assert not np.array_equal(a.imus[1].acc, c.imus[1].acc)  # the plant did change
    # ServoOptions and TorqueEstimationOptions take their members as keywords
    servo = mova.simulate_servo(samples=400, seed=2)
    assert servo.t_s.shape == (400,)
    same = mova.simulate_servo(options=mova.ServoOptions(samples=400, seed=2))
    np.testing.assert_array_equal(servo.extra["phi_rad"], same.extra["phi_rad"])


@pytest.mark.parametrize("call, message", [
    (lambda rec: mova.estimate_balance_torque(rec, nope=1),
     r"unknown option 'nope' of BalanceTorqueOptions; valid: solver, .*; and smoothing"),
    (lambda rec: mova.estimate_balance_torque(rec, smoothing=-1.0), r"smoothing"),
    (lambda rec: mova.estimate_balance_torque(rec, mass_kg="heavy"), r"mass_kg must be a number"),
    (lambda rec: mova.simulate_servo(samples="x"), r"ServoOptions.samples must be"),
    (lambda rec: mova.simulate_balance(amplitude=3.0),
     r"unknown option 'amplitude' of BalanceOptions; .*; and nonlinear, amplitude_Nm"),
    (lambda rec: mova.simulate_balance(duration_s=-1.0), r"duration_s"),
    (lambda rec: mova.simulate_servo(step_s=0.003), r"step_s"),
    (lambda rec: mova.estimate_torque(np.eye(2), np.eye(2), np.zeros((5, 2)), np.zeros((5, 2)),
                                      lam=1.0), r"unknown option 'lam' of TorqueEstimationOptions"),
])
def test_bad_input_is_a_mova_error_with_python_names(call, message):
    rec = mova.simulate_balance(seed=1, duration_s=5.0)
    with pytest.raises(mova.Error, match=message):
        call(rec)
