"""Per-sensor gaps of a phone export against NumPy: inside its own contiguous runs each sensor is
numpy.interp of its samples onto the accelerometer's time stamps; inside its gaps it is NaN,
where numpy.interp would have bridged the gap."""
import types

import numpy as np
import pytest

import mova


def write_logger_file(path, t, xyz):
    # Sensor Logger's CSV layout: time [ns since the epoch], seconds_elapsed, z, y, x.
    ns = 1_700_000_000_000_000_000 + np.round(t * 1e9).astype(np.int64)
    with open(path, "w") as f:
        f.write("time,seconds_elapsed,z,y,x\n")
        for k in range(len(t)):
            f.write(f"{ns[k]},{t[k]:.9f},{xyz[k, 2]!r},{xyz[k, 1]!r},{xyz[k, 0]!r}\n")


@pytest.fixture
def gapped_export(tmp_path):
    rng = np.random.default_rng(7)
    t_acc = np.arange(0, 2001) / 100.0  # 20 s at 100 Hz
    # The gyroscope runs on its own clock (offset 3 ms, jitter) and stops from 6 to 11 s.
    t_gyr = np.arange(0, 1990) / 99.5 + 0.003 + rng.uniform(0, 1e-3, 1990)
    t_gyr = np.round(t_gyr[(t_gyr < 6.0) | (t_gyr > 11.0)], 9)  # as written, to the ns
    acc = rng.normal(size=(t_acc.size, 3)) + [0, 0, 9.81]
    gyr = np.column_stack([np.sin(3 * t_gyr), np.cos(2 * t_gyr), 0.1 * t_gyr])
    folder = tmp_path / "export"
    folder.mkdir()
    write_logger_file(folder / "TotalAcceleration.csv", t_acc, acc)
    write_logger_file(folder / "Gyroscope.csv", t_gyr, gyr)
    return folder, t_acc, t_gyr, gyr


def test_no_sensor_is_interpolated_across_its_own_gap(gapped_export):
    folder, _, t_gyr, gyr = gapped_export
    with pytest.raises(mova.Error, match="Gyroscope.csv"):
        mova.read_recording(folder)
    rec = mova.read_recording(folder, allow_gaps=True)
    last_before = t_gyr[t_gyr < 6.0][-1]
    first_after = t_gyr[t_gyr > 11.0][0]
    inside = (rec.t_s > last_before) & (rec.t_s < first_after)
    assert np.isnan(rec.gyr[inside]).all()
    assert np.isfinite(rec.gyr[~inside]).all()
    for axis in range(3):
        expected = np.interp(rec.t_s[~inside], t_gyr, gyr[:, axis])
        np.testing.assert_allclose(rec.gyr[~inside, axis], expected, rtol=0, atol=1e-12)

    timing = mova.timing_report(rec)
    assert [s["sensor"] for s in timing["streams"]] == ["acc", "gyr"]
    assert timing["streams"][0]["gaps"] == []
    (gap,) = timing["streams"][1]["gaps"]
    assert gap["begin_s"] == pytest.approx(last_before, abs=1e-9)
    assert gap["end_s"] == pytest.approx(first_after, abs=1e-9)

    complete = mova.drop_incomplete_samples(rec)
    np.testing.assert_array_equal(complete.t_s, rec.t_s[~inside])
    pieces = mova.split(rec)
    assert len(pieces) == 2
    assert pieces[0].t_s[-1] < 6.0 < 11.0 < pieces[1].t_s[0]
    assert sum(p.t_s.size for p in pieces) == complete.t_s.size


def test_a_crop_without_the_gap_reads_without_allow_gaps(gapped_export):
    folder, t_acc, _, _ = gapped_export
    rec = mova.read_recording(folder, from_s=12.0, to_s=19.0)
    expected = t_acc[(t_acc >= 12.0) & (t_acc <= 19.0)]
    np.testing.assert_allclose(rec.t_s, expected, atol=1e-9)
    assert np.isfinite(rec.gyr).all()
    cropped = mova.crop(mova.read_recording(folder, allow_gaps=True), 1.0, 2.0)
    assert cropped.t_s[0] == pytest.approx(1.0) and cropped.t_s[-1] == pytest.approx(2.0)


def test_read_options_object_and_keywords(tmp_path):
    t = np.arange(0.0, 4.0, 0.01)
    path = tmp_path / "rec.csv"
    mova.write_recording_csv(path, mova.Recording(t_s=t, acc=np.column_stack([t, t, t])))
    options = mova.ReadOptions(from_s=1.0, to_s=3.0)
    # The keyword changes a copy of options; options itself stays as it was.
    both = mova.read_recording(path, options=options, to_s=2.0)
    assert options.to_s == 3.0
    keywords = mova.read_recording(path, from_s=1.0, to_s=2.0)
    np.testing.assert_array_equal(both.t_s, keywords.t_s)
    assert both.t_s[0] == pytest.approx(1.0) and both.t_s[-1] == pytest.approx(2.0)
    np.testing.assert_array_equal(mova.read_recording(path, options=options).t_s,
                                  t[(t >= 1.0) & (t <= 3.0)])
    assert mova.ReadOptions(**options.to_dict()) == options


def test_the_first_sensor_is_the_recordings_own_arrays(tmp_path):
    # What a user assigns to rec.acc / rec.gyr / rec.mag is what gets analysed and written, as
    # for a plain namespace with the same arrays (before, a hidden copy in imus[0] was used).
    sim = mova.simulate("random-motion", seed=2, duration_s=20.0)
    path = tmp_path / "motion.csv"
    mova.write_recording_csv(path, sim["recording"])
    rec = mova.read_recording(path)
    raw = mova.estimate_orientation(rec)
    rec.acc = mova.apply_calibration(rec.acc, np.diag([1.05, 0.95, 1.0]), [0.3, -0.2, 0.1])
    plain = types.SimpleNamespace(t_s=rec.t_s, acc=rec.acc, gyr=rec.gyr, mag=rec.mag)
    edited = mova.estimate_orientation(rec)
    assert np.array_equal(edited.q_ns, mova.estimate_orientation(plain).q_ns)
    assert np.abs(edited.q_ns - raw.q_ns).max() > 1e-3  # the calibration changed the answer
    rec.mag = None
    assert mova.estimate_orientation(rec).magnetometer == "none"
    out = tmp_path / "edited.csv"
    mova.write_recording_csv(out, rec)
    again = mova.read_recording(out)
    assert again.mag is None and np.allclose(again.acc, rec.acc, rtol=1e-12, atol=0)
    pytest.importorskip("pandas")
    assert np.array_equal(rec.to_pandas()["acc_x_m_s2"].to_numpy(), rec.acc[:, 0])
