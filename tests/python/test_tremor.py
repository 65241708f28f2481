"""Tremor (Paper IV) from Python: the spectra against SciPy to 1e-10 (scipy_tremor_spectrum() is
the reference call), on a synthetic tremor and on a real CloudUPDRS phone recording; and the
analysis' handling of an accelerometer-only recording."""
import os
import pathlib
import types

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

import mova
from oracle_support import RTOL, assert_close

DATA = pathlib.Path(os.environ.get(
    "MOVA_DATA_DIR", pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data"))
CLOUDUPDRS = DATA / "tremor" / "cloudupdrs"


def scipy_tremor_spectrum(x, fs, band=(3.0, 12.0)):
    """The thesis' MATLAB pwelch conventions (docs/tremor.md, step 2) written with SciPy."""
    window = int(round(2 * fs))
    nfft = max(256, 1 << (window - 1).bit_length())
    x = scipy.signal.detrend(x, type="linear")
    f, p = scipy.signal.welch(x, fs, window=scipy.signal.windows.hamming(window, sym=True),
                              noverlap=int(round(fs)), nfft=nfft, detrend=False,
                              scaling="density")
    mask = (f >= band[0]) & (f <= band[1])
    power = np.trapz(p[mask], f[mask])
    dominant = f[mask][np.argmax(p[mask])]
    return f, p, power, dominant


def check_against_scipy(result, signals, fs, band=(3.0, 12.0)):
    for name, x in signals.items():
        f, p, power, dominant = scipy_tremor_spectrum(x, fs, band)
        axis = result[name]
        assert_close(axis["f_hz"], f)
        assert_close(axis["psd"], p)
        assert abs(axis["power"] - power) <= RTOL * abs(power)
        assert axis["dominant_frequency_hz"] == dominant


@pytest.mark.parametrize("fs", [100.0, 50.0, 200.0])
def test_spectra_match_scipy_on_a_synthetic_tremor(fs):
    rng = np.random.default_rng(4)
    n = int(30 * fs) + 7
    t = np.arange(n) / fs
    acc = np.column_stack([0.4 * np.sin(2 * np.pi * 5.9 * t) + 0.1 * t + 0.05 * rng.standard_normal(n),
                           0.2 * np.sin(2 * np.pi * 4.3 * t + 1) + 9.81 + 0.05 * rng.standard_normal(n),
                           0.05 * rng.standard_normal(n) + 0.3 * t**2 / t[-1]])
    gyr = 0.3 * np.roll(acc, 1, axis=1) + 0.01 * rng.standard_normal((n, 3))
    result = mova.tremor_spectra(acc, fs, gyr=gyr, band=(3.0, 12.0))
    signals = {f"{s}_{a}": m[:, i] for s, m in (("acc", acc), ("gyr", gyr))
               for i, a in enumerate("xyz")}
    check_against_scipy(result, signals, fs)
    # The 5.9 Hz component dominates acc_x: the bin nearest to it (0.39 Hz bins at 100 Hz).
    assert abs(result["acc_x"]["dominant_frequency_hz"] - 5.9) <= fs / 256 / 2 + 1e-12


def test_band_is_an_option():
    fs = 100.0
    t = np.arange(3000) / fs
    acc = np.column_stack([np.sin(2 * np.pi * 2.0 * t), np.sin(2 * np.pi * 9 * t), (t - 10) ** 2])
    result = mova.tremor_spectra(acc, fs, band=(1.0, 4.0))
    check_against_scipy(result, {f"acc_{a}": acc[:, i] for i, a in enumerate("xyz")}, fs,
                        (1.0, 4.0))
    assert "gyr_x" not in result
    with pytest.raises(ValueError, match="band"):
        mova.tremor_spectra(acc, fs, band=(12.0, 3.0))
    with pytest.raises(ValueError, match="Nyquist"):
        mova.tremor_spectra(acc, fs, band=(3.0, 60.0))


def test_nan_is_refused_with_its_axis_and_sample():
    acc = np.ones((1000, 3))
    acc[417, 1] = np.nan
    with pytest.raises(ValueError, match=r"acc_y.*417|417.*acc_y"):
        mova.tremor_spectra(acc, 100.0)


@pytest.mark.skipif(not CLOUDUPDRS.exists(), reason=f"shared data not found ({CLOUDUPDRS}); "
                    "set MOVA_DATA_DIR to the shared/data folder")
def test_cloudupdrs_recording_is_resampled_and_matches_scipy():
    path = CLOUDUPDRS / "cloudupdrs_2458_rest_tremor_amplitude_right_hand.csv"
    rec = mova.read_recording(str(path))
    result = mova.analyse_tremor(rec)
    # Irregular stamps (dt 3-19 ms): resampled onto the median rate, 100 Hz, by numpy.interp.
    assert result["resampled_hz"] == 100.0
    assert any(w["code"] == "resampled" and "resampled onto 100 Hz" in w["message"]
               for w in result["warnings"])
    t = rec.t_s
    grid = t[0] + np.arange(int(np.floor((t[-1] - t[0]) * 100.0 + 1e-9)) + 1) / 100.0
    signals = {f"acc_{a}": np.interp(grid, t, rec.acc[:, i]) for i, a in enumerate("xyz")}
    check_against_scipy(result["spectral"], signals, 100.0)
    # Accelerometer only: no time domain, and a warning that says why.
    assert result["time_domain"] is False
    assert result["all"] is None
    assert any(w["code"] == "no_gyroscope" and "no gyroscope" in w["message"]
               for w in result["warnings"])
    assert result["postural"] is None


def scipy_tremor_displacement(acc_n, fs, band=(3.0, 12.0), order=8, drift_hz=1.0, drift_order=4):
    """The held phone's displacement chain (tremor/postural.hpp) written with SciPy."""
    band_sos = np.vstack([scipy.signal.butter(order, band[0], "high", fs=fs, output="sos"),
                          scipy.signal.butter(order, band[1], "low", fs=fs, output="sos")])
    drift = scipy.signal.butter(drift_order, drift_hz, "high", fs=fs, output="sos")
    x = scipy.signal.sosfiltfilt(band_sos, scipy.signal.detrend(acc_n, axis=0), axis=0)
    for _ in range(2):
        x = scipy.integrate.cumulative_trapezoid(x, dx=1.0 / fs, axis=0, initial=0)
        x = scipy.signal.sosfiltfilt(drift, scipy.signal.detrend(x, axis=0), axis=0)
    return x


@pytest.mark.parametrize("fs,band", [(100.0, (3.0, 12.0)), (200.0, (4.0, 10.0))])
def test_tremor_displacement_matches_scipy(fs, band):
    rng = np.random.default_rng(7)
    n = int(30 * fs)
    t = np.arange(n) / fs
    acc = rng.normal(0.0, 0.3, (n, 3)) + np.outer(np.sin(2 * np.pi * 5.3 * t), [1.0, -0.4, 0.2])
    acc += np.outer(0.2 * np.sin(2 * np.pi * 0.2 * t), [0.3, 1.0, 0.0])  # slow voluntary part
    ours = mova.tremor_displacement(acc, fs, band=band)
    assert_close(ours, scipy_tremor_displacement(acc, fs, band), rtol=1e-9)


def test_held_phone_gives_the_postural_amplitude_and_says_why_there_is_no_severity():
    sim = mova.simulate("held-phone", seed=3)
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])
    result = mova.analyse_tremor(rec)
    assert result["time_domain"] is False
    assert any(w["code"] == "no_cycles" for w in result["warnings"])
    postural = result["postural"]
    # Simulator truth: a 1 mm peak sinusoid at 5 Hz along a fixed direction.
    truth = np.column_stack([sim["extra_truth"][f"true_tremor_{a}_m"] for a in "xyz"])
    peak_mm = 1e3 * np.sqrt(2.0) * np.sqrt(np.mean(np.sum(truth ** 2, axis=1)))
    assert peak_mm == pytest.approx(1.0, rel=1e-3)
    assert postural["amplitude_mm"] == pytest.approx(peak_mm, rel=0.1)
    assert postural["frequency_hz"] == pytest.approx(5.0, abs=0.2)
    assert len(postural["windows"]) == 6


@pytest.fixture(scope="module")
def phone_task():
    sim = mova.simulate("phone-to-ear", seed=3)
    return types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])


def test_options_are_keywords_with_the_cpp_member_names(phone_task):
    # The CLI-style keywords and the TremorOptions members give the same analysis.
    by_alias = mova.analyse_tremor(phone_task, bootstrap=50, state_radius_mm=0.6, rate_hz=100)
    options = mova.TremorOptions(bootstrap={"resamples": 50}, markov={"state_radius_m": 6e-4},
                                 resample_rate_hz=100.0)
    by_member = mova.analyse_tremor(phone_task, options=options)
    assert by_alias.to_dict() == by_member.to_dict()
    assert by_member.all.state_radius_mm == 0.6
    # keywords override options, on a copy: `options` itself is unchanged
    narrow = mova.analyse_tremor(phone_task, options=options, bootstrap={"level": 0.5})
    assert options.bootstrap.level == 0.95
    # A 50 % interval lies inside the 95 % one (same resamples, same seed).
    lo50, hi50 = narrow.all.d_mean_mm_ci
    lo95, hi95 = by_member.all.d_mean_mm_ci
    assert lo95 <= lo50 < hi50 <= hi95 and (hi50 - lo50) < 0.8 * (hi95 - lo95)
    # ... and says so (the JSON and the report had 95 % whatever the level)
    assert narrow.to_dict()["ci_level"] == 0.5 and by_member.to_dict()["ci_level"] == 0.95
    assert "50% intervals" in narrow.report and "95% intervals" in by_member.report
    # options classes: repr, ==, copy, pickle
    import copy
    import pickle
    o = mova.TremorOptions(hands=["right", "left"], cycle_ranges=[(1.0, 2.0)])
    assert pickle.loads(pickle.dumps(o)) == o and copy.deepcopy(o) == o
    assert o.hands == ["right", "left"] and o.cycle_ranges == [(1.0, 2.0)]
    assert "hands=['right', 'left']" in repr(o)


def test_spectra_only_gives_the_same_spectra_and_no_time_domain(phone_task):
    # TremorOptions.spectra_only stops after the spectra: the same numbers as the whole
    # analysis (the same code), no cycle, no severity, and a warning that says so.
    whole = mova.analyse_tremor(phone_task, bootstrap=50).to_dict()
    only = mova.analyse_tremor(phone_task, spectra_only=True).to_dict()
    assert only["spectral"] == whole["spectral"]
    assert only["cycles"] == [] and only["d_mean_mm"] is None and only["postural"] is None
    assert [w["code"] for w in only["warnings"]] == ["spectra_only"]


def test_typed_result_and_its_table(phone_task):
    r = mova.analyse_tremor(phone_task, bootstrap=30, hands="right,left")
    assert isinstance(r, dict) and r.hands["right"].d_mean_mm == r["hands"]["right"]["d_mean_mm"]
    with pytest.raises(AttributeError, match="fields: spectral"):
        r.nope
    pd = pytest.importorskip("pandas")
    table = r.to_pandas()
    assert isinstance(table, pd.DataFrame) and list(table.index) == ["right", "left", "all"]
    for hand in ("right", "left"):
        row = table.loc[hand]
        assert row.d_mean_mm == r.hands[hand].d_mean_mm
        assert row.d_mean_mm_low == r.hands[hand].d_mean_mm_ci[0]
        assert row.cycles == 3  # the simulator's three cycles per hand
    spectra = r.spectral.to_pandas()
    np.testing.assert_array_equal(spectra["acc_x_psd"].to_numpy(), r.spectral["acc_x"]["psd"])


@pytest.mark.parametrize("call, message", [
    (lambda rec: mova.analyse_tremor(rec, foo=1), r"unknown option 'foo' of TremorOptions; "
     r"valid: spectral, .*postural_speed_m_s; and, as mova tremor's flags: band"),
    (lambda rec: mova.analyse_tremor(rec, markov={"nope": 1}),
     r"unknown option 'nope' of MarkovOptions; valid: state_radius_m"),
    (lambda rec: mova.analyse_tremor(rec, bootstrap="x"), r"TremorOptions.bootstrap must be"),
    (lambda rec: mova.analyse_tremor(rec, state_radius_mm="x"), r"state_radius_mm must be a num"),
    (lambda rec: mova.analyse_tremor(rec, band=(3,)), r"band must be \(low_hz, high_hz\)"),
    (lambda rec: mova.analyse_tremor(rec, hands="middle"), r"unknown hand 'middle'"),
    (lambda rec: mova.analyse_tremor(rec, voluntary="kalman"), r"kalman"),
    (lambda rec: mova.analyse_tremor(types.SimpleNamespace(t_s=rec.t_s, acc=rec.acc[:, :2],
                                                           gyr=rec.gyr)), r"acc must be an N×3"),
    (lambda rec: mova.tremor_spectra(np.ones((100, 2), dtype=np.int64), 100.0),
     r"acc must be an \(N, 3\) array .*got shape \(100, 2\)"),
    (lambda rec: mova.tremor_spectra("abc", 100.0), r"acc must be .* got a str"),
    (lambda rec: mova.tremor_spectra(rec.acc, 100.0, gyr=rec.gyr[:, 0]), r"gyr must be"),
    (lambda rec: mova.tremor_displacement(np.ones((100, 3)), 100.0, bogus=2),
     r"unknown option 'bogus' of PosturalOptions"),
])
def test_bad_input_is_a_mova_error_with_python_names(phone_task, call, message):
    with pytest.raises(mova.Error, match=message):
        call(phone_task)


def test_nan_in_a_recording_names_the_column_and_sample(phone_task):
    acc = phone_task.acc.copy()
    acc[100, 1] = np.nan
    with pytest.raises(mova.Error, match=r"acc_y.*100"):
        mova.analyse_tremor(types.SimpleNamespace(t_s=phone_task.t_s, acc=acc, gyr=phone_task.gyr))
