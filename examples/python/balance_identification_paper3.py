#!/usr/bin/env python3
"""Paper III: joint torques of standing balance from two IMUs, and the controller identified.

Two balance experiments are simulated (mova.simulate_balance: an inverted double pendulum under
a multisine disturbance, IMUs on the legs and the trunk; seeds 1 and 2 differ in the phases).
For each, mova.estimate_balance_torque gives the states and the ankle and hip torques by
regularised inverse dynamics (7.13)-(7.15); the simulator knows the true torques. An ARX
model of the controller, torque(t) = Θ [states(t) … states(t−5), 1] (na 0, nb 6 as in the
thesis' Table 7.1 setting), is identified on the first run (mova.identify) and simulated on the
second (mova.simulate(model, …)); FIT (7.9) is reported against the estimated and the true
torques. The script exits 1 if a FIT falls below the thresholds below (margins under what
this simulation gives: ~86/95 % for the torques, ~81/88 % for the validation).

Run: python3 examples/python/balance_identification_paper3.py   (about 1 s)
"""

from __future__ import annotations

import sys
from typing import Tuple

import numpy as np
import numpy.typing as npt

import mova

FloatArray = npt.NDArray[np.float64]
TORQUE_FIT_MIN_PCT = (75.0, 85.0)  # ankle, hip
VALIDATION_FIT_MIN_PCT = (70.0, 80.0)


def fit_pct(measured: FloatArray, model: FloatArray) -> FloatArray:
    """FIT (7.9) per column: 100 (1 - |y - ŷ| / |y - mean y|)."""
    residual = np.linalg.norm(measured - model, axis=0)
    spread = np.linalg.norm(measured - measured.mean(axis=0), axis=0)
    return np.asarray(100.0 * (1.0 - residual / spread), dtype=np.float64)


def experiment(seed: int) -> Tuple[FloatArray, FloatArray, FloatArray]:
    """(states N×4, estimated torques N×2, true torques N×2) [rad, rad/s, Nm] of one run."""
    recording = mova.simulate_balance(seed=seed, duration_s=40.0)
    result = mova.estimate_balance_torque(recording)
    n = len(recording.t_s) - 1  # (7.14) has no successor for the last sample: left out
    true = np.column_stack([recording.extra["T1_Nm"], recording.extra["T2_Nm"]])
    states = np.asarray(result["states"], dtype=np.float64)
    torque = np.asarray(result["torque"], dtype=np.float64)
    return states[:n], torque[:n], true[:n]


def main() -> int:
    train_states, train_torque, train_true = experiment(seed=1)
    val_states, val_torque, val_true = experiment(seed=2)
    torque_fit = fit_pct(train_true, train_torque)
    print(f"torque from the IMUs vs truth: FIT ankle {torque_fit[0]:.1f} %, "
          f"hip {torque_fit[1]:.1f} %")

    model = mova.identify([(train_states, train_torque)], na=0, nb=6, basis="none")
    init = model.max_lag
    response = mova.simulate(model, val_states, val_torque, init)
    simulated = np.asarray(response.output, dtype=np.float64)[init:]
    val_fit = fit_pct(val_torque[init:], simulated)
    val_fit_true = fit_pct(val_true[init:], simulated)
    print(f"ARX controller ({model.theta.shape[1]} parameters per output) on the validation "
          f"run: FIT ankle {val_fit[0]:.1f} %, hip {val_fit[1]:.1f} % "
          f"(vs true torques {val_fit_true[0]:.1f} / {val_fit_true[1]:.1f} %)")

    ok = bool(
        np.all(torque_fit > TORQUE_FIT_MIN_PCT) and np.all(val_fit > VALIDATION_FIT_MIN_PCT)
    )
    print(f"verdict: {'ok' if ok else 'FAILED'} (torque FIT > {TORQUE_FIT_MIN_PCT} %, "
          f"validation FIT > {VALIDATION_FIT_MIN_PCT} %)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
