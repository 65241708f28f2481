#!/usr/bin/env python3
"""mova-batch's speed: simulated recordings of Paper IV's phone task through `tremor`, called
directly in a loop, by mova-batch serially (--workers 0), and on a local Dask cluster of 1 and 2
worker processes. Reports the speed-up of 2 workers over 1 and mova-batch's overhead per
recording against the direct loop (what the batch adds: hashing the input, writing the JSON
records, Dask's scheduling and transfers), and checks that every run gives the direct loop's
numbers exactly.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/batch_bench.py            # 200 × 10 min
    PYTHONPATH=build/release/python /usr/bin/python3 bench/batch_bench.py --recordings 20 --check

The recordings are written under --dir (a temporary folder by default, removed at the end);
an existing --dir with the recordings already there is reused. --check exits 1 when a gate
fails (see GATES); it needs two cores that are not busy with other work.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List

import mova
from mova import batch

# Gates of --check, for 10-minute recordings on 2 cores:
# - 2 workers against 1: the ideal is 2; the client and the scheduler share the cores with the
#   workers, so 1.5 leaves room for them while failing any serialisation (a lock, a worker that
#   does not get tasks, a GIL held), which gives ~1.0.
# - the overhead per recording of the batch on 1 worker against the direct loop: hashing the
#   10-minute CSV (11 MB at ~0.5 GB/s: ~20 ms), the JSON record, Dask's round trip (a few ms).
#   0.35 × the direct time per recording (~150 ms) + 10 ms fails a batch that reads a file twice
#   or re-parses its records.
MIN_SPEEDUP = 1.5
MAX_OVERHEAD_SHARE = 0.35
MAX_OVERHEAD_FIXED_S = 0.010


def make_recordings(folder: Path, count: int, minutes: float) -> List[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for index in range(count):
        path = folder / f"recording{index:04d}.csv"
        if not path.exists():
            simulation = mova.simulate_phone_task(seed=index + 1, noise_seed=index + 1,
                                                  duration_s=60.0 * minutes)
            mova.write_recording_csv(path, simulation["recording"])
        paths.append(path)
    return paths


def direct_loop(paths: List[Path]) -> Dict[str, Any]:
    """The library in a loop: what the batch's numbers must equal."""
    return {str(path): mova.analyse_tremor(mova.read_recording(path)).to_dict()["d_mean_mm"]
            for path in paths}


def batch_numbers(plan: batch.Plan) -> Dict[str, Any]:
    tables = batch.collect(plan)
    assert not tables.errors and not tables.missing, (tables.errors[:1], tables.missing[:1])
    return {str(Path(row["path"]).resolve()): row["d_mean_mm"] for row in tables.results
            if row["hand"] == "all"}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--recordings", type=int, default=200)
    parser.add_argument("--minutes", type=float, default=10.0, help="length of each recording")
    parser.add_argument("--dir", type=Path, help="where the recordings go (kept)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="run each measurement this many times and keep the fastest (on a "
                             "machine shared with other work)")
    parser.add_argument("--check", action="store_true", help="exit 1 if a gate fails")
    parser.add_argument("--json", type=Path, help="write the figures here")
    parser.add_argument("--make-only", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.make_only:  # in a process of its own, so that the timed one starts afresh
        make_recordings(args.make_only, args.recordings, args.minutes)
        return 0

    scratch = Path(tempfile.mkdtemp(prefix="mova-batch-bench-"))
    try:
        data = args.dir or scratch / "data"
        start = time.perf_counter()
        subprocess.run([sys.executable, __file__, "--make-only", str(data), "--recordings",
                        str(args.recordings), "--minutes", str(args.minutes)], check=True,
                       timeout=3600)
        paths = make_recordings(data, args.recordings, args.minutes)  # all there: their paths
        size_mb = sum(p.stat().st_size for p in paths) / 1e6
        print(f"{len(paths)} recordings of {args.minutes:g} min ({size_mb:.0f} MB of CSV) ready "
              f"in {time.perf_counter() - start:.1f} s; {os.cpu_count()} cores")
        pattern = str(data / "recording*.csv")

        direct_loop(paths[:2])  # the first calls fault in the library's pages

        def direct() -> float:
            start = time.perf_counter()
            if direct_loop(paths) != expected:
                failures.append("the direct loop changed its numbers")
            elapsed = time.perf_counter() - start
            print(f"direct loop (read_recording + analyse_tremor): {elapsed:.2f} s, "
                  f"{1e3 * elapsed / len(paths):.1f} ms per recording")
            return elapsed

        failures: List[str] = []
        expected = direct_loop(paths)
        # Timed before and after the batch runs, and the fastest kept: the first pass reads the
        # files into the page cache, and the machine's other work changes under a long run.
        direct_s = min(direct() for _ in range(args.repeat))

        figures: Dict[str, Any] = {"recordings": len(paths), "minutes": args.minutes,
                                   "megabytes": size_mb, "cores": os.cpu_count(),
                                   "direct_s": direct_s}

        def run(name: str, workers: int) -> float:
            return min(run_once(name, workers) for _ in range(args.repeat))

        def run_once(name: str, workers: int) -> float:
            out = scratch / f"out-{name}"
            plan = batch.make_plan(pattern, ["tremor"], [], out, resume=False)
            tasks = [item.task for item in plan.items]
            progress = batch.Progress(len(tasks), stream=open(os.devnull, "w"))
            if workers == 0:
                start = time.perf_counter()
                batch.run_serial(tasks, progress)
                elapsed = time.perf_counter() - start
                startup = 0.0
            else:
                start = time.perf_counter()
                cluster = batch.start_cluster(workers, None, "auto")
                startup = time.perf_counter() - start
                try:
                    start = time.perf_counter()
                    batch.run_on_cluster(cluster, tasks, progress)
                    elapsed = time.perf_counter() - start
                finally:
                    cluster.close()
            if batch_numbers(plan) != expected:
                failures.append(f"{name}: the batch's d_mean differs from the direct loop's")
            print(f"mova-batch {name}: {elapsed:.2f} s ({len(paths) / elapsed:.1f} rec/s"
                  + (f"; the cluster started in {startup:.1f} s before" if workers else "")
                  + ")")
            figures[f"{name}_s"] = elapsed
            figures[f"{name}_startup_s"] = startup
            shutil.rmtree(out, ignore_errors=True)
            return elapsed

        serial_s = run("serial", 0)
        one_s = run("1-worker", 1)
        two_s = run("2-workers", 2)
        direct_s = min(direct_s, direct())
        per_recording_s = direct_s / len(paths)
        figures["direct_s"] = direct_s
        speedup = one_s / two_s
        overhead_s = (one_s - direct_s) / len(paths)
        figures.update(speedup=speedup, overhead_per_recording_s=overhead_s,
                       serial_overhead_per_recording_s=(serial_s - direct_s) / len(paths))
        print(f"speed-up of 2 workers over 1: {speedup:.2f}; overhead per recording against "
              f"the direct loop ({1e3 * per_recording_s:.1f} ms): serial "
              f"{1e3 * (serial_s - direct_s) / len(paths):+.1f} ms, 1 worker "
              f"{1e3 * overhead_s:+.1f} ms")
        limit_s = MAX_OVERHEAD_SHARE * per_recording_s + MAX_OVERHEAD_FIXED_S
        if args.check:
            if speedup < MIN_SPEEDUP:
                failures.append(f"speed-up {speedup:.2f} < {MIN_SPEEDUP}")
            if overhead_s > limit_s:
                failures.append(f"overhead {1e3 * overhead_s:.1f} ms per recording > "
                                f"{1e3 * limit_s:.1f} ms ({MAX_OVERHEAD_SHARE} × the direct "
                                f"{1e3 * per_recording_s:.1f} ms + "
                                f"{1e3 * MAX_OVERHEAD_FIXED_S:.0f} ms)")
        if args.json:
            args.json.write_text(json.dumps(figures, indent=2) + "\n")
        for failure in failures:
            print(f"FAIL: {failure}", file=sys.stderr)
        if args.check and not failures:
            print(f"check passed: speed-up >= {MIN_SPEEDUP}, overhead <= "
                  f"{1e3 * limit_s:.1f} ms per recording, numbers identical")
        return 1 if failures else 0
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
