#!/usr/bin/env python3
"""What the Python interface costs per sample of mova.OrientationEkf (issue 19's target:
update_batch within 10 % of the C++ loop).

Times, in µs per sample, on one BROAD trial ($MOVA_DATA_DIR/broad, read with mova.read_recording)
or, without the data, a simulated recording of random motion:
  (a) the C++ loop update_batch runs, timed in-process with steady_clock (mova._mova._ekf_loop_seconds);
  (b) OrientationEkf.update_batch (the same loop, plus argument checks and the output array);
  (c) OrientationEkf.update() in a Python loop over the rows of NumPy arrays;
  (d) OrientationEkf.update() with tuples.
Each is the best of --repeats runs. VQF's Python wrapper offers the same two forms, a per-sample
update and an updateBatch that loops in C++; this measures mova's, not VQF's.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_ekf_overhead.py [--check]

--check exits 1 when (b)/(a) > 1.10.
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np

import mova
from mova import _mova

TRIAL = "07_undisturbed_fast_rotation_B.csv.gz"


def load(trial):
    """gyr, acc, mag (N, 3) C-contiguous float64, dt (N,) and a description."""
    data_dir = pathlib.Path(os.environ.get("MOVA_DATA_DIR", pathlib.Path(__file__).resolve()
                                           .parents[1] / ".." / "shared" / "data"))
    path = data_dir / "broad" / trial
    if path.exists():
        rec = mova.read_recording(path)
        t, gyr, acc, mag = rec.t_s, rec.gyr, rec.acc, rec.mag
        what = f"BROAD {trial}"
    else:
        s = mova.simulate("random-motion", seed=1, rate_hz=286.0)
        t, gyr, acc, mag = s["t"], s["gyr"], s["acc"], s["mag"]
        what = f"simulated random-motion ({path} not found)"
    dt = np.diff(t, prepend=t[0])
    as_c = np.ascontiguousarray
    return as_c(gyr, dtype=float), as_c(acc, dtype=float), as_c(mag, dtype=float), dt, what


def best_seconds(run, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trial", default=TRIAL, help="file name under $MOVA_DATA_DIR/broad")
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--check", action="store_true", help="exit 1 if (b)/(a) > 1.10")
    args = parser.parse_args()
    gyr, acc, mag, dt, what = load(args.trial)
    n = len(dt)
    options = mova.OrientationOptions(magnetometer="vector")
    us = 1e6 / n

    # (a) and (b) alternate, so that a change in the machine's load affects both alike.
    cpp, batch = float("inf"), float("inf")
    for _ in range(args.repeats):
        cpp = min(cpp, _mova._ekf_loop_seconds(gyr, acc, dt, mag, repeats=1, options=options)[0])
        batch = min(batch, best_seconds(
            lambda: mova.OrientationEkf(options).update_batch(gyr, acc, dt, mag=mag), 1))

    def rows_loop():
        ekf = mova.OrientationEkf(options)
        for k in range(n):
            ekf.update(gyr[k], acc[k], dt[k], mag[k])

    gyr_t, acc_t, mag_t = (list(map(tuple, a.tolist())) for a in (gyr, acc, mag))
    dt_list = dt.tolist()

    def tuples_loop():
        ekf = mova.OrientationEkf(options)
        for k in range(n):
            ekf.update(gyr_t[k], acc_t[k], dt_list[k], mag_t[k])

    loop_repeats = max(1, min(3, args.repeats))
    rows = best_seconds(rows_loop, loop_repeats)
    tuples = best_seconds(tuples_loop, loop_repeats)

    print(f"{what}: {n} samples, magnetometer 'vector', best of {args.repeats} "
          f"({loop_repeats} for the Python loops)")
    print(f"(a) C++ loop (in-process steady_clock)  {cpp * us:8.3f} µs/sample")
    print(f"(b) update_batch                        {batch * us:8.3f} µs/sample")
    print(f"(c) update() over NumPy rows            {rows * us:8.3f} µs/sample")
    print(f"(d) update() with tuples                {tuples * us:8.3f} µs/sample")
    ratio = batch / cpp
    print(f"(b)/(a) = {ratio:.3f} (target <= 1.10); (c)/(a) = {rows / cpp:.1f}; "
          f"(d)/(a) = {tuples / cpp:.1f}")
    if args.check and ratio > 1.10:
        print("update_batch is more than 10 % slower than the C++ loop", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
