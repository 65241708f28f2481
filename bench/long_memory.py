#!/usr/bin/env python3
"""Peak memory of every streaming command on long recordings (docs/long-recordings.md).

Writes one recording per duration with bench/long_recording.py (100 Hz: acc, gyr, mag; slow
turns and a 5 Hz shake, no rest), runs each command on it under `/usr/bin/time -v` and prints
the peak resident set size (RSS) and the wall time. Each output is deleted as soon as its
command has run; the recordings are deleted at the end unless --keep.

    python3 bench/long_memory.py --mova build/release/apps/mova/mova --hours 24 --check
    python3 bench/long_memory.py --mova build/release/apps/mova/mova --hours 1,4

--check exits 1 unless, at the longest duration of 24 h or more, every constant-memory command
peaks at ≤ 200 MB (issue 20's target). With two or more durations the growth per hour is
printed too. `tremor` (time domain) and `stats --allan` are reported, not checked: they keep
what grows with the recording and miss issue 20's 40 MB per hour today (docs/long-recordings.md).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
CONSTANT_PEAK_MB = 200.0  # at 24 h or more

# name → (arguments after REC, output file or None, kind: "constant" or "report")
COMMANDS: dict[str, tuple[list[str], str | None, str]] = {
    "info": (["--json", "{out}"], "info.json", "constant"),
    "stats": (["--json", "{out}"], "stats.json", "constant"),
    "orient": (["-o", "{out}"], "q.csv", "constant"),
    "orient --smooth": (["--smooth", "-o", "{out}"], "q.csv", "constant"),
    "resample": (["--rate", "50", "-o", "{out}"], "r.csv", "constant"),
    "tremor --spectra-only": (["--spectra-only", "--json", "{out}"], "t.json", "constant"),
    # Grows ~60 MB per hour (24 h: 1.46 GB).
    "tremor": (["--json", "{out}"], "t.json", "report"),
    "stats --allan": (["--allan"], None, "report"),
}


def run(mova: str, name: str, recording: Path, folder: Path) -> tuple[float, float]:
    """Peak RSS [MB] and wall time [s] of one command on `recording`."""
    words, out_name, _ = COMMANDS[name]
    out = folder / out_name if out_name else None
    argv = [name.split()[0], str(recording)] + [w.format(out=out) for w in words]
    start = time.monotonic()
    done = subprocess.run(["/usr/bin/time", "-v", mova, *argv], capture_output=True, text=True,
                          timeout=3600)
    wall = time.monotonic() - start
    if out is not None:
        out.unlink(missing_ok=True)
    if done.returncode != 0:
        raise SystemExit(f"mova {' '.join(argv)} failed ({done.returncode}):\n"
                         f"{done.stderr[-2000:]}")
    match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)
    if match is None:
        raise SystemExit("/usr/bin/time -v gave no 'Maximum resident set size'")
    return int(match.group(1)) / 1024.0, wall


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mova", required=True, help="the mova binary")
    parser.add_argument("--hours", default="24", help="durations [h], comma-separated")
    parser.add_argument("--only", help="comma-separated command names (default: all)")
    parser.add_argument("--dir", help="folder for the recordings (default: a temporary one)")
    parser.add_argument("--keep", action="store_true", help="keep the recordings")
    parser.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    args = parser.parse_args()
    hours = sorted(float(h) for h in args.hours.split(","))
    names = args.only.split(",") if args.only else list(COMMANDS)
    unknown = [n for n in names if n not in COMMANDS]
    if unknown:
        parser.error(f"unknown command(s) {unknown}; known: {', '.join(COMMANDS)}")
    if not Path("/usr/bin/time").exists():
        raise SystemExit("/usr/bin/time is needed (Debian package time)")
    folder = Path(args.dir or tempfile.mkdtemp(prefix="mova_long_"))
    folder.mkdir(parents=True, exist_ok=True)
    peaks: dict[str, dict[float, float]] = {n: {} for n in names}
    try:
        for h in hours:
            recording = folder / f"long_{h:g}h.csv"
            if not recording.exists():
                print(f"writing {h:g} h at 100 Hz …", flush=True)
                subprocess.run([sys.executable, str(HERE / "long_recording.py"), "--hours",
                                f"{h:g}", "-o", str(recording)], check=True,
                               stdout=subprocess.DEVNULL, timeout=3600)
            for name in names:
                peak, wall = run(args.mova, name, recording, folder)
                peaks[name][h] = peak
                print(f"{h:6g} h  {name:22s} peak RSS {peak:8.1f} MB  wall {wall:7.1f} s",
                      flush=True)
            if not args.keep:
                recording.unlink()
    finally:
        if not args.dir and not args.keep:
            for leftover in folder.iterdir():
                leftover.unlink()
            folder.rmdir()

    failures = []
    longest = hours[-1]
    for name in names:
        kind = COMMANDS[name][2]
        if len(hours) > 1:
            growth = (peaks[name][longest] - peaks[name][hours[0]]) / (longest - hours[0])
            print(f"{name:22s} grows {growth:7.2f} MB per hour between {hours[0]:g} and "
                  f"{longest:g} h")
        if kind == "constant" and longest >= 24 and peaks[name][longest] > CONSTANT_PEAK_MB:
            failures.append(f"{name} peaks at {peaks[name][longest]:.1f} MB at {longest:g} h "
                            f"> {CONSTANT_PEAK_MB:g}")
    for failure in failures:
        print("FAIL:", failure)
    if args.check:
        print("all memory targets met" if not failures else "memory targets missed")
        return 1 if failures else 0
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
