#!/usr/bin/python3
"""Evaluate `mova orient` on the BROAD orientation-estimation benchmark.

BROAD (Berlin Robust Orientation Estimation Assessment Dataset): D. Laidig, M. Caruso,
A. Cereatti, T. Seel, "BROAD - A Benchmark for Robust Inertial Orientation Estimation",
Data 6(7):72, 2021, doi:10.3390/data6070072 (github dlaidig/broad, CC BY 4.0).

Metric: the one defined by BROAD's own `broad_utils.py`, re-implemented here from its
description. With q_est and q_ref rotating sensor coordinates into ENU (unit quaternions,
scalar first), the error quaternion is the Hamilton product

    q_err = q_est (x) conj(q_ref)

i.e. an error expressed in the earth frame, which is what makes the split below meaningful:

    heading error      2*atan(|z / w|)          (rotation about the vertical)
    inclination error  2*acos(sqrt(w^2 + z^2))  (tilt of the vertical; argument clipped to <= 1)
    total error        2*acos(|w|)              (argument clipped to <= 1)

each reported as an RMSE in degrees over the samples with movement == 1 and a finite optical
reference. No alignment of any kind is applied (the reference earth frame is aligned with the
local magnetic field at the start of each trial, so a 9D filter is expected to match it).
The acos expressions are evaluated in an equivalent, better-conditioned atan2 form (see
error_angles); --self-test checks that both agree.

Variants (each one `mova orient` call per trial):
    online       no flags                 9D, causal
    smoothed     --smooth                 9D, offline
    6d           --no-mag                 6D, judged on inclination only
    6d-smoothed  --no-mag --smooth        6D offline, judged on inclination only

Usage:
    bench/broad_eval.py                       # all variants, all 11 trials
    bench/broad_eval.py --variants online,6d --jobs 4 --json results.json
    bench/broad_eval.py --trials magnet --extra-args "--some-option 1"
    bench/broad_eval.py --check               # regression gate (exit 1 on a miss)
    bench/broad_eval.py --self-test           # check the metric only; needs neither data nor mova

Defaults: data in <repo>/../shared/data/broad (--data-dir), CLI at
<repo>/build/apps/mova/mova (env MOVA_CLI, --mova). If the data is absent the script prints
"skipped: ..." and exits 0, so it can sit in a test suite on machines without BROAD.

Exit codes: 0 ok (or skipped), 1 --check gate failed or --self-test failed, 2 usage/setup error.
Requires only Python 3 and numpy.
"""

import argparse
import concurrent.futures
import csv
import gzip
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
DEFAULT_DATA_DIR = REPO.parent / "shared" / "data" / "broad"
DEFAULT_MOVA = REPO / "build" / "apps" / "mova" / "mova"

# Thresholds on the 11-trial means, in degrees. The targets are the figures of VQF
# (Laidig & Seel, Information Fusion 91, 2023) on these trials, as listed in the data README
# and reference_results.csv; 4.0 is the project's acceptance limit for the online filter.
# --check gates on the targets themselves (docs/orientation.md lists what mova reaches), with
# 10 % room on the 6D inclination, which sits right at VQF's figure.
ONLINE_REQUIRED_TOTAL = 4.0
ONLINE_TARGET_TOTAL = 3.08   # VQF 9D
SMOOTHED_TARGET_TOTAL = 2.74  # offline VQF 9D
INCL_6D_TARGET = 0.69        # VQF 6D (inclination)
INCL_6D_GATE_FACTOR = 1.1    # --check fails above 1.1 x the 6D target

# Variant name -> (extra mova flags, is 6D). 6D variants have no heading reference (without a
# magnetometer the heading is only the integrated gyroscope), so only inclination counts.
VARIANTS = {
    "online": ([], False),
    "smoothed": (["--smooth"], False),
    "6d": (["--no-mag"], True),
    "6d-smoothed": (["--no-mag", "--smooth"], True),
}

METRICS = ("total", "heading", "inclination")
N_BROAD_TRIALS = 11  # the targets above are means over exactly these


# --------------------------------------------------------------------------------------------
# Metric
# --------------------------------------------------------------------------------------------

def quat_mul(p, q):
    """Hamilton product p (x) q of (..., 4) arrays, scalar first."""
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack([
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    ], axis=-1)


def quat_conj(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def error_angles(q_est, q_ref):
    """Per-sample (total, heading, inclination) errors in radians, BROAD's definitions.

    Computed with atan2 forms that equal BROAD's expressions for unit quaternions
    (2*acos(c) = 2*atan2(sqrt(1 - c^2), c) for c = |w| and c = sqrt(w^2 + z^2)). acos is
    ill-conditioned at 1: |q|^2 rounding at 1e-16 alone would turn a zero error into ~3e-6 deg,
    whereas these forms stay exact near zero and need no clipping. The self-test compares them
    with the literal formulas (broad_error_angles_literal)."""
    e = quat_mul(q_est, quat_conj(q_ref))
    w, x, y, z = np.moveaxis(e, -1, 0)
    # atan2(|z|, |w|) is atan(|z/w|) without the division (no warning, 180 deg at w == 0).
    heading = 2.0 * np.arctan2(np.abs(z), np.abs(w))
    inclination = 2.0 * np.arctan2(np.hypot(x, y), np.hypot(w, z))
    total = 2.0 * np.arctan2(np.sqrt(x * x + y * y + z * z), np.abs(w))
    return total, heading, inclination


def broad_error_angles_literal(q_est, q_ref):
    """BROAD's formulas verbatim (acos with clipping); only used to cross-check error_angles."""
    e = quat_mul(q_est, quat_conj(q_ref))
    w, z = e[..., 0], e[..., 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        heading = 2.0 * np.arctan(np.abs(z / w))
    inclination = 2.0 * np.arccos(np.clip(np.sqrt(w * w + z * z), -1.0, 1.0))
    total = 2.0 * np.arccos(np.clip(np.abs(w), -1.0, 1.0))
    return total, heading, inclination


def rmse_deg(q_est, q_ref, movement):
    """RMSE in degrees of each error over samples with movement == 1 and a finite reference.

    Returns (dict metric -> RMSE, number of samples evaluated)."""
    sel = (movement == 1) & np.all(np.isfinite(q_ref), axis=1)
    n = int(np.count_nonzero(sel))
    if n == 0:
        return {m: math.nan for m in METRICS}, 0
    errs = error_angles(q_est[sel], q_ref[sel])
    return {m: math.degrees(math.sqrt(float(np.mean(err * err)))) for m, err in zip(METRICS, errs)}, n


# --------------------------------------------------------------------------------------------
# Data
# --------------------------------------------------------------------------------------------

def read_csv_columns(path, names):
    """Columns `names` of a (possibly gzipped) CSV with one header line, as float arrays.

    Looked up by header name, not position, so extra or reordered columns in mova's output
    do not silently shift the quaternion."""
    opener = gzip.open if str(path).endswith(".gz") else open
    with opener(path, "rt", newline="") as f:
        header = [h.strip() for h in f.readline().strip().split(",")]
        missing = [n for n in names if n not in header]
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)} in header {header}")
        data = np.loadtxt(f, delimiter=",", usecols=[header.index(n) for n in names], ndmin=2)
    return [data[:, i] for i in range(len(names))]


class Trial:
    """One BROAD recording; the reference columns are loaded once, on first use, thread-safely."""

    def __init__(self, path):
        self.path = path
        self.name = path.name[: -len(".csv.gz")]
        self._lock = threading.Lock()
        self._ref = None

    @property
    def short(self):
        # BROAD numbers trials 01-23 undisturbed and 24-39 disturbed, so the prefix adds nothing.
        num, _, rest = self.name.partition("_")
        for prefix in ("undisturbed_", "disturbed_"):
            if rest.startswith(prefix):
                rest = rest[len(prefix):]
        return f"{num} {rest}"

    def reference(self):
        with self._lock:
            if self._ref is None:
                t, qw, qx, qy, qz, mov = read_csv_columns(
                    self.path, ["t_s", "opt_qw", "opt_qx", "opt_qy", "opt_qz", "movement"])
                self._ref = (t, np.stack([qw, qx, qy, qz], axis=1), mov)
            return self._ref


def load_reference_results(path):
    """reference_results.csv -> {algorithm: {trial: {metric: value}}}; empty if absent."""
    table = {}
    if not path.is_file():
        print(f"warning: {path} not found; reference columns will be empty", file=sys.stderr)
        return table
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            table.setdefault(row["algorithm"], {})[row["trial"]] = {
                m: float(row[f"{m}_rmse_deg"]) for m in METRICS}
    return table


def best_fusion(refs):
    """The fusion_* configuration with the lowest mean total RMSE over all trials in the file."""
    means = {a: np.mean([v["total"] for v in per_trial.values()])
             for a, per_trial in refs.items() if a.startswith("fusion_")}
    return min(means, key=means.get) if means else None


# --------------------------------------------------------------------------------------------
# Running mova
# --------------------------------------------------------------------------------------------

def run_one(mova, trial, variant, extra_args, tmpdir, timeout):
    """Run `mova orient` for one trial/variant and score its output. Never raises: a failure
    is returned as {"ok": False, "error": ...} so the other runs go on."""
    flags, _ = VARIANTS[variant]
    out_csv = Path(tmpdir) / f"{trial.name}.{variant}.csv"
    out_json = Path(tmpdir) / f"{trial.name}.{variant}.json"
    cmd = [str(mova), "orient", str(trial.path), "-o", str(out_csv), *flags,
           "--json", str(out_json), *extra_args]
    result = {"ok": False, "command": shlex.join(cmd)}
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        result.update(wall_s=time.perf_counter() - t0, error=f"timed out after {timeout} s")
        return result
    except OSError as e:
        result.update(wall_s=0.0, error=f"cannot run: {e}")
        return result
    result["wall_s"] = time.perf_counter() - t0
    if proc.returncode != 0:
        result["error"] = f"exit code {proc.returncode}"
        result["stderr"] = proc.stderr.strip()
        return result

    try:
        t_ref, q_ref, movement = trial.reference()
        t_est, qw, qx, qy, qz = read_csv_columns(out_csv, ["t_s", "qw", "qx", "qy", "qz"])
        q_est = np.stack([qw, qx, qy, qz], axis=1)
        # The contract is one output row per input sample; a shifted or resampled output would
        # otherwise be compared against the wrong reference rows without anyone noticing.
        if len(t_est) != len(t_ref):
            raise ValueError(f"{len(t_est)} output rows for {len(t_ref)} input samples")
        dt = float(np.max(np.abs(t_est - t_ref))) if len(t_ref) else 0.0
        if dt > 1e-5:
            raise ValueError(f"output time stamps differ from the input by up to {dt:.6g} s")
        if not np.all(np.isfinite(q_est)):
            raise ValueError(f"{np.count_nonzero(~np.isfinite(q_est).all(axis=1))} non-finite quaternions")
        # BROAD assumes unit quaternions; a real norm error is a bug worth reporting, not
        # something to normalise away silently. Rounding in the printed digits is tolerated.
        norm_err = float(np.max(np.abs(np.linalg.norm(q_est, axis=1) - 1.0))) if len(q_est) else 0.0
        if norm_err > 1e-3:
            raise ValueError(f"quaternion norm off by up to {norm_err:.3g}")
        scores, n_eval = rmse_deg(q_est, q_ref, movement)
    except (OSError, ValueError) as e:
        result["error"] = f"bad output: {e}"
        result["stderr"] = proc.stderr.strip()
        return result

    result.update(ok=True, samples=len(t_ref), samples_evaluated=n_eval, **scores)
    if out_json.is_file():
        try:
            result["mova_summary"] = json.loads(out_json.read_text())
        except (OSError, ValueError):
            pass  # the summary is informative only; the scores above do not depend on it
    return result


# --------------------------------------------------------------------------------------------
# Reporting
# --------------------------------------------------------------------------------------------

def fmt(x, width=6):
    return f"{x:{width}.2f}" if x is not None and math.isfinite(x) else f"{'-':>{width}}"


def reference_groups(variant, fusion_name):
    """(label, algorithm, metrics) reference column groups shown beside a variant."""
    if variant == "online":
        return [("VQF 9D", "vqf_9d", METRICS), ("Madgwick", "madgwick_beta0.12", METRICS),
                ("Fusion*", fusion_name, METRICS)]
    if variant == "smoothed":
        return [("offl. VQF 9D", "offlinevqf_9d", METRICS)]
    vqf = "vqf_6d" if variant == "6d" else "offlinevqf_6d"
    # reference_results.csv has only a 9D Madgwick; its inclination is shown for scale.
    return [("VQF 6D" if variant == "6d" else "offl. VQF 6D", vqf, ("inclination",)),
            ("Madgwick 9D", "madgwick_beta0.12", ("inclination",))]


def print_variant_table(variant, trials, results, refs, fusion_name):
    is6d = VARIANTS[variant][1]
    ours_metrics = ("inclination",) if is6d else METRICS
    groups = [("ours", None, ours_metrics)] + reference_groups(variant, fusion_name)
    abbrev = {"total": "total", "heading": "head", "inclination": "incl"}
    name_w = max([len(t.short) for t in trials] + [16])

    def group_width(g):
        # Wide enough for its label as well as its 6-character numbers.
        return max(7 * len(g[2]) - 1, len(g[0]))

    def cell(g, text):
        return f"{text:>{group_width(g)}}"

    flags = " ".join(VARIANTS[variant][0]) or "no flags"
    print(f"\n== {variant} ({flags}) - RMSE in degrees"
          + (", inclination only (6D)" if is6d else ""))
    print(f"{'':{name_w}}  " + " | ".join(f"{g[0]:^{group_width(g)}}" for g in groups) + " | time s")
    print(f"{'trial':{name_w}}  "
          + " | ".join(cell(g, " ".join(f"{abbrev[m]:>6}" for m in g[2])) for g in groups) + " |")

    def ref(alg, trial_name, m):
        return refs.get(alg, {}).get(trial_name, {}).get(m) if alg else None

    ok = []
    for t in trials:
        r = results[variant][t.name]
        if r["ok"]:
            ok.append(t)
            ours = " ".join(fmt(r[m]) for m in ours_metrics)
        else:
            ours = f"{'FAILED':^{group_width(groups[0])}}"
        cells = [cell(groups[0], ours)] + [cell(g, " ".join(fmt(ref(g[1], t.name, m)) for m in g[2]))
                                           for g in groups[1:]]
        print(f"{t.short:{name_w}}  " + " | ".join(cells) + f" | {r['wall_s']:6.2f}")

    # Means over the trials that succeeded, for us and for the references alike, so that a
    # failed trial cannot make the comparison look better or worse than it is.
    label = "MEAN" if len(ok) == len(trials) else f"MEAN ({len(ok)}/{len(trials)} ok)"
    mean = {m: (float(np.mean([results[variant][t.name][m] for t in ok])) if ok else math.nan)
            for m in METRICS}
    cells = [cell(groups[0], " ".join(fmt(mean[m]) for m in ours_metrics))]
    for g in groups[1:]:
        vals = []
        for m in g[2]:
            xs = [ref(g[1], t.name, m) for t in ok]
            vals.append(float(np.mean(xs)) if xs and None not in xs else None)
        cells.append(cell(g, " ".join(fmt(v) for v in vals)))
    print("-" * (name_w + 2 + sum(group_width(g) + 3 for g in groups) + 6))
    print(f"{label:{name_w}}  " + " | ".join(cells) + " |")
    if variant == "online" and fusion_name:
        fm = np.mean([v["total"] for v in refs[fusion_name].values()])
        print(f"* best Fusion configuration: {fusion_name} (mean total {fm:.2f} over all "
              f"{len(refs[fusion_name])} trials of reference_results.csv)")
    for t in trials:
        r = results[variant][t.name]
        if not r["ok"]:
            print(f"  {t.name}: {r['error']}")
    return mean, len(ok)


def verdict(variant, mean, n_ok, n_trials, refs):
    """One-line verdict text and whether the --check gate passes for this variant."""
    def num(x):
        # Three decimals: the targets have two, so a rounded 3.08 could read as a PASS of 3.08.
        return f"{x:.3f}" if math.isfinite(x) else "n/a"

    def pf(x, bound):
        return "PASS" if math.isfinite(x) and x <= bound else "MISS"

    complete = n_ok == n_trials
    note = "" if complete else f"  [only {n_ok}/{n_trials} trials succeeded]"
    if n_trials != N_BROAD_TRIALS:
        note += f"  [{n_trials} of {N_BROAD_TRIALS} trials: indicative only]"
    gate = True
    if variant == "online":
        x = mean["total"]
        text = (f"mean total {num(x)} deg: {pf(x, ONLINE_REQUIRED_TOTAL)} required <= "
                f"{ONLINE_REQUIRED_TOTAL:.2f}, {pf(x, ONLINE_TARGET_TOTAL)} target <= "
                f"{ONLINE_TARGET_TOTAL:.2f} (VQF 9D)")
        gate = complete and pf(x, ONLINE_TARGET_TOTAL) == "PASS"
    elif variant == "smoothed":
        x = mean["total"]
        text = (f"mean total {num(x)} deg: {pf(x, SMOOTHED_TARGET_TOTAL)} target <= "
                f"{SMOOTHED_TARGET_TOTAL:.2f} (offline VQF 9D)")
        gate = complete and pf(x, SMOOTHED_TARGET_TOTAL) == "PASS"
    else:
        x = mean["inclination"]
        bound = INCL_6D_TARGET * INCL_6D_GATE_FACTOR
        text = (f"mean inclination {num(x)} deg: {pf(x, INCL_6D_TARGET)} target <= "
                f"{INCL_6D_TARGET:.2f} (VQF 6D)")
        if variant == "6d":
            # Only the online 6D result is gated; the smoothed one is informative.
            text += f", --check gate <= {bound:.3f}"
            gate = complete and math.isfinite(x) and x <= bound
        elif "offlinevqf_6d" in refs:
            off = np.mean([v["inclination"] for v in refs["offlinevqf_6d"].values()])
            text += f"; offline VQF 6D reaches {off:.2f}"
    return text + note, gate


# --------------------------------------------------------------------------------------------
# Self-test of the metric
# --------------------------------------------------------------------------------------------

def axis_angle_quat(axis, angle_deg):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    h = math.radians(angle_deg) / 2.0
    return np.concatenate([[math.cos(h)], math.sin(h) * axis])


def self_test():
    """Check the metric against cases with known answers; return True if all pass."""
    rng = np.random.default_rng(20210707)
    q_ref = rng.normal(size=(500, 4))
    q_ref /= np.linalg.norm(q_ref, axis=1, keepdims=True)
    failures = []

    def check(name, got, want, tol):
        got = np.asarray(got, float)
        err = float(np.max(np.abs(got - want)))
        status = "ok" if err <= tol else "FAIL"
        print(f"  {status:4} {name}: max |error| {err:.3g} (tol {tol:g})")
        if err > tol:
            failures.append(name)

    # Convention guard: i (x) j = k for the Hamilton product (not -k as in JPL order).
    check("Hamilton product i*j = k", quat_mul(np.array([0, 1, 0, 0.]), np.array([0, 0, 1, 0.])),
          np.array([0, 0, 0, 1.]), 0)

    # Identical estimate: zero error.
    for m, e in zip(METRICS, error_angles(q_ref, q_ref)):
        check(f"q_est = q_ref: {m}", np.degrees(e), 0.0, 1e-9)
    # q and -q are the same rotation; the metric must not depend on the sign.
    for m, e in zip(METRICS, error_angles(-q_ref, q_ref)):
        check(f"q_est = -q_ref: {m}", np.degrees(e), 0.0, 1e-9)

    # A rotation about the ENU vertical applied in the earth frame (left factor) is pure heading.
    qz = axis_angle_quat([0, 0, 1], 10.0)
    tot, head, inc = (np.degrees(e) for e in error_angles(quat_mul(qz, q_ref), q_ref))
    check("10 deg about ENU z: heading", head, 10.0, 1e-9)
    check("10 deg about ENU z: inclination", inc, 0.0, 1e-9)
    check("10 deg about ENU z: total", tot, 10.0, 1e-9)

    # ... and one about a horizontal ENU axis is pure inclination.
    for axis, label in (([1, 0, 0], "x"), ([0.6, -0.8, 0], "horizontal (0.6,-0.8,0)")):
        qh = axis_angle_quat(axis, 10.0)
        tot, head, inc = (np.degrees(e) for e in error_angles(quat_mul(qh, q_ref), q_ref))
        check(f"10 deg about ENU {label}: inclination", inc, 10.0, 1e-9)
        check(f"10 deg about ENU {label}: heading", head, 0.0, 1e-9)
        check(f"10 deg about ENU {label}: total", tot, 10.0, 1e-9)

    # Heading after tilt, q_err = q_z(a) (x) q_x(b), separates exactly into a and b.
    q_err = quat_mul(axis_angle_quat([0, 0, 1], 25.0), axis_angle_quat([1, 0, 0], 7.0))
    tot, head, inc = (np.degrees(e) for e in error_angles(quat_mul(q_err, q_ref), q_ref))
    check("25 deg heading after 7 deg tilt: heading", head, 25.0, 1e-9)
    check("25 deg heading after 7 deg tilt: inclination", inc, 7.0, 1e-9)

    # Random errors (and the exact cases again): error_angles against BROAD's literal acos
    # formulas. The tolerance is acos's own rounding near zero error, sqrt(2 eps) rad ~ 1e-6 deg.
    e = rng.normal(size=(500, 4))
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    for label, q_est in (("random errors", quat_mul(e, q_ref)), ("zero error", q_ref),
                         ("10 deg heading", quat_mul(qz, q_ref))):
        ours = error_angles(q_est, q_ref)
        literal = broad_error_angles_literal(q_est, q_ref)
        for m, a, b in zip(METRICS, ours, literal):
            check(f"{label}: {m} vs BROAD's literal formula", np.degrees(a), np.degrees(b), 1e-5)

    # RMSE selection: only movement == 1 with a finite reference counts. The excluded samples
    # carry a 90 deg error (or NaN) that would show in the result if they leaked in.
    n = len(q_ref)
    movement = np.ones(n)
    movement[::3] = 0
    q_est = quat_mul(axis_angle_quat([0, 0, 1], 10.0), q_ref)
    q_est[::3] = quat_mul(axis_angle_quat([0, 0, 1], 90.0), q_ref[::3])
    ref_nan = q_ref.copy()
    ref_nan[1::7] = np.nan
    scores, n_eval = rmse_deg(q_est, ref_nan, movement)
    check("RMSE over movement & finite ref: heading", scores["heading"], 10.0, 1e-9)
    check("RMSE over movement & finite ref: inclination", scores["inclination"], 0.0, 1e-9)
    want_n = int(np.count_nonzero((movement == 1) & np.isfinite(ref_nan[:, 0])))
    check("RMSE over movement & finite ref: sample count", n_eval, want_n, 0)
    # Mixed 3 deg / 4 deg errors: RMSE sqrt((9 + 16) / 2), not the mean 3.5.
    q_mix = np.where((np.arange(n) % 2 == 0)[:, None],
                     quat_mul(axis_angle_quat([1, 0, 0], 3.0), q_ref),
                     quat_mul(axis_angle_quat([1, 0, 0], 4.0), q_ref))
    scores, _ = rmse_deg(q_mix, q_ref, np.ones(n))
    check("RMSE of 3/4 deg errors", scores["inclination"], math.sqrt(12.5), 1e-9)

    print("self-test " + ("passed" if not failures else f"FAILED ({len(failures)} checks)"))
    return not failures


# --------------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------------

def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog="See the module docstring for the metric and its provenance.")
    p.add_argument("--data-dir", type=Path, default=DEFAULT_DATA_DIR,
                   help=f"BROAD directory (default {DEFAULT_DATA_DIR})")
    p.add_argument("--mova", type=Path, default=None,
                   help=f"mova CLI (default $MOVA_CLI or {DEFAULT_MOVA})")
    p.add_argument("--variants", default=",".join(VARIANTS),
                   help=f"comma-separated subset of {','.join(VARIANTS)} (default all)")
    p.add_argument("--trials", default="", help="only trials whose name contains this substring")
    p.add_argument("--jobs", type=int, default=2, help="parallel mova calls (default 2)")
    p.add_argument("--json", type=Path, default=None, help="write all results to this JSON file")
    p.add_argument("--extra-args", default="", help="extra arguments for every mova call (one string)")
    p.add_argument("--timeout", type=float, default=600.0, help="seconds per mova call (default 600)")
    p.add_argument("--check", action="store_true",
                   help=f"exit 1 if the online mean total > {ONLINE_TARGET_TOTAL}, the smoothed > "
                        f"{SMOOTHED_TARGET_TOTAL} or the 6D mean inclination > "
                        f"{INCL_6D_TARGET}*{INCL_6D_GATE_FACTOR} (or a gated run failed)")
    p.add_argument("--self-test", action="store_true", help="check the metric implementation and exit")
    args = p.parse_args(argv)
    args.variants = [v.strip() for v in args.variants.split(",") if v.strip()]
    unknown = [v for v in args.variants if v not in VARIANTS]
    if unknown or not args.variants:
        p.error(f"unknown variant(s) {', '.join(unknown) or '(none given)'}; choose from {', '.join(VARIANTS)}")
    if args.jobs < 1:
        p.error("--jobs must be >= 1")
    return args


def main(argv=None):
    args = parse_args(argv)
    if args.self_test:
        return 0 if self_test() else 1

    data_dir = args.data_dir
    trials = sorted(data_dir.glob("[0-9][0-9]_*.csv.gz")) if data_dir.is_dir() else []
    if not trials:
        print(f"skipped: BROAD data not found at {data_dir}")
        return 0
    trials = [Trial(p) for p in trials if args.trials in p.name[: -len(".csv.gz")]]
    if not trials:
        print(f"error: no trial in {data_dir} matches --trials {args.trials!r}", file=sys.stderr)
        return 2

    mova = args.mova or Path(os.environ.get("MOVA_CLI") or DEFAULT_MOVA)
    if not (mova.is_file() and os.access(mova, os.X_OK)):
        print(f"error: mova CLI not found or not executable at {mova} (build it, or use --mova / "
              f"MOVA_CLI)", file=sys.stderr)
        return 2
    extra_args = shlex.split(args.extra_args)

    refs = load_reference_results(data_dir / "reference_results.csv")
    fusion_name = best_fusion(refs)

    print(f"BROAD: {len(trials)} trial(s) from {data_dir}")
    print(f"mova:  {mova}" + (f"  extra args: {shlex.join(extra_args)}" if extra_args else ""))
    print(f"variants: {', '.join(args.variants)}; {args.jobs} parallel job(s)")

    results = {v: {} for v in args.variants}
    t_start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="broad_eval_") as tmpdir, \
            concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        # Threads suffice: the work is in the mova subprocesses; the scoring is short numpy code.
        futures = {pool.submit(run_one, mova, t, v, extra_args, tmpdir, args.timeout): (v, t)
                   for v in args.variants for t in trials}
        for fut in concurrent.futures.as_completed(futures):
            v, t = futures[fut]
            r = fut.result()
            results[v][t.name] = r
            if r["ok"]:
                print(f"  done {v:11} {t.name} ({r['wall_s']:.2f} s)", flush=True)
            else:
                print(f"  FAILED {v:11} {t.name}: {r['error']}", flush=True)
                if r.get("stderr"):
                    print("    " + r["stderr"].replace("\n", "\n    "), flush=True)
    elapsed = time.perf_counter() - t_start

    summary = {}
    gate_ok = True
    for v in args.variants:
        mean, n_ok = print_variant_table(v, trials, results, refs, fusion_name)
        text, gate = verdict(v, mean, n_ok, len(trials), refs)
        summary[v] = {"mean": mean, "trials_ok": n_ok, "verdict": text, "gate_ok": gate}
        gate_ok &= gate

    print("\nVerdicts:")
    for v in args.variants:
        print(f"  {v:11}  {summary[v]['verdict']}")

    all_runs = [r for per in results.values() for r in per.values()]
    ok_runs = [r for r in all_runs if r["ok"]]
    mova_wall = sum(r["wall_s"] for r in all_runs)
    # Throughput from the successful calls only: a crash after 0.1 s would otherwise inflate it.
    samples = sum(r["samples"] for r in ok_runs)
    ok_wall = sum(r["wall_s"] for r in ok_runs)
    rate = samples / ok_wall if ok_wall > 0 else math.nan
    print(f"\nmova calls: {len(all_runs)} ({len(ok_runs)} ok), total wall time {mova_wall:.2f} s; "
          f"{samples} samples at {rate:,.0f} samples/s per call; "
          f"elapsed {elapsed:.2f} s with {args.jobs} job(s)")

    if args.json:
        doc = {
            "benchmark": "BROAD (Laidig et al. 2021, Data 6(7):72)",
            "data_dir": str(data_dir), "mova": str(mova), "extra_args": extra_args,
            "jobs": args.jobs, "best_fusion": fusion_name,
            "mova_wall_s": mova_wall, "samples": samples, "samples_per_s": rate, "elapsed_s": elapsed,
            "variants": {v: {**summary[v], "flags": VARIANTS[v][0],
                             "trials": {t.name: results[v][t.name] for t in trials}}
                         for v in args.variants},
        }
        # NaN is not valid JSON; write null instead so any JSON reader can load the file.
        def clean(x):
            if isinstance(x, float) and not math.isfinite(x):
                return None
            if isinstance(x, dict):
                return {k: clean(val) for k, val in x.items()}
            if isinstance(x, list):
                return [clean(val) for val in x]
            return x
        args.json.write_text(json.dumps(clean(doc), indent=2) + "\n")
        print(f"results written to {args.json}")

    if args.check:
        gated = [v for v in ("online", "6d") if v in args.variants]
        if not gated:
            print("check: neither 'online' nor '6d' was run; nothing to gate")
        print("check: " + ("PASS" if gate_ok else "FAIL"))
        return 0 if gate_ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
