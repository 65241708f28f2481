"""The app and dataset layouts of tests/io/data against independent oracles: SciPy's rotations
for CoreMotion's sign, NumPy for the unit conversions."""
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mova

FIXTURES = Path(__file__).resolve().parent.parent / "io" / "data"
G0 = 9.80665


def test_coremotion_specific_force_points_up_in_the_attitude_reference_frame():
    path = FIXTURES / "coremotion_device_motion.csv"
    rec = mova.read_recording(path)
    table = np.genfromtxt(path, delimiter=",", names=True)
    user = np.column_stack([table["user_acc_%s_g" % a] for a in "xyz"])
    gravity = np.column_stack([table["gravity_%s_g" % a] for a in "xyz"])
    np.testing.assert_allclose(rec.acc, -(user + gravity) * G0, rtol=0, atol=1e-12)
    # SciPy takes quaternions scalar last; CoreMotion's attitude maps device to reference frame.
    q = np.column_stack([rec.extra["attitude_" + c] for c in "xyzw"])
    up = Rotation.from_quat(q).apply(-gravity * G0)  # the gravity part of the specific force
    np.testing.assert_allclose(up, np.tile([0.0, 0.0, G0], (len(q), 1)), rtol=0, atol=1e-6)
    # Rows 1-5 are at rest: the whole specific force is vertical, +g0.
    np.testing.assert_allclose(Rotation.from_quat(q[1:6]).apply(rec.acc[1:6]),
                               np.tile([0.0, 0.0, G0], (5, 1)), rtol=0, atol=1e-9)


def test_phyphox_style_units_and_euroc_time_base():
    rec = mova.read_recording(FIXTURES / "phyphox_style_g_deg_s.csv")
    table = np.genfromtxt(FIXTURES / "phyphox_style_g_deg_s.csv", delimiter=",", skip_header=1)
    np.testing.assert_allclose(rec.acc, table[:, 1:4] * G0, rtol=1e-15)
    np.testing.assert_allclose(rec.gyr, np.deg2rad(table[:, 4:7]), rtol=1e-15)
    euroc = mova.read_recording(FIXTURES / "euroc")
    stamps = np.loadtxt(FIXTURES / "euroc/mav0/imu0/data.csv", delimiter=",", skiprows=1,
                        usecols=0, dtype=np.int64)
    np.testing.assert_allclose(euroc.t_s, (stamps - stamps[0]) / 1e9, rtol=0, atol=1e-15)


def test_gravity_removed_acceleration_only_when_accepted():
    path = FIXTURES / "phyphox_linear" / "Raw Data.csv"
    with pytest.raises(ValueError, match="gravity removed"):
        mova.read_recording(path)
    rec = mova.read_recording(path, accept_linear_acceleration=True)
    assert rec.acc is None
    np.testing.assert_allclose(rec.extra["linear_acc_z_m_s2"], -rec.t_s, atol=1e-9)
