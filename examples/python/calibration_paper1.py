#!/usr/bin/env python3
"""Paper I: accelerometer calibration through the orientation EKF, on a simulated phone.

The simulator turns a MEMS phone through 12 static poses with smooth rotations between them
(scenario 'poses') and knows the accelerometer's gain matrix D and bias b (y = D f + b + e).
mova.calibrate_accelerometer estimates D and b by maximum likelihood (Paper I, (5.4)); this
script compares them with the truth and exits 1 if they are off by more than the tolerances
below (the same as tests/python/test_calibration.py).

Run: python3 examples/python/calibration_paper1.py   (about 1 s)
"""

from __future__ import annotations

import sys
from types import SimpleNamespace

import numpy as np

import mova

# Tolerances against the simulator's truth. D is estimated in the gyroscope's axes, which the
# sensor model turns by ~0.3° relative to the accelerometer's; D Dᵀ does not see that turn.
D_DDT_TOL = 5e-4
BIAS_TOL_M_S2 = 3e-3


def main() -> int:
    sim = mova.simulate("poses", seed=2)
    recording = SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"])
    result = mova.calibrate_accelerometer(recording)
    print(f"status {result['status']}, {result['iterations']} iterations, "
          f"static |f| RMS error {result['static_norm_rms_error']:.2e}")
    if result["status"] != "ok":
        print(f"verdict: FAILED (calibration status {result['status']}: {result['message']})")
        return 1
    d_true = np.asarray(sim["acc_gain"], dtype=np.float64)
    b_true = np.asarray(sim["acc_bias"][0], dtype=np.float64)
    d_est = np.asarray(result["D"], dtype=np.float64)
    b_est = np.asarray(result["b"], dtype=np.float64)
    ddt_error = float(np.max(np.abs(d_est @ d_est.T - d_true @ d_true.T)))
    bias_error = float(np.max(np.abs(b_est - b_true)))
    np.set_printoptions(precision=4, suppress=True)
    print(f"D estimated\n{d_est}\nD true\n{d_true}")
    print(f"b estimated {b_est} m/s², true {b_true} m/s²")
    ok = ddt_error < D_DDT_TOL and bias_error < BIAS_TOL_M_S2
    print(f"verdict: {'ok' if ok else 'FAILED'} (max |D Dᵀ error| {ddt_error:.1e} < {D_DDT_TOL}, "
          f"max |b error| {bias_error * 1e3:.2f} mm/s² < {BIAS_TOL_M_S2 * 1e3:.0f} mm/s²)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
