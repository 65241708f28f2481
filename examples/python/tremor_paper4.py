#!/usr/bin/env python3
"""Paper IV: tremor from a smartphone, on the bundled recording and on a simulated task.

1. The bundled recording (data/phone_rest_tremor_right_hand.csv: a phone accelerometer, rest
   tremor of a person with Parkinson's disease, no gyroscope) gets the spectral analysis of
   (8.1)-(8.2): tremor-band power and dominant frequency per axis, printed (the recording has
   no ground truth). Without a gyroscope the time-domain severity cannot be computed; mova
   says so in the warnings.
2. Paper IV's task is simulated (mova.simulate_phone_task: the phone lifted to the ear and back,
   3 cycles per hand, with a known tremor) and analysed with mova.analyse_tremor. The truth is
   the simulator's tremor amplitude projected on the plane the analysis measures in, over the
   held samples, in rings of the state radius r (8.19): its occupancy mean
   r · mean(floor(a / r) + 1) is what the Markov chain's d_mean estimates. The script exits 1 if
   d_mean is off by more than 15 % or the frequency by more than 0.3 Hz (bench/tremor_sim_eval.py
   holds the full comparison, chain against chain).

Run: python3 examples/python/tremor_paper4.py   (about 1 s)
"""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np

import mova

STATE_RADIUS_M = 0.5e-3
D_MEAN_REL_TOL = 0.15
FREQUENCY_TOL_HZ = 0.3


def sample_data_dir() -> Path:
    """Where the bundled recordings are: the installed package's, else the source tree's."""
    installed = getattr(mova, "sample_data_dir", None)
    if installed is not None:
        path = Path(installed())
        if path.is_dir():
            return path
    return Path(__file__).resolve().parents[2] / "data"


def bundled_recording() -> None:
    """Reported only: this recording has no ground truth (a clinical rating of 2 on MDS-UPDRS)."""
    path = sample_data_dir() / "phone_rest_tremor_right_hand.csv"
    result = mova.analyse_tremor(mova.read_recording(path), bootstrap=200)
    print(f"{path.name}: spectral analysis only (no gyroscope)")
    for axis, spectrum in result["spectral"].items():
        print(f"  {axis}: power {spectrum['power']:.2e} ({spectrum['unit']})², "
              f"dominant {spectrum['dominant_frequency_hz']:.2f} Hz")
    for warning in result["warnings"]:
        print(f"  warning [{warning['code']}]")


def simulated_task() -> bool:
    sim = mova.simulate_phone_task(seed=3)
    recording = SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])
    result = mova.analyse_tremor(recording, hands="right,left", bootstrap=200)
    ok = True
    for hand, code in (("right", 1), ("left", 2)):
        held = (sim["hand"] == code) & (sim["held"] > 0)
        amplitude = np.asarray(sim["projected_amplitude_m"], dtype=np.float64)[held]
        true_d_mean = STATE_RADIUS_M * float(np.mean(np.floor(amplitude / STATE_RADIUS_M) + 1))
        true_f = float(np.mean(sim["tremor_frequency_hz"][held]))
        est = result["hands"][hand]
        d_mean = 1e-3 * float(est["d_mean_mm"])
        low, high = est["d_mean_mm_ci"]
        rel = d_mean / true_d_mean - 1.0
        df = float(est["frequency_hz"]) - true_f
        ok = ok and abs(rel) < D_MEAN_REL_TOL and abs(df) < FREQUENCY_TOL_HZ
        print(f"simulated {hand} hand: d_mean {1e3 * d_mean:.2f} mm (95 % CI {low:.2f}-{high:.2f})"
              f", truth {1e3 * true_d_mean:.2f} mm ({100 * rel:+.0f} %); frequency "
              f"{est['frequency_hz']:.2f} Hz, truth {true_f:.2f} Hz")
    return ok


def main() -> int:
    bundled_recording()
    ok = simulated_task()
    print(f"verdict: {'ok' if ok else 'FAILED'} (simulated task: d_mean within "
          f"{100 * D_MEAN_REL_TOL:.0f} %, frequency within {FREQUENCY_TOL_HZ} Hz of the truth)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
