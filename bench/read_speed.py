#!/usr/bin/env python3
"""Reading speed of a .csv.gz against zcat, in one run (issue: `mova info` on a .csv.gz within
1.3 × the time of `zcat FILE > /dev/null`), and the plain-CSV parse speed in MB/s of text.

The commands are run alternately, N rounds, and the best time of each is kept (the least
disturbed by other work on the machine). Timed: `zcat FILE > /dev/null`, `mova info FILE`, and
RecordingStream through bench/read_speed_driver.cpp (the block reader alone), on the .csv.gz
and on its text uncompressed. The plain-CSV speed is the driver over an hour at 100 Hz from
bench/long_recording.py (36 MB of text; the short BROAD text is dominated by the process's
start). The CPU time
(user + system, all threads) is printed beside the wall-clock time: on a machine shared with
other work the wall-clock ratio is mostly the scheduler's.

    python3 bench/read_speed.py --build build/release [--file F.csv.gz] [--rounds 5] [--check]
        [--cpu]

Without a file, the largest of MOVA_DATA_DIR/broad/*.csv.gz (BROAD); without one, a message
and exit 0. --check exits 1 when `mova info` takes more than --limit (1.3) × zcat or the
plain CSV parses slower than --min-mb-s (200); with --cpu the targets are judged on CPU time
(a machine shared with other work).
"""

from __future__ import annotations

import argparse
import glob
import os
import resource
import subprocess
import sys
import tempfile
import time


def run_timed(command: list[str]) -> tuple[float, float]:
    """Wall-clock and CPU (user + system, all threads) seconds of one run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default="build/release", help="the build folder")
    parser.add_argument("--file", help=".csv.gz to read (default: the largest BROAD file)")
    parser.add_argument("--rounds", type=int, default=5, help="rounds; the best is kept")
    parser.add_argument("--limit", type=float, default=1.3, help="mova info / zcat at most")
    parser.add_argument("--min-mb-s", type=float, default=200.0, help="plain CSV MB/s at least")
    parser.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    parser.add_argument("--cpu", action="store_true", help="judge the targets on CPU time")
    args = parser.parse_args()

    path = args.file
    if path is None:
        data = os.environ.get("MOVA_DATA_DIR", os.path.join(os.path.dirname(__file__), "..",
                                                            "..", "shared", "data"))
        files = sorted(glob.glob(os.path.join(data, "broad", "*.csv.gz")), key=os.path.getsize)
        if not files:
            print("read_speed: no BROAD recordings (MOVA_DATA_DIR/broad/*.csv.gz): skipped")
            return 0
        path = files[-1]
    mova = os.path.join(args.build, "apps", "mova", "mova")
    driver = os.path.join(args.build, "bench", "mova_read_speed_driver")
    for program in (mova, driver):
        if not os.access(program, os.X_OK):
            print(f"read_speed: {program} not built (configure with -DMOVA_BUILD_BENCH=ON)",
                  file=sys.stderr)
            return 2

    with tempfile.TemporaryDirectory() as tmp:
        plain = os.path.join(tmp, "plain.csv")
        with open(plain, "wb") as out:
            subprocess.run(["zcat", path], stdout=out, check=True)
        text_mb = os.path.getsize(plain) / 1e6
        hour = os.path.join(tmp, "hour.csv")
        subprocess.run([sys.executable, os.path.join(os.path.dirname(__file__),
                                                     "long_recording.py"),
                        "--hours", "1", "-o", hour], stdout=subprocess.DEVNULL, check=True)
        hour_mb = os.path.getsize(hour) / 1e6
        commands = {
            "zcat": ["zcat", path],
            "mova info": [mova, "info", path],
            "stream .csv.gz": [driver, path],
            "stream .csv": [driver, plain],
            "stream 1 h .csv": [driver, hour],
        }
        best = {name: float("inf") for name in commands}
        best_cpu = {name: float("inf") for name in commands}
        for _ in range(args.rounds):
            for name, command in commands.items():
                wall, cpu = run_timed(command)
                best[name] = min(best[name], wall)
                best_cpu[name] = min(best_cpu[name], cpu)

    print(f"{os.path.basename(path)}: {text_mb:.1f} MB of text, best of {args.rounds} rounds "
          f"(load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    for name, seconds in best.items():
        print(f"  {name:15s} {seconds * 1e3:8.1f} ms wall ({seconds / best['zcat']:.2f} × zcat), "
              f"{best_cpu[name] * 1e3:8.1f} ms CPU ({best_cpu[name] / best_cpu['zcat']:.2f} × zcat)")
    judged = best_cpu if args.cpu else best
    ratio = judged["mova info"] / judged["zcat"]
    stream_ratio = judged["stream .csv.gz"] / judged["zcat"]
    mb_s = hour_mb / judged["stream 1 h .csv"]
    clock = "CPU" if args.cpu else "wall-clock"
    print(f"{clock}: mova info / zcat = {ratio:.2f}, RecordingStream / zcat = {stream_ratio:.2f} "
          f"(target <= {args.limit}); plain CSV {mb_s:.0f} MB/s of text ({hour_mb:.0f} MB, "
          f"target >= {args.min_mb_s:.0f}, the process's start included)")
    if args.check and (ratio > args.limit or mb_s < args.min_mb_s):
        print("read_speed: a target is missed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
