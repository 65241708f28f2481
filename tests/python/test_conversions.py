"""mova.conversions against hand-made values: SciPy's quaternion order, frames, phone APIs."""

import math

import numpy as np
import pytest

from mova import conversions as cv

import mova

# A 90° rotation about z, [w x y z]: cos 45°, 0, 0, sin 45° (hand computation). It turns the
# sensor's x axis onto the navigation frame's y axis.
C = math.sqrt(0.5)
Q_Z90 = np.array([C, 0.0, 0.0, C])


def test_quaternion_order_round_trip():
    q_xyzw = cv.xyzw_from_wxyz(Q_Z90)
    np.testing.assert_array_equal(q_xyzw, [0.0, 0.0, C, C])
    np.testing.assert_array_equal(cv.wxyz_from_xyzw(q_xyzw), Q_Z90)
    rows = np.array([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]])
    np.testing.assert_array_equal(cv.wxyz_from_xyzw(cv.xyzw_from_wxyz(rows)), rows)


def test_to_scipy_rotation_matches_mova_rotation_matrix():
    pytest.importorskip("scipy")
    r = cv.to_scipy_rotation(Q_Z90)
    # SciPy's own reading of the same rotation: z by +90° (its rotvec is [0, 0, pi/2]).
    np.testing.assert_allclose(r.as_rotvec(), [0.0, 0.0, math.pi / 2], atol=1e-15)
    np.testing.assert_allclose(r.apply([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=1e-15)
    rng = np.random.default_rng(3)
    q = rng.normal(size=(20, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    v = rng.normal(size=(20, 3))
    expected = np.array([mova.rotation_matrix(qk) @ vk for qk, vk in zip(q, v)])
    np.testing.assert_allclose(cv.to_scipy_rotation(q).apply(v), expected, atol=1e-13)


def test_from_scipy_rotation_round_trip_and_shapes():
    pytest.importorskip("scipy")
    from scipy.spatial.transform import Rotation

    one = cv.from_scipy_rotation(Rotation.from_euler("z", 90, degrees=True))
    assert one.shape == (4,)
    np.testing.assert_allclose(one, Q_Z90, atol=1e-15)
    rng = np.random.default_rng(4)
    q = rng.normal(size=(7, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    back = cv.from_scipy_rotation(cv.to_scipy_rotation(q))
    assert back.shape == (7, 4)
    # SciPy may return -q for the same rotation; compare up to that sign.
    np.testing.assert_allclose(np.abs(np.sum(back * q, axis=1)), 1.0, atol=1e-14)


def test_change_nav_frame_maps_axes_by_hand():
    # The identity in ENU (sensor x east, y north, z up) is, in NWU, the sensor's x axis
    # pointing west-wards (-y_nwu), y north (x_nwu), z up: R = [[0,1,0],[-1,0,0],[0,0,1]].
    q_nwu = cv.change_nav_frame([1.0, 0, 0, 0], "enu", "nwu")
    np.testing.assert_allclose(
        mova.rotation_matrix(q_nwu), [[0, 1, 0], [-1, 0, 0], [0, 0, 1]], atol=1e-15
    )
    # In NED: east = y_ned, north = x_ned, up = -z_ned.
    q_ned = cv.change_nav_frame([1.0, 0, 0, 0], "enu", "ned")
    np.testing.assert_allclose(
        mova.rotation_matrix(q_ned), [[0, 1, 0], [1, 0, 0], [0, 0, -1]], atol=1e-15
    )
    # Round trips for many rows, both ways.
    rng = np.random.default_rng(5)
    q = rng.normal(size=(10, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    for frame in ("nwu", "ned"):
        there = cv.change_nav_frame(q, "enu", frame)
        back = cv.change_nav_frame(there, frame, "enu")
        np.testing.assert_allclose(np.abs(np.sum(back * q, axis=1)), 1.0, atol=1e-14)
        # A sensor vector lands on the same physical direction: R_frame_enu R(q) v.
        v = np.array([0.3, -0.2, 0.9])
        m = cv._FROM_ENU[frame]
        for qk, tk in zip(q, there):
            np.testing.assert_allclose(
                mova.rotation_matrix(tk) @ v, m @ mova.rotation_matrix(qk) @ v, atol=1e-14
            )
    with pytest.raises(ValueError, match="to_frame must be one of enu, ned, nwu; got 'xyz'"):
        cv.change_nav_frame(Q_Z90, "enu", "xyz")


def test_imufusion_units():
    gyr, acc = cv.from_imufusion_units([180.0, 0.0, -90.0], [0.0, 0.0, 1.0])
    np.testing.assert_allclose(gyr, [math.pi, 0.0, -math.pi / 2], rtol=1e-15)
    np.testing.assert_allclose(acc, [0.0, 0.0, 9.80665], rtol=1e-15)
    gyr_deg, acc_g = cv.to_imufusion_units(gyr, acc)
    np.testing.assert_allclose(gyr_deg, [180.0, 0.0, -90.0], rtol=1e-15)
    np.testing.assert_allclose(acc_g, [0.0, 0.0, 1.0], rtol=1e-15)
    with pytest.raises(ValueError, match=r"gyr_deg_s must have shape \(3,\) or \(N, 3\)"):
        cv.from_imufusion_units([1.0, 2.0], [0.0, 0.0, 1.0])


def test_android_rotation_vector():
    # 90° about z: the vector part is (0, 0, sin 45°); w comes from |v| when absent.
    np.testing.assert_allclose(cv.from_android_rotation_vector([0, 0, C]), Q_Z90, atol=1e-15)
    np.testing.assert_allclose(
        cv.from_android_rotation_vector([[0, 0, C, C], [0, 0, 0, 1]]),
        [Q_Z90, [1, 0, 0, 0]],
        atol=1e-15,
    )
    with pytest.raises(ValueError, match="3 or 4 values per sample"):
        cv.from_android_rotation_vector([0.0, 1.0])


def test_coremotion_acceleration_sign():
    # At rest, screen up: userAcceleration 0, gravity (0, 0, -1) g → the specific force of
    # mova's models, +9.80665 m/s² along the sensor's z (thesis (3.6) at rest).
    f = cv.from_coremotion_acceleration([[0.0, 0.0, 0.0]], [[0.0, 0.0, -1.0]])
    np.testing.assert_allclose(f, [[0.0, 0.0, 9.80665]], rtol=1e-15)
    # A raw CMAccelerometerData sample (0.1, 0, -1) g goes in alone: every component changes
    # sign and is scaled by 9.80665 m/s².
    np.testing.assert_allclose(
        cv.from_coremotion_acceleration([0.1, 0.0, -1.0]), [-0.980665, 0.0, 9.80665], rtol=1e-15
    )


def test_coremotion_quaternion_nwu_to_enu():
    # CMQuaternion (x, y, z, w) of the identity attitude in xMagneticNorthZVertical: the device's
    # x axis points at magnetic north. In ENU north is y, so R(q_ns) e_x = e_y: 90° about z.
    q = cv.from_coremotion_quaternion([0.0, 0.0, 0.0, 1.0])
    np.testing.assert_allclose(q, Q_Z90, atol=1e-15)
    np.testing.assert_allclose(
        cv.from_coremotion_quaternion([0.0, 0.0, 0.0, 1.0], to_frame="nwu"), [1, 0, 0, 0]
    )


def test_exported_from_package():
    for name in cv.__all__:
        assert getattr(mova, name, None) is getattr(cv, name), (
            f"mova.{name} is missing: python/mova/__init__.py should do "
            "'from .conversions import *'"
        )
