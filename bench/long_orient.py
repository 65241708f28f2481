#!/usr/bin/env python3
"""Peak memory and time of `mova orient`, `mova orient --smooth` and `mova resample` on a long
recording (issue 20: memory that does not grow with the recording's length).

Writes a recording of --hours hours with bench/long_recording.py into a temporary folder, runs
each command under `/usr/bin/time -v` and reports the peak resident set size (RSS) and the wall
time, per command and per hour of data.

    python3 bench/long_orient.py --mova build/release/apps/mova/mova --hours 24 --check
    python3 bench/long_orient.py --mova build/dev/apps/mova/mova --short --check   # for CI

--check fails (exit 1) unless the limits hold: online orientation and resampling in at most
200 MB at 24 h (at other durations: at most 200 MB, and the growth per hour at most
200 MB / 24 h), smoothing in at most 40 MB per hour of data. --short runs 1 h and 3 h and
checks the growth per hour between them (what a day would need).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
LIMIT_ONLINE_MB = 200.0  # at 24 h of 100 Hz data
LIMIT_SMOOTH_MB_PER_HOUR = 40.0


def peak_rss_mb(command: list[str]) -> tuple[float, float]:
    """(peak RSS [MB], wall time [s]) of `command` under /usr/bin/time -v; raises on failure."""
    start = time.perf_counter()
    done = subprocess.run(["/usr/bin/time", "-v", *command], capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr[-2000:]}")
    match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)
    if match is None:
        raise RuntimeError("/usr/bin/time -v gave no 'Maximum resident set size'")
    return int(match.group(1)) / 1024.0, wall


def measure(mova: str, hours: float, rate: float, folder: Path, only: list[str] | None = None,
            given: Path | None = None) -> dict[str, dict[str, float]]:
    recording = given if given is not None else folder / f"rec_{hours:g}h.csv"
    if given is None:
        subprocess.run([sys.executable, str(HERE / "long_recording.py"), "--hours", str(hours),
                        "--rate", str(rate), "-o", str(recording)], check=True,
                       stdout=subprocess.DEVNULL)
    commands = {
        "orient": [mova, "orient", str(recording), "-o", str(folder / "q.csv")],
        "orient --smooth": [mova, "orient", str(recording), "--smooth", "-o",
                            str(folder / "qs.csv")],
        "resample": [mova, "resample", str(recording), "-o", str(folder / "r.csv")],
    }
    out: dict[str, dict[str, float]] = {}
    for name, command in commands.items():
        if only and name not in only:
            continue
        rss, wall = peak_rss_mb(command)
        out[name] = {"hours": hours, "peak_rss_mb": rss, "wall_s": wall,
                     "rss_mb_per_hour": rss / hours, "wall_s_per_hour": wall / hours}
        print(f"{hours:6g} h  {name:16s} peak RSS {rss:9.1f} MB ({rss / hours:7.1f} MB/h)  "
              f"wall {wall:8.1f} s ({wall / hours:6.1f} s/h)", flush=True)
    for name in ("q.csv", "qs.csv", "r.csv") + (() if given else (recording.name,)):
        (folder / name).unlink(missing_ok=True)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mova", default=os.environ.get("MOVA", "mova"), help="the mova binary")
    parser.add_argument("--hours", type=float, default=24.0, help="recording length [h]")
    parser.add_argument("--rate", type=float, default=100.0, help="sample rate [Hz]")
    parser.add_argument("--short", action="store_true",
                        help="1 h and 3 h instead of --hours: the growth per hour (for CI)")
    parser.add_argument("--check", action="store_true", help="exit 1 when a limit is exceeded")
    parser.add_argument("--json", type=Path, help="write the figures as JSON to this file")
    parser.add_argument("--tmp", type=Path, help="folder for the recording (default: system's)")
    parser.add_argument("--recording", type=Path,
                        help="use this recording of --hours hours instead of writing one")
    parser.add_argument("--only", action="append",
                        choices=["orient", "orient --smooth", "resample"],
                        help="run only this command (repeatable)")
    args = parser.parse_args()

    failures: list[str] = []
    report: dict[str, object] = {"rate_hz": args.rate}
    with tempfile.TemporaryDirectory(prefix="mova-long-orient-", dir=args.tmp) as tmp:
        folder = Path(tmp)
        if args.short:
            small = measure(args.mova, 1.0, args.rate, folder, args.only)
            large = measure(args.mova, 3.0, args.rate, folder, args.only)
            report["runs"] = {"1h": small, "3h": large}
            for name in small:
                growth = (large[name]["peak_rss_mb"] - small[name]["peak_rss_mb"]) / 2.0
                print(f"{name:16s} RSS growth {growth:8.2f} MB per hour of data")
                report.setdefault("growth_mb_per_hour", {})[name] = growth  # type: ignore
                limit = (LIMIT_SMOOTH_MB_PER_HOUR if name == "orient --smooth"
                         else LIMIT_ONLINE_MB / 24.0)
                if growth > limit:
                    failures.append(f"{name}: grows by {growth:.1f} MB/h (limit {limit:.1f})")
                if name != "orient --smooth" and large[name]["peak_rss_mb"] > LIMIT_ONLINE_MB:
                    failures.append(f"{name}: {large[name]['peak_rss_mb']:.0f} MB at 3 h")
        else:
            runs = measure(args.mova, args.hours, args.rate, folder, args.only, args.recording)
            report["runs"] = {f"{args.hours:g}h": runs}
            for name, figures in runs.items():
                if name == "orient --smooth":
                    if figures["rss_mb_per_hour"] > LIMIT_SMOOTH_MB_PER_HOUR:
                        failures.append(f"{name}: {figures['rss_mb_per_hour']:.1f} MB per hour")
                elif figures["peak_rss_mb"] > LIMIT_ONLINE_MB:
                    failures.append(f"{name}: {figures['peak_rss_mb']:.0f} MB at "
                                    f"{args.hours:g} h (limit {LIMIT_ONLINE_MB:.0f} MB)")
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    for failure in failures:
        print("FAIL:", failure)
    return 1 if args.check and failures else 0


if __name__ == "__main__":
    sys.exit(main())
