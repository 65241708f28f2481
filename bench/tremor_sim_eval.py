#!/usr/bin/env python3
"""Recovery of the tremor severity on simulated recordings of Paper IV's task (issue targets).

For each seed and tremor level the phone-to-ear task is simulated (3 cycles per hand, MEMS phone
sensor with magnetometer), analysed by mova.analyse_tremor with the hand order right,left, and
compared with the truth: the thesis' chain (8.19)-(8.30) on the true tremor displacement
projected onto the plane perpendicular to the true voluntary velocity, over the held samples
(computed here with NumPy, independently of mova's Markov code). Targets: d_mean within 10 %,
d_std within 25 %, d_95 within one state radius, frequency within 0.3 Hz (of the truth's mean
instantaneous frequency), and the sessions ordered by true d_mean in the recovered d_mean.

Usage: PYTHONPATH=build/python python3 bench/tremor_sim_eval.py [--seeds 5] [--check]
"""
import argparse
import sys
import types

import numpy as np

import mova

RADIUS = 0.5e-3
LEVELS = {  # [mm] envelope range of both hands (the left hand a little worse, Table 8.3)
    "mild": ((0.8, 1.6), (1.0, 2.0)),
    "moderate": ((1.5, 4.0), (2.0, 5.0)),
    "severe": ((3.0, 8.0), (4.0, 8.0)),
}


def truth_chain(cycles, r=RADIUS):
    """(8.19)-(8.30): rings of width r, counts within cycles, pi from pi P = pi, sum pi = 1."""
    states = int(max(c.max() for c in cycles) // r) + 1
    counts = np.zeros((states, states))
    for a in cycles:
        s = np.minimum((a // r).astype(int), states - 1)
        np.add.at(counts, (s[:-1], s[1:]), 1)
    p = counts / np.maximum(counts.sum(1, keepdims=True), 1)
    a = p.T - np.eye(states)
    a[-1] = 1
    b = np.zeros(states)
    b[-1] = 1
    pi = np.linalg.solve(a, b)
    i = np.arange(1, states + 1)
    mean = (pi * i).sum()
    return r * mean, r * np.sqrt((pi * (i - mean) ** 2).sum()), r * (np.argmax(np.cumsum(pi) >= 0.95) + 1)


def evaluate(seed, level, voluntary, calibrated_acc=False):
    (r_lo, r_hi), (l_lo, l_hi) = LEVELS[level]
    sim = mova.simulate_phone_task(
        seed=seed, noise_seed=seed + 100, calibrated_acc=calibrated_acc,
        right={"amplitude_min_mm": r_lo, "amplitude_max_mm": r_hi},
        left={"amplitude_min_mm": l_lo, "amplitude_max_mm": l_hi})
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])
    result = mova.analyse_tremor(rec, hands="right,left", bootstrap=200,
                                 voluntary=voluntary)
    rows = []
    for hand, code in (("right", 1), ("left", 2)):
        held = (sim["hand"] == code) & (sim["held"] > 0)
        cycles = [sim["projected_amplitude_m"][held & (sim["cycle"] == c)]
                  for c in np.unique(sim["cycle"][held])]
        d_mean, d_std, d_95 = truth_chain(cycles)
        freq = sim["tremor_frequency_hz"][held].mean()
        est = result["hands"][hand]
        rows.append({
            "seed": seed, "level": level, "hand": hand,
            "true": (1e3 * d_mean, 1e3 * d_std, 1e3 * d_95, freq),
            "est": (est["d_mean_mm"], est["d_std_mm"], est["d_95_mm"], est["frequency_hz"]),
        })
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--voluntary", default="butterworth", choices=("savgol", "butterworth"),
                        help="voluntary-movement filter of the analysis")
    parser.add_argument("--calibrated-acc", action="store_true",
                        help="simulate an accelerometer without bias and gain errors (as after "
                             "Paper I's calibration)")
    parser.add_argument("--check", action="store_true",
                        help="exit 1 on a regression: mean |d_mean error| > 5 %%, any > 12 %%, "
                             "a d_95 off by more than one radius, a frequency off by more than "
                             "0.3 Hz, or a session misordered (the figures of the Butterworth "
                             "default at 5 seeds, with a margin)")
    args = parser.parse_args()
    rows = [row for seed in range(1, args.seeds + 1) for level in LEVELS
            for row in evaluate(seed, level, args.voluntary, args.calibrated_acc)]
    print(f"{'seed':>4} {'level':>9} {'hand':>5} | d_mean true/est (err %) | d_std true/est (err %)"
          f" | d_95 true/est | f true/est [Hz]")
    failures = 0
    errors = {"d_mean": [], "d_std": [], "d_95": [], "f": []}
    for r in rows:
        t, e = r["true"], r["est"]
        em, es = 100 * (e[0] / t[0] - 1), 100 * (e[1] / t[1] - 1)
        ok = abs(em) <= 10 and abs(es) <= 25 and abs(e[2] - t[2]) <= 1e3 * RADIUS + 1e-9 \
            and abs(e[3] - t[3]) <= 0.3
        failures += not ok
        for k, v in zip(errors, (em, es, e[2] - t[2], e[3] - t[3])):
            errors[k].append(v)
        print(f"{r['seed']:>4} {r['level']:>9} {r['hand']:>5} | {t[0]:5.2f} {e[0]:5.2f} ({em:+5.1f})"
              f"    | {t[1]:5.2f} {e[1]:5.2f} ({es:+5.1f})   | {t[2]:4.1f} {e[2]:4.1f}    |"
              f" {t[3]:4.2f} {e[3]:4.2f}{'' if ok else '   MISSED'}")
    # Session ordering: within each seed and hand, the levels sorted by true and by recovered d_mean.
    misordered = 0
    for seed in range(1, args.seeds + 1):
        for hand in ("right", "left"):
            sel = [r for r in rows if r["seed"] == seed and r["hand"] == hand]
            if [r["level"] for r in sorted(sel, key=lambda r: r["true"][0])] != \
                    [r["level"] for r in sorted(sel, key=lambda r: r["est"][0])]:
                misordered += 1
    print(f"\n{len(rows)} hand-sessions: {failures} miss a target; mean |error| d_mean "
          f"{np.mean(np.abs(errors['d_mean'])):.1f} % (max {np.max(np.abs(errors['d_mean'])):.1f}),"
          f" d_std {np.mean(np.abs(errors['d_std'])):.1f} % (max {np.max(np.abs(errors['d_std'])):.1f}),"
          f" d_95 max |error| {np.max(np.abs(errors['d_95'])):.2f} mm, frequency max |error| "
          f"{np.max(np.abs(errors['f'])):.2f} Hz; session order wrong in {misordered} of "
          f"{2 * args.seeds}")
    if args.check:
        d_mean = np.abs(errors["d_mean"])
        regressed = (d_mean.mean() > 5 or d_mean.max() > 12 or misordered
                     or np.max(np.abs(errors["d_95"])) > 1e3 * RADIUS + 1e-9
                     or np.max(np.abs(errors["f"])) > 0.3)
        if regressed:
            print("REGRESSION: the recovery is worse than the gate above")
            sys.exit(1)


if __name__ == "__main__":
    main()
