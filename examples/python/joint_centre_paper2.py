#!/usr/bin/env python3
"""Paper II: the joint centre between two IMUs on two links joined by a spherical joint.

The recording comes from the simulator's 'two-link' scenario, written by the mova command-line
tool (``mova simulate two-link``: the Python simulate() returns the first IMU only) and read
back with mova.read_recording, which gives both sensors in ``recording.imus``. The file holds
the truth too (columns true_r1_*_m, true_r2_*_m: the vectors from the joint centre to each
sensor in its own frame). mova.estimate_joint_centre (Paper II, IRLS) estimates r1 and r2;
the script exits 1 if either is more than 10 mm from the truth.

The command-line tool is found with mova.cli_path() (installed package) or $MOVA_CLI.
Run: python3 examples/python/joint_centre_paper2.py   (about 1 s)
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Mapping, Optional

import numpy as np
import numpy.typing as npt

import mova

TOLERANCE_M = 0.010


def find_cli() -> Optional[str]:
    """The mova executable: the one the package ships, else $MOVA_CLI."""
    cli_path = getattr(mova, "cli_path", None)
    if cli_path is not None:
        try:
            return str(cli_path())
        except (FileNotFoundError, OSError):
            pass
    return os.environ.get("MOVA_CLI")


def truth(extra: Mapping[str, npt.NDArray[np.float64]], name: str) -> npt.NDArray[np.float64]:
    """The simulator's r1 or r2 [m] from the recording's truth columns (constant per row)."""
    return np.array([extra[f"true_{name}_{axis}_m"][0] for axis in "xyz"], dtype=np.float64)


def main() -> int:
    cli = find_cli()
    if cli is None:
        print("verdict: FAILED (the mova command-line tool was not found: install the package "
              "or set MOVA_CLI to build/release/apps/mova/mova)")
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "two_link.csv"
        subprocess.run([cli, "simulate", "two-link", "--seed", "1", "--duration", "30",
                        "--output", str(path)], check=True, stdout=subprocess.DEVNULL)
        recording = mova.read_recording(path)
    result = mova.estimate_joint_centre(recording)
    errors = []
    for name in ("r1", "r2"):
        estimate = np.asarray(result[name], dtype=np.float64)
        true = truth(recording.extra, name)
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
