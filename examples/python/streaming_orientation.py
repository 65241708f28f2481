#!/usr/bin/env python3
"""Streaming orientation: mova.OrientationEkf sample by sample, in batches, with checkpoints.

A simulated recording (scenario 'random-motion': 5 s rest, then smooth random rotation and
translation; a MEMS sensor with gyroscope bias, accelerometer and magnetometer) is fed to the
streaming filter the way a live sensor would be:

1. the filter starts from the batch estimator's initial pose (mova.estimate_orientation's
   init_q_ns, init_gyr_bias and init_mag_reference: the rest at the start);
2. the first half goes through update() one sample at a time, as from a sensor callback;
3. the filter is pickled there (a checkpoint: options and state), and the second half goes
   once through update() and once, from the unpickled checkpoint, through update_batch(),
   which loops in C++ without the GIL. Both must give the same quaternions bit for bit;
4. the result is compared with the simulator's true orientation through SciPy
   (mova.to_scipy_rotation): the inclination error must stay under 2° (RMS).

Run: python3 examples/python/streaming_orientation.py   (a few seconds: the per-sample loop is
Python)
"""

from __future__ import annotations

import pickle
import sys
from types import SimpleNamespace

import numpy as np
import numpy.typing as npt

import mova

FloatArray = npt.NDArray[np.float64]
INCLINATION_RMS_MAX_DEG = 2.0


def inclination_errors_deg(q_est: FloatArray, q_true: FloatArray) -> FloatArray:
    """Angle [deg] between the estimated and the true sensor-frame 'up' direction per sample."""
    up_n = np.array([0.0, 0.0, 1.0])
    # R(q_ns)ᵀ up_n is the up direction in the sensor frame; SciPy's inv().apply does Rᵀ.
    up_est = mova.to_scipy_rotation(q_est).inv().apply(up_n)
    up_true = mova.to_scipy_rotation(q_true).inv().apply(up_n)
    cos = np.clip(np.sum(up_est * up_true, axis=1), -1.0, 1.0)
    return np.asarray(np.degrees(np.arccos(cos)), dtype=np.float64)


def main() -> int:
    sim = mova.simulate("random-motion", seed=1, duration_s=30.0)
    gyr = np.asarray(sim["gyr"], dtype=np.float64)
    acc = np.asarray(sim["acc"], dtype=np.float64)
    mag = np.asarray(sim["mag"], dtype=np.float64)
    dt = 1.0 / float(sim["rate_hz"])
    n = len(gyr)
    half = n // 2

    batch = mova.estimate_orientation(
        SimpleNamespace(t_s=sim["t"], acc=acc, gyr=gyr, mag=mag), frame="enu")
    ekf = mova.OrientationEkf(mova.OrientationOptions(frame="enu"))
    ekf.initialize(batch["init_q_ns"], batch["init_gyr_bias"],
                   mag_reference=batch["init_mag_reference"])

    q = np.empty((n, 4))
    for k in range(half):
        ekf.update(gyr[k], acc[k], 0.0 if k == 0 else dt, mag[k])
        q[k] = ekf.q_ns
    checkpoint = pickle.dumps(ekf)
    for k in range(half, n):
        ekf.update(gyr[k], acc[k], dt, mag[k])
        q[k] = ekf.q_ns

    resumed = pickle.loads(checkpoint)
    q_batch = resumed.update_batch(gyr[half:], acc[half:], dt, mag[half:])
    same = bool(np.array_equal(q_batch, q[half:]))
    print(f"{n} samples: update() per sample, pickled at sample {half} "
          f"({len(checkpoint)} bytes), update_batch() from the checkpoint "
          f"{'equals' if same else 'DIFFERS FROM'} the per-sample run")
    print(f"final gyroscope bias {np.round(ekf.gyr_bias, 4)} rad/s, "
          f"true {np.round(sim['gyr_bias'][-1], 4)} rad/s; last update used the "
          f"accelerometer: {ekf.last.acc_used}")

    errors = inclination_errors_deg(q, np.asarray(sim["true_q"], dtype=np.float64))
    rms = float(np.sqrt(np.mean(errors**2)))
    ok = same and rms < INCLINATION_RMS_MAX_DEG
    print(f"verdict: {'ok' if ok else 'FAILED'} (batch == per-sample: {same}; inclination "
          f"RMS error {rms:.2f}° < {INCLINATION_RMS_MAX_DEG}°)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
