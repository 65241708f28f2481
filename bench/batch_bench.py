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
an existing --dir with the recordings already there is reused. --check exits 1 when a batch's
numbers differ from the loop's or, on an otherwise idle machine, when a timing gate (below)
fails.
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List

# One BLAS/OpenMP thread in this process and the direct loop's, as in Dask's workers
# (distributed.nanny.pre-spawn-environ): NumPy's OpenBLAS threads made the loop up to twice as
# slow on a busy machine, which would count as a negative overhead of the batch. Set before
# NumPy is imported (by mova), which reads them then.
for _variable in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import mova  # noqa: E402
from mova import batch  # noqa: E402

# Gates of --check, for 10-minute recordings on 2 cores:
# - 2 workers against 1: the ideal is 2; the client and the scheduler share the cores with the
#   workers, so 1.5 leaves room for them while failing any serialisation (a lock, a worker that
#   does not get tasks, a GIL held), which gives ~1.0.
# - the overhead per recording of the batch on 1 worker against the direct loop: hashing the
#   10-minute CSV (11 MB at ~0.5 GB/s: ~20 ms), the JSON record, Dask's round trip (a few ms).
#   0.35 × the direct time per recording (~150 ms) + 10 ms fails a batch that reads a file twice
#   or re-parses its records.
# Both timings are checked only when the machine was otherwise idle (load average below half
# the cores) as the bench started: on cores busy with other work two workers do not get two
# cores, and the times of one run against another vary by a factor of two (measured here with
# a load average of 6 on 2 cores); the numbers are checked in any case.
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
    parser.add_argument("--direct-only", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.make_only:  # in a process of its own, so that the timed one starts afresh
        make_recordings(args.make_only, args.recordings, args.minutes)
        return 0
    if args.direct_only:
        # In a thread, as a Dask worker runs its tasks: the same loop ran up to twice as fast
        # in a thread as in the main thread here (glibc gives threads their own malloc arena),
        # which would count against the batch.
        with concurrent.futures.ThreadPoolExecutor(1) as thread:
            paths = make_recordings(args.direct_only, args.recordings, args.minutes)
            thread.submit(direct_loop, paths[:2]).result()  # faults in the library's pages
            start = time.perf_counter()
            numbers = thread.submit(direct_loop, paths).result()
            elapsed_s = time.perf_counter() - start
        print(json.dumps({"elapsed_s": elapsed_s, "d_mean_mm": numbers}))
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
        cores = os.cpu_count() or 1
        load = os.getloadavg()[0]
        print(f"{len(paths)} recordings of {args.minutes:g} min ({size_mb:.0f} MB of CSV) ready "
              f"in {time.perf_counter() - start:.1f} s; {cores} cores, load average {load:.1f}")
        pattern = str(data / "recording*.csv")

        failures: List[str] = []
        expected: Dict[str, Any] = {}

        def direct() -> float:
            """The loop in a fresh process of its own, as the batch's workers are, in a
            thread as theirs."""
            done = subprocess.run(
                [sys.executable, __file__, "--direct-only", str(data), "--recordings",
                 str(args.recordings), "--minutes", str(args.minutes)], check=True,
                capture_output=True, text=True, timeout=3600)
            measured = json.loads(done.stdout)
            if expected and measured["d_mean_mm"] != expected:
                failures.append("the direct loop changed its numbers")
            expected.update(measured["d_mean_mm"])
            elapsed = float(measured["elapsed_s"])
            print(f"direct loop (read_recording + analyse_tremor): {elapsed:.2f} s, "
                  f"{1e3 * elapsed / len(paths):.1f} ms per recording")
            return elapsed

        # Timed before and after the batch runs, and the fastest kept: the machine's other
        # work changes under a long run.
        direct_s = min(direct() for _ in range(args.repeat))

        figures: Dict[str, Any] = {"recordings": len(paths), "minutes": args.minutes,
                                   "megabytes": size_mb, "cores": cores, "load": load,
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
            busy = load >= 0.5 * cores
            if busy:
                print(f"timings not checked: the load average was {load:.1f} on {cores} cores "
                      "(other work on them)")
            if not busy and speedup < MIN_SPEEDUP:
                failures.append(f"speed-up {speedup:.2f} < {MIN_SPEEDUP}")
            if not busy and overhead_s > limit_s:
                failures.append(f"overhead {1e3 * overhead_s:.1f} ms per recording > "
                                f"{1e3 * limit_s:.1f} ms ({MAX_OVERHEAD_SHARE} × the direct "
                                f"{1e3 * per_recording_s:.1f} ms + "
                                f"{1e3 * MAX_OVERHEAD_FIXED_S:.0f} ms)")
        if args.json:
            args.json.write_text(json.dumps(figures, indent=2) + "\n")
        for failure in failures:
            print(f"FAIL: {failure}", flush=True)
        if args.check and not failures:
            print("check passed: numbers identical" + ("" if busy else
                  f", speed-up >= {MIN_SPEEDUP}, overhead <= {1e3 * limit_s:.1f} ms per "
                  "recording"))
        return 1 if failures else 0
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
