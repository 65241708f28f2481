#!/usr/bin/env python3
"""Write a long, physically consistent IMU recording as CSV (or .csv.gz), block by block.

For the long-recording benchmarks (docs/performance.md): a wearable that turns slowly about a
wandering axis, with gravity, the Earth's field, a gyroscope bias, white noise and a 5 Hz
tremor-like shake of the hand. The orientation is a smooth function of time (ZYX angles) and the
gyroscope gives its exact rate, so the accelerometer, gyroscope and magnetometer agree with one
another (the EKF sees a real motion).
Memory is one block, whatever the duration.

    python3 bench/long_recording.py --hours 24 --rate 100 -o build/long/day.csv
    python3 bench/long_recording.py --hours 1 -o build/long/hour.csv.gz
"""

from __future__ import annotations

import argparse
import gzip
import os
import sys

import numpy as np

GRAVITY = np.array([0.0, 0.0, 9.80665])  # specific force at rest in ENU, +|g| up [m/s²]
FIELD = np.array([0.0, 20.0, -44.0])  # Earth's field in ENU [µT], about Sweden's


def euler_zyx(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Roll, pitch, yaw [rad] of the sensor (ZYX: R = Rz(yaw) Ry(pitch) Rx(roll), sensor →
    navigation) and their time derivatives [rad/s]: slow wandering turns of a wearable."""
    periods = np.array([37.0, 53.0, 710.0])
    amplitudes = np.array([0.6, 0.4, 3.0])
    phase = 2 * np.pi * t[:, None] / periods
    return amplitudes * np.sin(phase), amplitudes * 2 * np.pi / periods * np.cos(phase)


def rotation_zyx(angles: np.ndarray) -> np.ndarray:
    roll, pitch, yaw = angles.T
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(
        yaw), np.sin(yaw)
    return np.stack([np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], -1),
                     np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], -1),
                     np.stack([-sp, cp * sr, cp * cr], -1)], axis=1)


def body_rate(angles: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """The angular rate in sensor coordinates that the ZYX angle rates give."""
    roll, pitch, _ = angles.T
    droll, dpitch, dyaw = rates.T
    return np.stack([droll - dyaw * np.sin(pitch),
                     dpitch * np.cos(roll) + dyaw * np.cos(pitch) * np.sin(roll),
                     -dpitch * np.sin(roll) + dyaw * np.cos(pitch) * np.cos(roll)], axis=-1)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--hours", type=float, default=24.0)
    parser.add_argument("--rate", type=float, default=100.0, help="[Hz]")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--block", type=int, default=100_000, help="samples per block")
    parser.add_argument("-o", "--output", required=True, help=".csv or .csv.gz")
    args = parser.parse_args()
    n = int(round(args.hours * 3600 * args.rate))
    dt = 1.0 / args.rate
    rng = np.random.default_rng(args.seed)
    bias = np.array([0.01, -0.02, 0.015])  # [rad/s]
    tmp = args.output + ".part"
    opener = gzip.open if args.output.endswith(".gz") else open
    with opener(tmp, "wt", newline="") as out:
        out.write("t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,"
                  "mag_x_uT,mag_y_uT,mag_z_uT\n")
        for start in range(0, n, args.block):
            k = np.arange(start, min(n, start + args.block))
            t = k * dt
            angles, rates = euler_zyx(t)
            r = rotation_zyx(angles)
            shake = 0.3 * np.sin(2 * np.pi * 5.0 * t)[:, None] * np.array([1.0, 0.5, 0.2])
            acc = np.einsum("nji,j->ni", r, GRAVITY) + shake + 0.02 * rng.standard_normal((len(k), 3))
            gyr = body_rate(angles, rates) + bias + 0.003 * rng.standard_normal((len(k), 3))
            mag = np.einsum("nji,j->ni", r, FIELD) + 0.3 * rng.standard_normal((len(k), 3))
            table = np.column_stack([t, acc, gyr, mag])
            np.savetxt(out, table, delimiter=",", fmt=["%.3f"] + ["%.6f"] * 9)
            if sys.stderr.isatty():
                sys.stderr.write(f"\r{min(n, start + args.block) / n:6.1%}")
    os.replace(tmp, args.output)
    if sys.stderr.isatty():
        sys.stderr.write("\n")
    print(f"wrote {args.output}: {n} samples at {args.rate:g} Hz ({args.hours:g} h)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
