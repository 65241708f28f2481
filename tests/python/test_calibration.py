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
