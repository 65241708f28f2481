"""Rotation functions against SciPy's Rotation (which stores quaternions scalar-last)."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mova


def to_scipy(q):
    return Rotation.from_quat([q[1], q[2], q[3], q[0]])


def from_scipy(r):
    x, y, z, w = r.as_quat()
    return np.array([w, x, y, z])


@pytest.fixture
def rotations():
    return Rotation.random(50, random_state=3)


def test_rotation_matrix_matches_scipy(rotations):
    for r in rotations:
        q = from_scipy(r)
        np.testing.assert_allclose(mova.rotation_matrix(q), r.as_matrix(), atol=1e-14)
        # the sign of q must not matter
        np.testing.assert_allclose(mova.rotation_matrix(-q), r.as_matrix(), atol=1e-14)


def test_quat_from_matrix_matches_scipy_up_to_sign(rotations):
    for r in rotations:
        q = mova.quat_from_matrix(r.as_matrix())
        ref = from_scipy(r)
        assert min(np.linalg.norm(q - ref), np.linalg.norm(q + ref)) < 1e-14
        assert q[0] >= 0


def test_product_is_scipy_composition(rotations):
    for a, b in zip(rotations[:25], rotations[25:]):
        q = mova.quat_mul(from_scipy(a), from_scipy(b))
        # SciPy: (a * b) applies b first, as p ⊙ q applies q first.
        np.testing.assert_allclose(mova.rotation_matrix(q), (a * b).as_matrix(), atol=1e-14)


def test_euler_is_scipy_intrinsic_xyz(rotations):
    # thesis (3.2): R = Rx Ry Rz, which SciPy calls the intrinsic sequence "XYZ".
    for r in rotations:
        e = mova.euler_from_quat(from_scipy(r))
        np.testing.assert_allclose(e, r.as_euler("XYZ"), atol=1e-12)
        np.testing.assert_allclose(
            mova.rotation_matrix(mova.quat_from_euler(e)), r.as_matrix(), atol=1e-14)


def test_rotvec_and_exp_match_scipy(rotations):
    for r in rotations:
        rv = r.as_rotvec()
        q = mova.quat_from_rotvec(rv)
        np.testing.assert_allclose(mova.rotation_matrix(q), r.as_matrix(), atol=1e-14)
        np.testing.assert_allclose(mova.rotvec_from_quat(q), rv, atol=1e-13)
        # exp_q has no hidden ½: exp_q(rv/2) is the same rotation
        np.testing.assert_allclose(mova.exp_q(rv / 2), q, atol=1e-15)
        np.testing.assert_allclose(mova.log_q(q), rv / 2, atol=1e-13)


def test_shortest_arc_and_angle():
    a = np.array([1.0, 2.0, -0.5])
    b = np.array([-0.3, 0.2, 1.0])
    q = mova.shortest_arc(a, b)
    np.testing.assert_allclose(
        mova.rotation_matrix(q) @ (a / np.linalg.norm(a)), b / np.linalg.norm(b), atol=1e-14)
    ref = np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b))  # analytic shortest angle
    assert abs(mova.angle_between(np.array([1.0, 0, 0, 0]), q) - ref) < 1e-12
    r1, r2 = Rotation.random(2, random_state=5)
    assert abs(mova.angle_between(from_scipy(r1), from_scipy(r2))
               - (r1.inv() * r2).magnitude()) < 1e-12
    np.testing.assert_allclose(mova.cross_matrix(a) @ b, np.cross(a, b), atol=1e-15)


def test_shortest_arc_near_antiparallel():
    # b at ε from -a: R a = b to rounding (it was 4.4e-6 off at ε = 1e-10); the angle is π - ε.
    a = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    u = np.cross(a, [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    for eps in (1e-7, 1e-10, 1e-14):
        b = -np.cos(eps) * a + np.sin(eps) * u
        b /= np.linalg.norm(b)
        q = mova.shortest_arc(a, b)
        assert np.linalg.norm(mova.rotation_matrix(q) @ a - b) < 1e-14
        assert abs(mova.angle_between(np.array([1.0, 0, 0, 0]), q) - (np.pi - eps)) < 1e-14


def test_euler_near_gimbal_lock_reconstructs_the_rotation():
    # SciPy's own matrix of the intrinsic "XYZ" angles is the reference rotation.
    for delta in (1e-6, 1e-9, 1e-12):
        for sign in (1.0, -1.0):
            r = Rotation.from_euler("XYZ", [0.4, sign * (np.pi / 2 - delta), -0.3])
            e = mova.euler_from_quat(from_scipy(r))
            np.testing.assert_allclose(
                mova.rotation_matrix(mova.quat_from_euler(e)), r.as_matrix(), atol=1e-14)
