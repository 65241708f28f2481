"""mova.calibrate_accelerometer (Paper I) against the simulator's truth, NumPy, and imu_tk's own
result files."""
import os
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import mova

DATA = Path(os.environ.get("MOVA_DATA_DIR", Path(__file__).resolve().parents[3] / "shared" / "data"))
IMU_TK = DATA / "calib" / "imu_tk_xsens"


def recording(s):
    return SimpleNamespace(t_s=s["t"], acc=s["acc"], gyr=s["gyr"])


def test_simulated_phone_recovers_the_simulators_errors():
    s = mova.simulate("poses", seed=2)
    r = mova.calibrate_accelerometer(recording(s))
    assert r["status"] == "ok" and r["converged"], r["message"]
    assert r["samples"] == "still" and r["start"] == "ellipsoid"
    # Truth: the simulator's D and b_a (MEMS model: gains within 1 %, bias ~10 mg). D is found in
    # the gyroscope's axes, which the model turns by ~0.3° (5e-3 rad): D itself agrees to that,
    # the rotation-invariant D Dᵀ much better.
    D = s["acc_gain"]
    np.testing.assert_allclose(r["D"], D, atol=6e-3)
    np.testing.assert_allclose(r["D"] @ r["D"].T, D @ D.T, atol=5e-4)
    np.testing.assert_allclose(r["b"], s["acc_bias"][0], atol=3e-3)
    np.testing.assert_allclose(r["gyro_bias"], s["gyr_bias"][0], atol=2e-3)
    assert r["static_norm_rms_error"] < 0.002
    assert r["covariance"].shape == (12, 12)
    costs = r["cost_history"]
    assert all(b <= a for a, b in zip(costs, costs[1:]))


def test_apply_calibration_is_the_inverse_model():
    rng = np.random.default_rng(1)
    D = np.eye(3) + 0.1 * rng.standard_normal((3, 3))
    b = rng.standard_normal(3)
    y = rng.standard_normal((50, 3)) * 9.8
    # (5.4): y_cal = D^-1 (y - b), here by numpy.linalg.solve.
    np.testing.assert_allclose(mova.apply_calibration(y, D, b), np.linalg.solve(D, (y - b).T).T,
                               rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError):
        mova.apply_calibration(y, np.zeros((3, 3)), b)


def test_thesis_start_and_finite_differences_reach_the_same_optimum():
    s = mova.simulate("rotations", seed=4)
    rec = recording(s)
    exact = mova.calibrate_accelerometer(rec, stationary=(0.0, 9.9))
    fd = mova.calibrate_accelerometer(rec, stationary=(0.0, 9.9), fd=True)
    thesis = mova.calibrate_accelerometer(rec, stationary=(0.0, 9.9), from_identity=True)
    assert exact["converged"] and fd["converged"] and thesis["converged"]
    assert exact["samples"] == "all"
    np.testing.assert_allclose(fd["D"], exact["D"], atol=1e-7)
    np.testing.assert_allclose(thesis["D"], exact["D"], atol=1e-6)
    np.testing.assert_allclose(thesis["b"], exact["b"], atol=1e-6)


def read_imu_tk_calib(path):
    """imu_tk's .calib: misalignment T (3x3), scale K (3x3), bias (3); a = T K (y - bias)."""
    v = np.array(path.read_text().split(), dtype=float)
    return v[:9].reshape(3, 3), v[9:18].reshape(3, 3), v[18:21]


@pytest.mark.skipif(not IMU_TK.is_dir(), reason="shared reference data not found (calib/imu_tk_xsens)")
def test_imu_tk_xsens_against_imu_tks_own_result():
    acc = np.loadtxt(IMU_TK / "xsens_acc_gyro.csv", delimiter=",", skiprows=1)
    gyr = np.loadtxt(IMU_TK / "xsens_gyro_radps_imutk_calibrated.csv", delimiter=",", skiprows=1)
    rec = SimpleNamespace(t_s=acc[:, 0], acc=acc[:, 1:4], acc_unit="counts", gyr=gyr[:, 1:4])
    r = mova.calibrate_accelerometer(rec, gravity_m_s2=9.81744)
    assert r["converged"], r["message"]
    T, K, bias = read_imu_tk_calib(IMU_TK / "imu_tk_result_acc.calib")
    D_ref = np.linalg.inv(T @ K)  # counts per m/s²
    np.testing.assert_allclose(r["b"], bias, atol=1.0)  # issue target: 5 counts
    np.testing.assert_allclose(np.linalg.norm(r["D"], axis=1), np.linalg.norm(D_ref, axis=1),
                               rtol=5e-4)  # issue target: 0.3 %
    np.testing.assert_allclose(r["D"] @ r["D"].T, D_ref @ D_ref.T, atol=1e-3 * D_ref[0, 0] ** 2)
    # imu_tk's calibrated norms at its own static intervals (0.0011 m/s² rms); ours at ours.
    assert r["static_norm_rms_error"] < 0.0015


def test_options_are_keywords_with_the_cpp_member_names():
    rec = recording(mova.simulate("poses", seed=2))
    # The keywords of before (fd, max_iterations) and the members they stand for agree.
    by_alias = mova.calibrate_accelerometer(rec, fd=True, max_iterations=5)
    options = mova.AccCalibrationOptions(solver={"derivatives": "finite-difference",
                                                 "max_iterations": 5})
    by_member = mova.calibrate_accelerometer(rec, options=options)
    assert by_alias.to_dict() == by_member.to_dict()
    assert type(by_member).__name__ == "AccCalibration" and by_member.iterations <= 5
    # initial_rest (and its old spelling stationary=(t0, t1)) is a pair or None
    o = mova.AccCalibrationOptions(initial_rest=(0.5, 4.0))
    assert o.initial_rest == (0.5, 4.0) and mova.AccCalibrationOptions().initial_rest is None
    a = mova.calibrate_accelerometer(rec, stationary=(0.5, 4.0))
    b = mova.calibrate_accelerometer(rec, options=o)
    np.testing.assert_array_equal(a.D, b.D)
    # the to_dict() view is the calibration file's JSON: D as rows
    np.testing.assert_array_equal(np.array(b.to_dict()["D"]), b.D)


@pytest.mark.parametrize("call, message", [
    (lambda rec: mova.calibrate_accelerometer(rec, nope=1),
     r"unknown option 'nope' of AccCalibrationOptions; valid: gravity_m_s2, .*; and stationary"),
    (lambda rec: mova.calibrate_accelerometer(rec, samples="some"), r"unknown sample selection"),
    (lambda rec: mova.calibrate_accelerometer(rec, initial_rest=(1,)), r"initial_rest must be"),
    (lambda rec: mova.calibrate_accelerometer(rec, fd="x"), r"fd must be True or False"),
    (lambda rec: mova.calibrate_accelerometer(rec, solver={"max_iterations": "many"}),
     r"GaussNewtonOptions.max_iterations must be"),
    (lambda rec: mova.calibrate_accelerometer(rec, gravity_m_s2=-9.8), r"gravity_m_s2"),
    (lambda rec: mova.apply_calibration(np.ones((10, 2)), np.eye(3), np.zeros(3)),
     r"acc must be an \(N, 3\) array .*got shape \(10, 2\)"),
])
def test_bad_input_is_a_mova_error_with_python_names(call, message):
    rec = recording(mova.simulate("static", seed=1, duration_s=10.0))
    with pytest.raises(mova.Error, match=message):
        call(rec)
