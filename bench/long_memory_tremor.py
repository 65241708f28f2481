#!/usr/bin/env python3
"""Peak memory of `mova tremor` on long recordings (bench/long_recording.py data: slow turns and
a 5 Hz shake, no rest, so the postural tremor of the held phone is computed), and of
`mova tremor --spectra-only` (the spectra read in blocks).

For each duration it writes (or reuses) the recording under --workdir, runs both commands under
`/usr/bin/time -v` and reports the peak RSS; the growth per hour is the slope between the
shortest and the longest duration. With --check it exits 1 unless the whole analysis grows by at
most 40 MB per hour of 100 Hz data and the spectra-only run by at most 2 MB per hour with a
peak of at most 200 MB (issue 20). The whole analysis (held phone) measured 38.7 MB per hour
(80 MB for 1 h, 196 MB for 4 h; docs/tremor.md, "Memory").

    python3 bench/long_memory_tremor.py --hours 1,4 --mova build/release/apps/mova/mova --check
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
WHOLE_MB_PER_HOUR = 40.0
SPECTRA_MB_PER_HOUR = 2.0
SPECTRA_PEAK_MB = 200.0


def peak_rss_mb(command: list[str]) -> float:
    """Runs command under /usr/bin/time -v; its peak resident set size [MB]."""
    run = subprocess.run(["/usr/bin/time", "-v", *command], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"error: {' '.join(command)} exited {run.returncode}:\n{run.stderr[-2000:]}")
    match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", run.stderr)
    if match is None:
        sys.exit("error: /usr/bin/time -v gave no 'Maximum resident set size'")
    return int(match.group(1)) / 1024.0


def recording(workdir: str, hours: float, rate: float) -> str:
    path = os.path.join(workdir, f"long_{hours:g}h_{rate:g}hz.csv")
    if not os.path.exists(path):
        subprocess.run([sys.executable, os.path.join(HERE, "long_recording.py"), "--hours",
                        f"{hours:g}", "--rate", f"{rate:g}", "-o", path], check=True,
                       stdout=subprocess.DEVNULL)
    return path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--hours", default="1,4", help="durations [h], comma-separated (≥ 2)")
    parser.add_argument("--rate", type=float, default=100.0, help="[Hz]")
    parser.add_argument("--mova", default=os.environ.get("MOVA_BIN", "mova"),
                        help="the mova binary (default: $MOVA_BIN or mova on the PATH)")
    parser.add_argument("--workdir", default=None,
                        help="where the recordings are written and kept (default: a temporary "
                             "folder, removed afterwards)")
    parser.add_argument("--check", action="store_true", help="exit 1 if a bound is exceeded")
    args = parser.parse_args()
    hours = sorted(float(h) for h in args.hours.split(","))
    if len(hours) < 2 or hours[0] == hours[-1]:
        parser.error("--hours needs at least two different durations, e.g. 1,4")
    with tempfile.TemporaryDirectory() as scratch:
        workdir = args.workdir or scratch
        os.makedirs(workdir, exist_ok=True)
        rows = []
        for h in hours:
            path = recording(workdir, h, args.rate)
            out = os.path.join(scratch, "out.json")
            whole = peak_rss_mb([args.mova, "tremor", path, "--json", out])
            spectra = peak_rss_mb([args.mova, "tremor", path, "--spectra-only", "--json", out])
            rows.append((h, whole, spectra))
            print(f"{h:6g} h: mova tremor {whole:8.1f} MB   --spectra-only {spectra:8.1f} MB",
                  flush=True)
    span = hours[-1] - hours[0]
    whole_slope = (rows[-1][1] - rows[0][1]) / span
    spectra_slope = (rows[-1][2] - rows[0][2]) / span
    spectra_peak = max(r[2] for r in rows)
    print(f"growth per hour of {args.rate:g} Hz data: mova tremor {whole_slope:.1f} MB/h "
          f"(bound {WHOLE_MB_PER_HOUR:g}), --spectra-only {spectra_slope:.1f} MB/h (bound "
          f"{SPECTRA_MB_PER_HOUR:g}, peak {spectra_peak:.1f} MB, bound {SPECTRA_PEAK_MB:g})")
    failed = []
    if whole_slope > WHOLE_MB_PER_HOUR:
        failed.append("mova tremor grows by more than 40 MB per hour")
    if spectra_slope > SPECTRA_MB_PER_HOUR or spectra_peak > SPECTRA_PEAK_MB:
        failed.append("mova tremor --spectra-only grows with the recording or exceeds 200 MB")
    if args.check and failed:
        print("FAILED: " + "; ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
