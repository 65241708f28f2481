"""Conversions between mova's conventions and those of SciPy, other filters and phone APIs.

mova: SI units (m/s², rad/s, µT, s), quaternions [w x y z] that map sensor-frame vectors to the
navigation frame (``q_ns``), navigation frames 'enu', 'nwu' or 'ned' (docs/conventions.md).
Each helper below states the other side's convention and where it is documented; the table
in docs/python.md lists them together. SciPy is imported only by the two functions that
need it, so ``import mova`` works without it.
"""

from __future__ import annotations

import importlib
from typing import Any, Optional, Tuple

import numpy as np
import numpy.typing as npt

__all__ = [
    "STANDARD_GRAVITY_M_S2",
    "to_scipy_rotation",
    "from_scipy_rotation",
    "wxyz_from_xyzw",
    "xyzw_from_wxyz",
    "change_nav_frame",
    "from_imufusion_units",
    "to_imufusion_units",
    "from_android_rotation_vector",
    "from_coremotion_acceleration",
    "from_coremotion_quaternion",
]

FloatArray = npt.NDArray[np.float64]

#: 9.80665 m/s², the factor between g units and m/s² (mova's kStandardGravity).
STANDARD_GRAVITY_M_S2 = 9.80665

# Matrices R_new_old with v_new = R_new_old @ v_old between mova's navigation frames:
# ENU (x east, y north, z up), NWU (x north, y west, z up), NED (x north, y east, z down).
_FROM_ENU = {
    "enu": np.eye(3),
    "nwu": np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    "ned": np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]),
}


def _quaternions(q: npt.ArrayLike, name: str) -> FloatArray:
    """q as a float64 array of shape (4,) or (N, 4), finite, or a ValueError naming it."""
    array = np.asarray(q, dtype=np.float64)
    if array.ndim not in (1, 2) or array.shape[-1] != 4:
        raise ValueError(f"{name} must have shape (4,) or (N, 4); got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} holds a NaN or infinite value")
    return array


def _vectors(v: npt.ArrayLike, name: str) -> FloatArray:
    """v as a float64 array of shape (3,) or (N, 3), or a ValueError naming it."""
    array = np.asarray(v, dtype=np.float64)
    if array.ndim not in (1, 2) or array.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (3,) or (N, 3); got shape {array.shape}")
    return array


def wxyz_from_xyzw(q: npt.ArrayLike) -> FloatArray:
    """[x y z w] (SciPy, Eigen's coeffs(), CoreMotion's CMQuaternion) → mova's [w x y z]."""
    return _quaternions(q, "q")[..., [3, 0, 1, 2]]


def xyzw_from_wxyz(q: npt.ArrayLike) -> FloatArray:
    """mova's [w x y z] → [x y z w] (SciPy's order)."""
    return _quaternions(q, "q")[..., [1, 2, 3, 0]]


# SciPy's Rotation is typed Any: SciPy 1.10 ships no type information.
def to_scipy_rotation(q: npt.ArrayLike) -> Any:
    """A scipy.spatial.transform.Rotation of q [w x y z], shape (4,) or (N, 4).

    ``to_scipy_rotation(q_ns).apply(v_s)`` equals ``mova.rotation_matrix(q_ns) @ v_s``: SciPy's
    rotations act on vectors the way R(q) of (3.4) does. SciPy stores [x y z w]; the reordering
    is done here because SciPy 1.10 (Debian 12) has no ``scalar_first`` argument (SciPy 1.14).
    """
    # Imported by name at call time: SciPy stays optional, and type checkers need no SciPy.
    rotation_class = importlib.import_module("scipy.spatial.transform").Rotation
    return rotation_class.from_quat(xyzw_from_wxyz(q))


def from_scipy_rotation(rotation: Any) -> FloatArray:
    """mova's [w x y z] of a SciPy Rotation: shape (4,) for one rotation, (N, 4) for several."""
    return wxyz_from_xyzw(rotation.as_quat())


def change_nav_frame(q_ns: npt.ArrayLike, from_frame: str, to_frame: str) -> FloatArray:
    """q_ns of the same sensor orientation expressed in another navigation frame.

    from_frame, to_frame: 'enu', 'nwu' or 'ned'. The sensor frame is unchanged, so the result
    is q_{to,from} ⊙ q_ns, with q_{to,from} the fixed rotation between the two frames; e.g. an
    imufusion quaternion (NWU by default) is ``change_nav_frame(q, 'nwu', 'enu')`` in ENU.
    """
    frames = sorted(_FROM_ENU)
    for name, frame in (("from_frame", from_frame), ("to_frame", to_frame)):
        if frame not in _FROM_ENU:
            raise ValueError(f"{name} must be one of {', '.join(frames)}; got {frame!r}")
    q = _quaternions(q_ns, "q_ns")
    rotation_to_from = _FROM_ENU[to_frame] @ _FROM_ENU[from_frame].T
    p = _matrix_to_wxyz(rotation_to_from)
    w1, v1 = p[0], p[1:]
    w2, v2 = q[..., :1], q[..., 1:]
    # Hamilton product p ⊙ q, row by row.
    w = w1 * w2 - v2 @ v1[:, None]
    v = w1 * v2 + w2 * v1 + np.cross(v1, v2)
    return np.concatenate([w, v], axis=-1)


def _matrix_to_wxyz(matrix: FloatArray) -> FloatArray:
    """Unit quaternion [w x y z] of a proper rotation matrix (Shepperd's method)."""
    m = matrix
    trace = float(np.trace(m))
    candidates = [trace, m[0, 0], m[1, 1], m[2, 2]]
    k = int(np.argmax(candidates))
    if k == 0:
        s = 2.0 * np.sqrt(1.0 + trace)
        q = [s / 4, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif k == 1:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif k == 2:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4]
    result = np.array(q, dtype=np.float64)
    return result if result[0] >= 0 else -result


def from_imufusion_units(
    gyr_deg_s: npt.ArrayLike, acc_g: npt.ArrayLike
) -> Tuple[FloatArray, FloatArray]:
    """(gyr [rad/s], acc [m/s²]) from x-io Fusion / imufusion's units (degrees/s and g).

    Fusion's AHRS update takes the gyroscope in degrees per second and the accelerometer in g
    (its documentation); its quaternion is [w x y z], sensor relative to the earth, in NWU
    unless another convention is set: compare it with ``change_nav_frame(q, 'nwu', 'enu')``.
    """
    gyr = np.deg2rad(_vectors(gyr_deg_s, "gyr_deg_s"))
    acc = _vectors(acc_g, "acc_g") * STANDARD_GRAVITY_M_S2
    return gyr, acc


def to_imufusion_units(
    gyr_rad_s: npt.ArrayLike, acc_m_s2: npt.ArrayLike
) -> Tuple[FloatArray, FloatArray]:
    """(gyr [deg/s], acc [g]) for imufusion from mova's rad/s and m/s²."""
    gyr = np.rad2deg(_vectors(gyr_rad_s, "gyr_rad_s"))
    acc = _vectors(acc_m_s2, "acc_m_s2") / STANDARD_GRAVITY_M_S2
    return gyr, acc


def from_android_rotation_vector(rotation_vector: npt.ArrayLike) -> FloatArray:
    """q_ns [w x y z] (ENU, magnetic north) of Android's TYPE_ROTATION_VECTOR values.

    The values are x·sin(θ/2), y·sin(θ/2), z·sin(θ/2) and, on newer devices, cos(θ/2) as a
    fourth value (Android's SensorEvent documentation); without it w = sqrt(1 − |v|²), as
    SensorManager.getQuaternionFromVector computes. The world frame is x east, y magnetic
    north, z up, and the rotation maps device coordinates to world ones, so the result is
    mova's q_ns in 'enu'. Shape (3,), (4,), (N, 3) or (N, 4) in; (4,) or (N, 4) out.
    """
    values = np.asarray(rotation_vector, dtype=np.float64)
    if values.ndim not in (1, 2) or values.shape[-1] not in (3, 4):
        raise ValueError(
            "rotation_vector must have 3 or 4 values per sample (SensorEvent.values); "
            f"got shape {values.shape}"
        )
    xyz = values[..., :3]
    if values.shape[-1] == 4:
        w = values[..., 3:]
    else:
        w = np.sqrt(np.clip(1.0 - np.sum(xyz * xyz, axis=-1, keepdims=True), 0.0, None))
    q = np.concatenate([w, xyz], axis=-1)
    norm = np.linalg.norm(q, axis=-1, keepdims=True)
    if np.any(norm == 0) or not np.all(np.isfinite(q)):
        raise ValueError("rotation_vector holds a zero or non-finite rotation")
    return np.asarray(q / norm, dtype=np.float64)


def from_coremotion_acceleration(
    user_acceleration_g: npt.ArrayLike, gravity_g: Optional[npt.ArrayLike] = None
) -> FloatArray:
    """The specific force [m/s²] mova's accelerometer models expect, from iOS CoreMotion.

    CMDeviceMotion's userAcceleration and gravity are in g and sum to what the accelerometer
    reads with the opposite sign (gravity = (0, 0, −1) g at rest, screen up), so
    f = −(userAcceleration + gravity) · 9.80665 m/s², as mova's reader of iOS exports does
    (docs/file-formats.md). CMAccelerometerData's raw ``acceleration`` is the same sum: pass it
    alone as user_acceleration_g. The device frame (x right, y up, z out of the screen) is
    Android's; rotationRate is already rad/s and magneticField µT.
    """
    total = _vectors(user_acceleration_g, "user_acceleration_g")
    if gravity_g is not None:
        total = total + _vectors(gravity_g, "gravity_g")
    return np.asarray(-STANDARD_GRAVITY_M_S2 * total, dtype=np.float64)


def from_coremotion_quaternion(q_xyzw: npt.ArrayLike, to_frame: str = "enu") -> FloatArray:
    """q_ns [w x y z] in to_frame of a CMAttitude quaternion (CMQuaternion x, y, z, w).

    The attitude maps device coordinates to the reference frame. With
    CMAttitudeReferenceFrame.xMagneticNorthZVertical (x magnetic north, z vertical up) that
    frame is mova's NWU; it is turned into to_frame ('enu' by default). For the
    xArbitrary… frames the heading is arbitrary and only the inclination can be compared.
    """
    return change_nav_frame(wxyz_from_xyzw(q_xyzw), "nwu", to_frame)
