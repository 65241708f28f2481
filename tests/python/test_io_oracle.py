"""mova's io functions against NumPy: resampling = numpy.interp, exact CSV round trip, errors."""
import gzip
import math
import types
from pathlib import Path

import numpy as np
import pytest

import mova

FIXTURES = Path(__file__).resolve().parent.parent / "io" / "data"


def irregular_recording(rng, n=400):
    # Phone-like jitter: dt = 10 ms ± 3 ms.
    t = np.cumsum(rng.uniform(0.007, 0.013, n))
    t -= t[0]
    acc = rng.normal(size=(n, 3)) + [0.0, 0.0, 9.81]
    gyr = rng.normal(scale=0.5, size=(n, 3))
    extra = rng.normal(size=n)
    extra[17] = np.nan  # occluded reference sample
    return t, acc, gyr, extra


def write_csv(path, t, acc, gyr, extra):
    header = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,ref"
    table = np.column_stack([t, acc, gyr, extra])
    np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.17g")


def test_resample_matches_numpy_interp(tmp_path):
    rng = np.random.default_rng(3)
    t, acc, gyr, extra = irregular_recording(rng)
    write_csv(tmp_path / "r.csv", t, acc, gyr, extra)
    rec = mova.read_recording(tmp_path / "r.csv")
    fs = mova.default_resample_rate_hz(rec.t_s)
    assert fs == round(1.0 / np.median(np.diff(t)))  # oracle: NumPy's median rate, rounded
    out = mova.resample(rec, fs)
    grid = t[0] + np.arange(len(out.t_s)) / fs
    assert grid[-1] <= t[-1] < grid[-1] + 1.0 / fs  # the grid covers the recording, no more
    np.testing.assert_allclose(out.t_s, grid, rtol=0, atol=1e-12)
    for axis in range(3):
        # Oracle: numpy.interp on the same samples.
        np.testing.assert_allclose(out.acc[:, axis], np.interp(grid, t, acc[:, axis]), rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.gyr[:, axis], np.interp(grid, t, gyr[:, axis]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.extra["ref"], np.interp(grid, t, extra), rtol=0, atol=1e-12)
    assert np.isnan(out.extra["ref"]).sum() == np.isnan(np.interp(grid, t, extra)).sum() > 0
    assert out.resampled and out.nominal_rate_hz == fs
    assert any("resampled" in note for note in out.notes)


def test_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(5)
    t, acc, gyr, extra = irregular_recording(rng, 100)
    write_csv(tmp_path / "in.csv", t, acc, gyr, extra)
    rec = mova.read_recording(tmp_path / "in.csv")
    assert rec.time_from_file is True  # the file has a t_s column
    mova.write_recording_csv(tmp_path / "out.csv", rec)
    back = mova.read_recording(tmp_path / "out.csv")
    assert np.array_equal(back.t_s, t)
    assert np.array_equal(back.acc, acc) and np.array_equal(back.gyr, gyr)
    assert np.array_equal(back.extra["ref"], extra, equal_nan=True)
    assert back.mag is None


def test_options_and_units(tmp_path):
    (tmp_path / "g.csv").write_text("AX,AY,AZ\n0,0,1\n0,0.5,1\n")
    rec = mova.read_recording(tmp_path / "g.csv", rename={"AX": "acc_x", "AY": "acc_y", "AZ": "acc_z"},
                              acc_unit="g", rate_hz=50.0)
    np.testing.assert_array_equal(rec.t_s, [0.0, 0.02])
    assert rec.acc[1, 1] == 0.5 * 9.80665  # standard gravity
    assert rec.time_from_file is False  # t = k / rate_hz: the file has no time column
    with pytest.raises(mova.Error, match="unknown option 'speed'"):
        mova.read_recording(tmp_path / "g.csv", speed=3)


def test_phyphox_fixture_interpolates_lines():
    rec = mova.read_recording(FIXTURES / "phyphox_comma")
    assert rec.format == "phyphox" and rec.acc.shape == (17, 3)
    # tests/io/data/README.md: gyr_x = 0.5 + 3 t, mag_z = -40 + 20 t.
    np.testing.assert_allclose(rec.gyr[:, 0], 0.5 + 3 * rec.t_s, atol=1e-8)
    np.testing.assert_allclose(rec.mag[:, 2], -40 + 20 * rec.t_s, atol=1e-8)


def test_errors_are_value_errors_with_location(tmp_path):
    assert issubclass(mova.Error, ValueError)
    path = tmp_path / "bad.csv"
    path.write_text("t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,1,2,3\n0.01,1,x,3\n")
    with pytest.raises(mova.Error) as info:
        mova.read_recording(path)
    message = str(info.value)
    assert f"{path}:3:3" in message and "non-numeric value 'x'" in message and "Fix:" in message
    with pytest.raises(ValueError):
        mova.resample(mova.read_recording(FIXTURES / "sensor_logger"), -1.0)
    assert math.isfinite(mova.default_resample_rate_hz(np.array([0.0, 0.01, 0.02])))


def test_phyphox_tab_quadratic_matches_numpy_interp():
    # Oracle: numpy.interp of the raw gyroscope / magnetometer files onto the accelerometer's
    # time stamps (tab separated, decimal comma; gyr_x and mag_z are quadratic in t, so a wrong
    # bracket would show).
    def load(name):
        text = (FIXTURES / "phyphox_tab" / name).read_text(encoding="utf-8").replace(",", ".")
        return np.loadtxt(text.splitlines()[1:], delimiter="\t")

    gyr, mag = load("Gyroscope.csv"), load("Magnetometer.csv")
    rec = mova.read_recording(FIXTURES / "phyphox_tab")
    assert rec.acc.shape == (17, 3)
    for axis in range(3):
        np.testing.assert_allclose(rec.gyr[:, axis], np.interp(rec.t_s, gyr[:, 0], gyr[:, 1 + axis]),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(rec.mag[:, axis], np.interp(rec.t_s, mag[:, 0], mag[:, 1 + axis]),
                                   rtol=0, atol=1e-12)
    # The interpolation error of 20 t^2 with samples 5 ms either side: 20 * 0.005^2 (README).
    np.testing.assert_allclose(rec.gyr[:, 0] - (0.5 + 3 * rec.t_s + 20 * rec.t_s**2), 5e-4, atol=1e-8)


def test_units_of_a_python_recording_must_be_stored_units(tmp_path):
    t = np.array([0.0, 0.01, 0.02])
    acc = np.zeros((3, 3))
    rec = types.SimpleNamespace(t_s=t, acc=acc, acc_unit="counts")
    mova.write_recording_csv(tmp_path / "c.csv", rec)
    assert (tmp_path / "c.csv").read_text().splitlines()[0] == "t_s,acc_x_counts,acc_y_counts,acc_z_counts"
    # "g" would have been taken as m/s² before: values 9.8 times too small, silently.
    with pytest.raises(mova.Error, match="acc_unit = 'g' is not a stored unit"):
        mova.write_recording_csv(tmp_path / "g.csv", types.SimpleNamespace(t_s=t, acc=acc, acc_unit="g"))
    with pytest.raises(mova.Error, match="mag_unit = 'nT'"):
        mova.write_recording_csv(tmp_path / "m.csv", types.SimpleNamespace(t_s=t, mag=acc, mag_unit="nT"))
    assert not (tmp_path / "g.csv").exists() and not (tmp_path / "m.csv").exists()


def test_extra_columns_need_one_value_per_time_stamp():
    t = np.array([0.0, 0.01, 0.02])
    rec = types.SimpleNamespace(t_s=t, acc=np.zeros((3, 3)), extra={"ref": np.zeros(2)})
    with pytest.raises(mova.Error, match=r"extra\['ref'\] has 2 values, len\(t_s\) = 3"):
        mova.resample(rec, 100.0)


def test_default_resample_rate_checks_the_time_stamps():
    with pytest.raises(mova.Error, match=r"decreasing time stamp \(0.005 s after 0.01 s\)"):
        mova.default_resample_rate_hz(np.array([0.0, 0.01, 0.005]))
    with pytest.raises(mova.Error, match="1 sample"):
        mova.default_resample_rate_hz(np.array([0.0]))
    # Oracle: 1 / median(diff) = 1 / 0.01 s.
    assert mova.default_resample_rate_hz(np.array([0.0, 0.01, 0.02, 0.035])) == 100.0


def test_resample_read_option(tmp_path):
    t = np.array([0.0, 0.013, 0.019, 0.032, 0.041, 0.05])
    acc = np.column_stack([2 * t, -t, np.full_like(t, 9.81)])
    write_csv(tmp_path / "r.csv", t, acc, np.zeros((6, 3)), np.zeros(6))
    rec = mova.read_recording(tmp_path / "r.csv", resample=True, rate_hz=200.0)
    grid = np.arange(11) / 200.0  # floor(0.05 s * 200 Hz) + 1 samples
    np.testing.assert_allclose(rec.t_s, grid, rtol=0, atol=1e-15)
    np.testing.assert_allclose(rec.acc[:, 0], np.interp(grid, t, acc[:, 0]), rtol=0, atol=1e-14)
    assert rec.resampled and rec.nominal_rate_hz == 200.0
    with pytest.raises(mova.Error, match="allowed"):
        mova.read_recording(tmp_path / "r.csv", resample=True, rate_hz=1e12)


def test_messages_name_the_python_keywords(tmp_path):
    # The library names its options by member (ReadOptions::rate_hz); Python users set them by
    # keyword, so the message must say rate_hz and rename, not the C++ member or a CLI flag.
    path = tmp_path / "no_time.csv"
    path.write_text("acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,0,9.8\n0,0,9.8\n")
    with pytest.raises(mova.Error) as info:
        mova.read_recording(path)
    message = str(info.value)
    assert "no time column" in message
    assert "(rename)" in message and "(rate_hz)" in message, message
    assert "ReadOptions::" not in message and "--" not in message, message
    with pytest.raises(mova.Error, match=r"the sampling rate \(rate_hz\) must be finite"):
        mova.read_recording(path, rate_hz=float("nan"))


def test_read_limits_are_keywords(tmp_path):
    path = tmp_path / "long.csv"
    path.write_text("t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,0,0,9.8\n0.01," + "7" * 100 + ",0,9.8\n")
    with pytest.raises(mova.Error, match=r"a cell of 100 bytes.*\(max_cell_bytes\)"):
        mova.read_recording(path, max_cell_bytes=64)
    gz = tmp_path / "r.csv.gz"
    with gzip.open(gz, "wt") as out:
        out.write("t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n" + "".join(f"{k / 100},0,0,9.8\n" for k in range(100)))
    assert mova.read_recording(gz).acc.shape == (100, 3)
    with pytest.raises(mova.Error, match=r"inflates to more than 100 bytes \(the limit, max_decompressed_bytes\)"):
        mova.read_recording(gz, max_decompressed_bytes=100)
