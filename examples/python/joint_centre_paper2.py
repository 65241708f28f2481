#!/usr/bin/env python3
"""Paper II: the joint centre between two IMUs on two links joined by a spherical joint.

The recording comes from the simulator's 'two-link' scenario: mova.simulate gives it as
``sim["recording"]``, both sensors in ``recording.imus``, and the truth in ``sim["extra_truth"]``
(true_r1_*_m, true_r2_*_m: the vectors from the joint centre to each sensor in its own frame).
mova.estimate_joint_centre (Paper II, IRLS) estimates r1 and r2; the script exits 1 if either is
more than 10 mm from the truth.

Run: python3 examples/python/joint_centre_paper2.py   (about 1 s)
"""

from __future__ import annotations

import sys
from typing import Mapping

import numpy as np
import numpy.typing as npt

import mova

TOLERANCE_M = 0.010


def truth(extra: Mapping[str, npt.NDArray[np.float64]], name: str) -> npt.NDArray[np.float64]:
    """The simulator's r1 or r2 [m] from the recording's truth columns (constant per row)."""
    return np.array([extra[f"true_{name}_{axis}_m"][0] for axis in "xyz"], dtype=np.float64)


def main() -> int:
    sim = mova.simulate("two-link", seed=1, duration_s=30.0)
    recording = sim["recording"]
    result = mova.estimate_joint_centre(recording)
    errors = []
    for name in ("r1", "r2"):
        estimate = np.asarray(result[name], dtype=np.float64)
        true = truth(sim["extra_truth"], name)
        errors.append(float(np.linalg.norm(estimate - true)))
        print(f"{name} estimated {np.round(1e3 * estimate, 1)} mm, "
              f"true {np.round(1e3 * true, 1)} mm")
    print(f"excitation {result['excitation']:.1f}, well conditioned: "
          f"{result['well_conditioned']}, converged: {result['converged']}")
    ok = bool(result["converged"]) and max(errors) < TOLERANCE_M
    print(f"verdict: {'ok' if ok else 'FAILED'} (errors {1e3 * errors[0]:.1f} mm and "
          f"{1e3 * errors[1]:.1f} mm < {1e3 * TOLERANCE_M:.0f} mm)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
