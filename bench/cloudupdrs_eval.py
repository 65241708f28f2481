#!/usr/bin/env python3
"""Spectral tremor analysis (thesis (8.1)-(8.3)) of every CloudUPDRS phone recording, against
the MDS-UPDRS item scores rated OFF medication (../shared/data/tremor/cloudupdrs, labels.csv).

Each file is read, resampled onto 100 Hz by linear interpolation (the stamps are irregular,
3-19 ms; mova says so in its warnings) and analysed by mova.analyse_tremor: accelerometer only,
so only the spectra. Printed per file: the 3-12 Hz tremor power of each axis and of the vector
(sum of the three), the dominant frequency of the axis with the most power, the item score.
Then, for the tremor items (3.15 postural, 3.16 kinetic, 3.17 rest), whether the total power
orders the recordings as the scores do: every pair with different scores, ordered the same way
by the power (Kendall's concordance over those pairs).

Usage: PYTHONPATH=build/python python3 bench/cloudupdrs_eval.py [--data-dir DIR] [--json OUT]
"""
import argparse
import csv
import itertools
import json
import pathlib
import sys

import mova

DEFAULT = pathlib.Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "tremor" / "cloudupdrs"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data-dir", type=pathlib.Path, default=DEFAULT)
    parser.add_argument("--json", type=pathlib.Path)
    args = parser.parse_args()
    labels = args.data_dir / "labels.csv"
    if not labels.exists():
        print(f"CloudUPDRS data not found ({args.data_dir}): skipped", file=sys.stderr)
        return 0
    rows = []
    with labels.open() as f:
        for label in csv.DictReader(f):
            rec = mova.read_recording(str(args.data_dir / label["file"]))
            result = mova.analyse_tremor(rec)
            spectral = result["spectral"]
            powers = {a: spectral[a]["power"] for a in ("acc_x", "acc_y", "acc_z")}
            top = max(powers, key=powers.get)
            rows.append({
                "file": label["file"], "task": label["task"], "side": label["side"],
                "item": label["updrs_item"], "score": int(label["updrs_score"]),
                "resampled_hz": result["resampled_hz"], "power_m2_s4": powers,
                "total_power_m2_s4": sum(powers.values()),
                "dominant_frequency_hz": spectral[top]["dominant_frequency_hz"],
                "dominant_axis": top,
            })
    print(f"{'task':30} {'side':10} score  power x/y/z [(m/s^2)^2]      total    f_dom [Hz]")
    for r in rows:
        p = r["power_m2_s4"]
        print(f"{r['task']:30} {r['side']:10} {r['score']:>5}  {p['acc_x']:.2e} {p['acc_y']:.2e} "
              f"{p['acc_z']:.2e}  {r['total_power_m2_s4']:.2e}  {r['dominant_frequency_hz']:5.2f} "
              f"({r['dominant_axis']}), resampled onto {r['resampled_hz']:.0f} Hz")
    tremor = [r for r in rows if "TREMOR" in r["task"]]
    pairs = [(a, b) for a, b in itertools.combinations(tremor, 2) if a["score"] != b["score"]]
    concordant = [(a, b) for a, b in pairs
                  if (a["score"] - b["score"]) * (a["total_power_m2_s4"] - b["total_power_m2_s4"]) > 0]
    print(f"\ntremor items: {len(concordant)} of {len(pairs)} pairs with different scores are "
          f"ordered the same way by the tremor power")
    same = [(a, b) for a, b in pairs if a["task"] == b["task"]]
    same_ok = [p for p in same if p in concordant]
    print(f"  within one task (the same movement, so comparable power): {len(same_ok)} of "
          f"{len(same)} pairs")
    for a, b in pairs:
        if (a, b) not in concordant:
            print(f"  discordant: {a['task']} {a['side']} (score {a['score']}, "
                  f"{a['total_power_m2_s4']:.2e}) vs {b['task']} {b['side']} (score {b['score']}, "
                  f"{b['total_power_m2_s4']:.2e})")
    if args.json:
        args.json.write_text(json.dumps({"files": rows, "pairs": len(pairs),
                                         "concordant_pairs": len(concordant),
                                         "same_task_pairs": len(same),
                                         "same_task_concordant": len(same_ok)}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
