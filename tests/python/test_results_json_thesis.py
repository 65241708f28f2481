"""The typed results' to_dict() is the CLI's --json (issue 19, part 3), for the commands of the
thesis' areas: tremor, joint, calibrate, torque, identify and simulate.

Each test writes its input with `mova simulate` (a fixed seed), runs the CLI from the build tree
($MOVA_CLI, or build/<dir>/apps/mova/mova beside the module) with --json, runs the Python function
on the same file and options, drops the keys only the CLI adds (listed per command: the input
file, timings, output paths, the recording's notes and plausibility warnings, the CLI's settings
echoed back) and compares exactly. Warning messages name CLI flags in one and Python keywords in
the other, so they are compared with those names masked; their codes exactly."""
import json
import pathlib
import re
import subprocess

import numpy as np
import pytest

import mova
from oracle_support import mova_cli


def run(*args, cwd):
    done = subprocess.run([str(mova_cli()), *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def load(path, drop):
    out = json.loads(pathlib.Path(path).read_text())
    for key in drop:
        out.pop(key)  # KeyError if the CLI stopped writing it: then this list is out of date
    return out


FLAG_OR_KEYWORD = re.compile(r"--[a-z0-9-]+|\b[a-z][a-z0-9]*(?:_[a-z0-9]+)+\b")


def masked(warnings):
    return [{**w, "message": FLAG_OR_KEYWORD.sub("NAME", w["message"])} for w in warnings]


def assert_same(python, cli):
    """Exactly equal, warnings compared by code and by message with option names masked."""
    if "warnings" in python or "warnings" in cli:
        assert [w["code"] for w in python["warnings"]] == [w["code"] for w in cli["warnings"]]
        assert masked(python.pop("warnings")) == masked(cli.pop("warnings"))
    assert python == cli


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("results_json")


def simulated(work, scenario, seed):
    path = work / f"{scenario}_{seed}.csv"
    if not path.exists():
        run("simulate", scenario, "--seed", seed, "-o", path, cwd=work)
    return path


def test_simulate(work):
    run("simulate", "phone-to-ear", "--seed", 3, "-o", work / "s.csv", "--json", work / "s.json",
        cwd=work)
    cli = load(work / "s.json",
               ["scenario", "seed", "rate_hz", "samples", "duration_s", "frame", "output"])
    r = mova.simulate("phone-to-ear", seed=3)
    assert type(r).__name__ == "Simulation"
    assert_same(r.to_dict(), cli)
    # The Python result's own arrays agree with its JSON (the same simulation).
    np.testing.assert_array_equal(r.g_up_n, cli["g_up_n"])


def test_tremor(work):
    path = simulated(work, "phone-to-ear", 3)
    run("tremor", path, "--bootstrap", 20, "--state-radius-mm", 0.6, "--json", work / "t.json",
        cwd=work)
    # file, samples, notes: the recording's; elapsed_s: the CLI's timing. The recording's
    # plausibility warnings are the CLI's too; a clean simulation has none.
    cli = load(work / "t.json", ["file", "samples", "notes", "elapsed_s"])
    r = mova.analyse_tremor(mova.read_recording(str(path)), bootstrap=20, state_radius_mm=0.6)
    assert type(r).__name__ == "TremorAnalysis" and r.time_domain
    python = r.to_dict()
    assert python["d_mean_mm"] == r.all.d_mean_mm  # the dict view and the JSON agree
    assert r.all.to_dict() == {k: python[k] for k in r.all.to_dict()}
    assert_same(python, cli)


def test_tremor_of_the_bundled_recording_with_its_warnings(tmp_path):
    data = pathlib.Path(__file__).resolve().parents[2] / "data" / "phone_rest_tremor_right_hand.csv"
    run("tremor", data, "--band", "4:9", "--json", tmp_path / "t.json", cwd=tmp_path)
    cli = load(tmp_path / "t.json", ["file", "samples", "notes", "elapsed_s"])
    r = mova.analyse_tremor(mova.read_recording(str(data)), band=(4, 9))
    # No gyroscope: spectra only, and the warnings (resampled, no_gyroscope) say so in both.
    assert [w["code"] for w in r.warnings] == ["resampled", "no_gyroscope"]
    assert_same(r.to_dict(), cli)


def test_joint(work):
    path = simulated(work, "two-link", 2)
    run("joint", path, "--method", "ss", "--starts", 3, "--json", work / "j.json", cwd=work)
    # file, notes: the recording's; threshold_rad_s: the CLI's setting echoed; warnings: the
    # recording's plausibility (the library's result has none of its own).
    cli = load(work / "j.json", ["file", "notes", "threshold_rad_s", "warnings"])
    r = mova.estimate_joint_centre(mova.read_recording(str(path)), method="ss", starts=3)
    assert type(r).__name__ == "JointCentreResult"
    assert_same(r.to_dict(), cli)


def test_calibrate(work):
    path = simulated(work, "poses", 2)
    run("calibrate", path, "--json", work / "c.json", cwd=work)
    # file, notes, elapsed_s, warnings (plausibility) and gravity_m_s2 (the setting echoed).
    cli = load(work / "c.json", ["file", "notes", "elapsed_s", "warnings", "gravity_m_s2"])
    r = mova.calibrate_accelerometer(mova.read_recording(str(path)))
    assert type(r).__name__ == "AccCalibration" and r.status == "ok"
    python = r.to_dict()
    # The message names --flags in one, keywords in the other.
    assert FLAG_OR_KEYWORD.sub("NAME", python.pop("message")) == \
        FLAG_OR_KEYWORD.sub("NAME", cli.pop("message"))
    assert_same(python, cli)


def test_torque(work):
    path = simulated(work, "balance", 1)
    run("torque", path, "-o", work / "tq.csv", "--lambda", 2e-4, "--json", work / "tq.json",
        cwd=work)
    # input, output: the files; samples, lambda, window_samples, overlap_samples: the settings
    # echoed; torque_rmse_Nm, torque_fit_pct, state_rmse: against the simulation's truth columns
    # (bench-style metrics of the CLI); warnings: plausibility.
    cli = load(work / "tq.json", ["input", "output", "samples", "lambda", "window_samples",
                                  "overlap_samples", "torque_rmse_Nm", "torque_fit_pct",
                                  "state_rmse", "warnings"])
    r = mova.estimate_balance_torque(mova.read_recording(str(path)), smoothing=2e-4)
    assert type(r).__name__ == "BalanceTorque"
    assert_same(r.to_dict(), cli)
    np.testing.assert_array_equal(r.F, np.array(cli["F"]))


def test_identify(work):
    path = simulated(work, "servo", 1)
    run("identify", "--train", path, "--input", "u_V", "--output", "phi_rad", "--na", 1, "--nb", 2,
        "--M", 2, "--json", work / "i.json", cwd=work)
    cli = load(work / "i.json", [])
    # The column names and the training files are the CLI's (Python trains on arrays); the
    # command's validation is absent without --validate.
    for key in ("inputs", "outputs"):
        cli["config"].pop(key)
    cli["training"].pop("files")
    rec = mova.read_recording(str(path))
    model = mova.identify([(rec.extra["u_V"], rec.extra["phi_rad"])], na=1, nb=2, M=2)
    python = model.to_dict()
    for key in ("inputs", "outputs"):
        python["config"].pop(key)
    # The regressor is named after the columns (u_V(t)) in one, generically (x1(t)) in the other.
    assert [re.sub(r"^\w+", "", n) for n in python.pop("regressor")] == \
        [re.sub(r"^\w+", "", n) for n in cli.pop("regressor")]
    assert python == cli
