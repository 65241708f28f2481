#!/usr/bin/env python3
"""Peak memory of `mova info`, `mova stats` and `mova stats --allan` on long recordings.

Writes recordings of the given lengths with bench/long_recording.py into a temporary folder,
runs each command under /usr/bin/time -v and prints the peak resident set size per command and
length. The files are deleted afterwards (they are ~45 MB of CSV per hour at 100 Hz).

    python3 bench/long_memory_info.py --hours 1,4
    python3 bench/long_memory_info.py --hours 24 --check          # the issue's target
    python3 bench/long_memory_info.py --hours 0.25,1 --check      # short version for CI

--check fails (exit 1) when
  - info or stats exceeds 200 MB at 24 h or more, or, with shorter lengths, grows by more than
    2 MB per hour between the shortest and the longest (constant memory), or its growth
    extrapolated to 24 h exceeds 200 MB;
  - stats --allan (which keeps the samples) needs more than 40 MB per hour beyond its
    memory at the shortest length.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
COMMANDS = {
    "info": ["info"],
    "stats": ["stats"],
    "stats --allan": ["stats", "--allan"],
}
LIMIT_24H_MB = 200.0
GROWTH_MB_PER_H = 2.0  # constant memory: what reading blocks may add per hour, at most
ALLAN_MB_PER_H = 40.0


def default_mova() -> str:
    built = os.path.join(HERE, "..", "build", "dev", "apps", "mova", "mova")
    return built if os.path.exists(built) else (shutil.which("mova") or "mova")


def peak_rss_mb(command: list[str]) -> float:
    run = subprocess.run(["/usr/bin/time", "-v", *command], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"failed ({run.returncode}): {' '.join(command)}\n{run.stderr[-2000:]}")
    match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", run.stderr)
    if not match:
        sys.exit("no 'Maximum resident set size' in the output of /usr/bin/time -v")
    return int(match.group(1)) / 1024.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--hours", default="1,4",
                        help="comma-separated recording lengths in hours (default 1,4)")
    parser.add_argument("--rate", type=float, default=100.0, help="[Hz] sample rate (100)")
    parser.add_argument("--mova", default=default_mova(), help="the mova binary")
    parser.add_argument("--gz", action="store_true", help="write .csv.gz instead of .csv")
    parser.add_argument("--check", action="store_true", help="fail beyond the limits (above)")
    parser.add_argument("--dir", help="folder for the recordings (default: a temporary one, "
                        "deleted afterwards)")
    args = parser.parse_args()
    hours = sorted(float(h) for h in args.hours.split(","))
    if not os.path.exists("/usr/bin/time"):
        sys.exit("needs /usr/bin/time (Debian package 'time')")
    folder = args.dir or tempfile.mkdtemp(prefix="mova_long_memory_")
    peaks: dict[str, dict[float, float]] = {name: {} for name in COMMANDS}
    try:
        for h in hours:
            path = os.path.join(folder, f"long_{h:g}h.csv" + (".gz" if args.gz else ""))
            if not os.path.exists(path):
                subprocess.run([sys.executable, os.path.join(HERE, "long_recording.py"),
                                "--hours", str(h), "--rate", str(args.rate), "-o", path],
                               check=True, stdout=subprocess.DEVNULL)
            for name, words in COMMANDS.items():
                peaks[name][h] = peak_rss_mb([args.mova, *words, path])
                print(f"{name:14s} {h:6g} h: peak RSS {peaks[name][h]:8.1f} MB", flush=True)
    finally:
        if not args.dir:
            shutil.rmtree(folder, ignore_errors=True)

    failures = []
    lo, hi = hours[0], hours[-1]
    for name, by_hours in peaks.items():
        growth = (by_hours[hi] - by_hours[lo]) / (hi - lo) if hi > lo else 0.0
        print(f"{name:14s} growth {growth:7.2f} MB/h between {lo:g} h and {hi:g} h")
        if name == "stats --allan":
            if hi > lo and growth > ALLAN_MB_PER_H:
                failures.append(f"{name}: {growth:.1f} MB/h > {ALLAN_MB_PER_H:g} MB/h")
            continue
        if hi >= 24.0 and by_hours[hi] > LIMIT_24H_MB:
            failures.append(f"{name}: {by_hours[hi]:.1f} MB at {hi:g} h > {LIMIT_24H_MB:g} MB")
        if hi > lo and hi < 24.0:
            at_day = by_hours[hi] + growth * (24.0 - hi)
            if growth > GROWTH_MB_PER_H or at_day > LIMIT_24H_MB:
                failures.append(f"{name}: grows {growth:.1f} MB/h (> {GROWTH_MB_PER_H:g}), "
                                f"{at_day:.0f} MB extrapolated to 24 h")
    if args.check:
        for failure in failures:
            print("FAIL " + failure)
        print("check: " + ("failed" if failures else "passed"))
        return 1 if failures else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
