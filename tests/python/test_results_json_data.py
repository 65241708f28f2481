"""to_dict() of the io, statistics and control results is the library's JSON: what the CLI writes
with --json for the same input, once the keys only the CLI adds are left out.

The expected values come from running the mova command-line tool ($MOVA_CLI, else the one of the
build tree this module was built in) on the same file; the comparison is exact (the same library
code computes both), except for the wording of warning messages (CLI flags vs Python keywords),
of which only the codes are compared.
"""
import json
import pathlib
import subprocess

import numpy as np
import pytest

import mova
from oracle_support import mova_cli

REPO = pathlib.Path(__file__).resolve().parents[2]
PHONE = REPO / "data" / "phone_rest_tremor_right_hand.csv"


def cli_json(tmp_path, *args):
    out = tmp_path / "out.json"
    run = subprocess.run([str(mova_cli()), *map(str, args), "--json", str(out)],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    return json.loads(out.read_text())


def warning_codes(warnings):
    return [w["code"] for w in warnings]


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    """A recording with accelerometer and gyroscope, 5 s of rest first, regular at 100 Hz."""
    path = tmp_path_factory.mktemp("sim") / "random.csv"
    run = subprocess.run([str(mova_cli()), "simulate", "random-motion", "--seed", "5",
                          "--duration", "30", "--rate", "100", "-o", str(path)],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    return path


@pytest.mark.parametrize("which", ["phone", "simulated"])
def test_timing_report_is_the_timing_of_mova_info(tmp_path, simulated, which):
    path = PHONE if which == "phone" else simulated
    expected = cli_json(tmp_path, "info", path)
    # info's front-end keys: the file, its format and sensors, the rest segments and warnings;
    # the timing block is the library's.
    result = mova.timing_report(mova.read_recording(path))
    assert isinstance(result, mova._results.TimingReport)
    assert result.to_dict() == expected["timing"]
    # The dict keys of before stay.
    assert result["samples"] == result.samples == expected["samples"]
    assert result.regular == expected["timing"]["regular"]


def test_stats_blocks_are_those_of_mova_stats(tmp_path, simulated):
    expected = cli_json(tmp_path, "stats", simulated, "--allan")
    # stats' front-end keys: file, from_s, to_s, notes, warnings, and the layout imus[i][sensor]
    # / allan[<sensor>_<axis>] the CLI assembles from the library's blocks.
    rec = mova.read_recording(simulated)
    imu = expected["imus"][0]
    assert mova.axis_statistics(rec.acc).to_dict() == imu["acc"]
    assert mova.axis_statistics(rec.gyr).to_dict() == imu["gyr"]

    rest = mova.detect_stationary(rec.t_s, rec.acc, rec.gyr)
    longest = max(rest.segments, key=lambda s: s.end - s.begin)
    bias = mova.gyroscope_bias(rec.gyr, longest.begin, longest.end).to_dict()
    bias["segment"] = longest.to_dict()
    assert bias == imu["gyroscope_bias"]

    rate_hz = mova.timing_report(rec).median_rate_hz
    for sensor in ("acc", "gyr"):
        per_axis = mova.allan_deviation_per_axis(getattr(rec, sensor), rate_hz)
        for axis, adev in zip("xyz", per_axis):
            assert adev.to_dict() == expected["allan"][f"{sensor}_{axis}"], (sensor, axis)
    # The CLI's own checks of the --allan input (allan_*) are not plausibility warnings.
    cli_codes = [c for c in warning_codes(expected["warnings"]) if not c.startswith("allan_")]
    assert cli_codes == warning_codes([w.to_dict() for w in mova.check_plausibility(rec)])


def test_plausibility_warnings_are_those_of_mova_info(tmp_path, simulated):
    # A gyroscope in deg/s stored as rad/s: the unit warning (and its option) in both.
    rec = mova.read_recording(simulated)
    wrong = mova._results.Recording(t_s=rec.t_s, acc=rec.acc, gyr=np.degrees(rec.gyr))
    path = tmp_path / "deg.csv"
    mova.write_recording_csv(path, wrong)
    expected = cli_json(tmp_path, "info", path)["warnings"]
    got = [w.to_dict() for w in mova.check_plausibility(mova.read_recording(path))]
    assert warning_codes(got) == warning_codes(expected) and got
    for g, e in zip(got, expected):
        # The CLI adds the flag that changes it; the message names --gyr-unit there.
        assert {k: v for k, v in g.items() if k != "message"} == {
            k: v for k, v in e.items() if k not in ("message", "flag")}
        assert "--gyr-unit" in e["message"] and "--gyr-unit" not in g["message"]


@pytest.mark.parametrize("settle", [[], [40.0]])
def test_estimate_frf_is_mova_frf(tmp_path, settle):
    rec_path = tmp_path / "balance.csv"
    cli = mova_cli()
    run = subprocess.run([str(cli), "simulate", "balance", "--seed", "3", "-o", str(rec_path)],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    table = tmp_path / "frf.csv"
    settle_flags = ["--settle-after", *map(str, settle)] if settle else []
    expected = cli_json(tmp_path, "frf", rec_path, "-o", table, "--skip", "20", *settle_flags)
    # frf's front-end keys: input, output (paths) and warnings (none here).
    assert expected.pop("input") == str(rec_path) and expected.pop("output") == str(table)
    assert expected.pop("warnings") == []

    rec = mova.read_recording(rec_path)
    columns = lambda *names: np.column_stack([rec.extra[n] for n in names])  # noqa: E731
    fs = rec.nominal_rate_hz
    f_hz = np.loadtxt(table, delimiter=",", skiprows=1, usecols=0)  # the excited lines it chose
    r = mova.estimate_frf(columns("d1_Nm", "d2_Nm"), columns("T1_Nm", "T2_Nm"),
                          columns("phi1_rad", "phi2_rad"), fs, f_hz, round(20.0 * fs), 20.0,
                          settle_after_s=settle)
    assert isinstance(r, mova._results.FrequencyResponse)
    assert r.to_dict() == expected
    # 80 s simulated, 20 s skipped: 3 periods of 20 s; the one starting at 40 s left out.
    assert r["segments"] == r.segments == expected["segments"] == (2 if settle else 3)
    # The magnitudes of the CLI's table come from the same H.
    mags = np.loadtxt(table, delimiter=",", skiprows=1, usecols=1)
    np.testing.assert_allclose(np.abs(r.H[:, 0, 0]), mags, rtol=1e-12)


def test_recording_to_pandas_has_the_csv_writers_columns(tmp_path, simulated):
    pandas = pytest.importorskip("pandas")
    rec = mova.read_recording(simulated)
    frame = rec.to_pandas()
    path = tmp_path / "copy.csv"
    mova.write_recording_csv(path, rec)
    header = path.read_text().splitlines()[0].split(",")
    assert frame.index.name == header[0] == "t_s"
    assert list(frame.columns) == header[1:]
    assert "acc_x_m_s2" in frame and "gyr_z_rad_s" in frame
    np.testing.assert_array_equal(frame["gyr_y_rad_s"].to_numpy(), rec.gyr[:, 1])
    np.testing.assert_array_equal(frame.index.to_numpy(), rec.t_s)
    # The file read back by pandas is the same table.
    back = pandas.read_csv(path, index_col="t_s", float_precision="round_trip")
    np.testing.assert_array_equal(back.to_numpy(), frame.to_numpy())


def test_recording_stays_a_namespace():
    rec = mova.read_recording(PHONE)
    import types
    assert isinstance(rec, types.SimpleNamespace)
    assert mova.crop(rec, 1.0, 2.0).t_s[0] >= 1.0
    assert isinstance(mova.split(rec)[0], mova.Recording)
    assert isinstance(mova.timing_report(rec), mova.Result)


def test_results_without_a_json_form_are_typed_dicts():
    care = mova.solve_care(-np.eye(2), np.eye(2), np.eye(2), np.eye(2))
    assert isinstance(care, mova._results.CareSolution) and isinstance(care, dict)
    # A = -I, B = Q = R = I: -2P - P^2 + I = 0, P = (sqrt(2) - 1) I (hand computation).
    np.testing.assert_allclose(care.P, (np.sqrt(2.0) - 1.0) * np.eye(2), rtol=1e-12)
    assert care.K is care["K"]
    with pytest.raises(NotImplementedError):
        care.to_dict()
    design = mova.design_multisine(frequencies=5, period_s=20.0)
    assert isinstance(design, mova._results.Multisine)
    assert mova.multisine_sample(design, np.zeros(1)).shape == (1, 1)


def test_frequency_response_to_pandas():
    pytest.importorskip("pandas")
    rng = np.random.default_rng(1)
    d = rng.normal(size=(400, 1))
    phi = d + 0.1 * rng.normal(size=(400, 1))
    r = mova.estimate_frf(d, -2.0 * phi, phi, 10.0, np.array([1.0, 2.0]), 100)
    frame = r.to_pandas()
    assert frame.index.name == "f_hz" and list(frame.columns) == ["H11", "condition"]
    # T = -2 phi exactly: H = 2 at every frequency (hand computation).
    np.testing.assert_allclose(frame["H11"].to_numpy(), 2.0, rtol=1e-12)
    np.testing.assert_array_equal(frame.index.to_numpy(), r.f_hz)
