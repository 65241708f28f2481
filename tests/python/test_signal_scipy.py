"""Oracle tests of the signal area: mova against SciPy/NumPy to 1e-10.

Comparisons are relative to the max-norm of the reference (|a - b|_inf <= 1e-10 |b|_inf) since
detrended signals, derivatives and spectra have elements near zero where an element-wise
relative error is meaningless.
"""
import numpy as np
import pytest
import scipy.integrate
import scipy.signal

import mova
from oracle_support import RTOL, assert_close



@pytest.fixture(scope="module")
def rng():
    return np.random.default_rng(20240607)


def tremor_like(rng, n, fs):
    """A 5.3 Hz tremor on a slow drift with white noise (the kind of signal of thesis 8.3)."""
    t = np.arange(n) / fs
    return (0.8 * np.sin(2 * np.pi * 5.3 * t) + 0.3 * t + 0.05 * t**2
            + 0.2 * rng.standard_normal(n) + 1.5)


@pytest.mark.parametrize("kind", ["constant", "linear"])
def test_detrend_matches_scipy(rng, kind):
    x = tremor_like(rng, 1234, 100.0)
    assert_close(mova.detrend(x, kind), scipy.signal.detrend(x, type=kind))


def test_detrend_breakpoints_and_columns_match_scipy(rng):
    x = tremor_like(rng, 1000, 100.0)
    bp = [250, 600, 601]
    assert_close(mova.detrend(x, "linear", bp), scipy.signal.detrend(x, type="linear", bp=bp))
    m = rng.standard_normal((500, 3)) + np.arange(500)[:, None] * [0.1, -0.2, 0.3]
    assert_close(mova.detrend(m, "linear"), scipy.signal.detrend(m, axis=0, type="linear"))


@pytest.mark.parametrize("edge_order", [1, 2])
def test_gradient_uniform_matches_numpy(rng, edge_order):
    x = tremor_like(rng, 777, 100.0)
    assert_close(mova.gradient(x, 0.01, edge_order), np.gradient(x, 0.01, edge_order=edge_order))


@pytest.mark.parametrize("edge_order", [1, 2])
def test_gradient_nonuniform_matches_numpy(rng, edge_order):
    t = np.cumsum(0.01 + 0.004 * rng.random(600))
    x = np.sin(2 * np.pi * 3 * t) + 0.1 * rng.standard_normal(t.size)
    assert_close(mova.gradient_nonuniform(x, t, edge_order),
                 np.gradient(x, t, edge_order=edge_order))


def test_central_difference_matches_numpy_gradient(rng):
    w = rng.standard_normal((400, 3))
    assert_close(mova.central_difference(w, 0.005), np.gradient(w, 0.005, axis=0))


def test_cumulative_trapezoid_and_trapz_match_scipy(rng):
    x = tremor_like(rng, 999, 100.0)
    assert_close(mova.cumulative_trapezoid(x, 0.01),
                 scipy.integrate.cumulative_trapezoid(x, dx=0.01, initial=0))
    t = np.cumsum(rng.random(300))
    y = rng.standard_normal(300)
    assert mova.trapezoid(y, t) == pytest.approx(np.trapz(y, t), rel=RTOL)


def test_double_integrate_matches_recursion_and_closed_form(rng):
    # Reference: the thesis' recursion (8.5)-(8.6) written out in NumPy, and the closed form
    # p(k) = T^2 sum_{j<k} (k - j - 1/2) a(j) that it telescopes to.
    dt = 0.01
    a = rng.standard_normal((500, 3))
    v_ref = np.vstack([np.zeros((1, 3)), dt * np.cumsum(a[:-1], axis=0)])
    k = np.arange(500)
    weights = np.where(k[:, None] > k[None, :], k[:, None] - k[None, :] - 0.5, 0.0)
    p_ref = dt**2 * weights @ a
    v, p = mova.double_integrate(a, dt)
    assert_close(v, v_ref)
    assert_close(p, p_ref)


@pytest.mark.parametrize("window,order,deriv", [(101, 3, 0), (101, 3, 1), (101, 3, 2),
                                                (7, 2, 0), (31, 5, 3), (5, 4, 0), (1, 0, 0),
                                                (3, 0, 0), (41, 4, 2)])
def test_savgol_interp_matches_scipy(rng, window, order, deriv):
    x = tremor_like(rng, 1500, 100.0)
    expected = scipy.signal.savgol_filter(x, window, order, deriv=deriv, delta=0.01,
                                          mode="interp")
    actual = mova.savgol_filter(x, window, order, deriv, 0.01, "interp")
    assert_close(actual, expected)


def exact_savgol_coeffs(window, order, deriv, delta):
    """savgol coefficients (use='dot') in exact rational arithmetic: the normal equations of the
    centred least-squares polynomial fit, solved by Gauss-Jordan elimination on Fractions."""
    from fractions import Fraction

    h = window // 2
    rows = [[Fraction(j - h) ** k for k in range(order + 1)] for j in range(window)]
    n = order + 1
    aug = [[sum(r[a] * r[b] for r in rows) for b in range(n)] + [Fraction(int(a == deriv))]
           for a in range(n)]
    for i in range(n):
        pivot = aug[i][i]
        aug[i] = [v / pivot for v in aug[i]]
        for r in range(n):
            if r != i:
                aug[r] = [v - aug[r][i] * w for v, w in zip(aug[r], aug[i])]
    z = [aug[r][n] for r in range(n)]
    fact = 1
    for m in range(2, deriv + 1):
        fact *= m
    return np.array([float(fact * sum(r[k] * z[k] for k in range(n))) for r in rows]) / delta**deriv


def test_savgol_high_order_against_exact_coefficients(rng):
    # For window 51, order 10, deriv 1, SciPy's own coefficients (lstsq on an unscaled
    # Vandermonde) are off by ~4e-9 relative; mova's (fit in u in [-1, 1]) agree with exact
    # rational arithmetic to ~1e-13. So: mova vs exact at 1e-11, mova vs SciPy at 1e-7.
    window, order, deriv, delta = 51, 10, 1, 0.01
    impulse = np.zeros(200)
    impulse[100] = 1.0
    y = mova.savgol_filter(impulse, window, order, deriv, delta)
    h = window // 2
    ours = y[100 + h:100 - h - 1:-1]  # y[k] = c[100 - k + h]
    assert_close(ours, exact_savgol_coeffs(window, order, deriv, delta), rtol=1e-11)
    x = tremor_like(rng, 1500, 100.0)
    assert_close(mova.savgol_filter(x, window, order, deriv, delta),
                 scipy.signal.savgol_filter(x, window, order, deriv=deriv, delta=delta),
                 rtol=1e-7)


@pytest.mark.parametrize("mode", ["mirror", "nearest", "constant", "wrap"])
def test_savgol_padded_modes_match_scipy(rng, mode):
    x = tremor_like(rng, 300, 100.0)
    assert_close(mova.savgol_filter(x, 21, 3, 1, 0.01, mode),
                 scipy.signal.savgol_filter(x, 21, 3, deriv=1, delta=0.01, mode=mode))
    short = x[:8]  # shorter than the window: the extension wraps around several times
    assert_close(mova.savgol_filter(short, 11, 2, 0, 1.0, mode),
                 scipy.signal.savgol_filter(short, 11, 2, mode=mode))


def test_savgol_columns_and_errors(rng):
    m = rng.standard_normal((400, 3))
    assert_close(mova.savgol_filter(m, 25, 3), scipy.signal.savgol_filter(m, 25, 3, axis=0))
    with pytest.raises(mova.Error, match="window_length"):
        mova.savgol_filter(m[:10, 0], 25, 3)
    with pytest.raises(mova.Error, match="polyorder"):
        mova.savgol_filter(m[:, 0], 5, 5)


@pytest.mark.parametrize("fs", [100.0, 50.0, 128.0])
def test_welch_thesis_convention_matches_scipy(rng, fs):
    # The thesis' convention (docs/tremor.md, step 2): linear detrend of the whole signal,
    # symmetric Hamming of 2 s, 50 % overlap, nfft = max(256, next pow2), no per-segment
    # detrending, density.
    x = tremor_like(rng, int(60 * fs), fs)
    nper = round(2 * fs)
    nfft = max(256, 1 << (nper - 1).bit_length())
    xd = scipy.signal.detrend(x, type="linear")
    f_ref, p_ref = scipy.signal.welch(xd, fs, window=scipy.signal.windows.hamming(nper, sym=True),
                                      noverlap=round(fs), nfft=nfft, detrend=False,
                                      scaling="density")
    f, p = mova.welch(x, fs, signal_detrend="linear")
    assert_close(f, f_ref)
    assert_close(p, p_ref)
    mask = (f_ref >= 3) & (f_ref <= 12)
    assert mova.band_power(f, p, 3.0, 12.0) == pytest.approx(np.trapz(p_ref[mask], f_ref[mask]),
                                                            rel=RTOL)
    assert mova.dominant_frequency(f, p, 3.0, 12.0) == f_ref[mask][np.argmax(p_ref[mask])]


def test_welch_scipy_defaults_matches_scipy(rng):
    x = tremor_like(rng, 5000, 100.0)
    f_ref, p_ref = scipy.signal.welch(x, 100.0)  # hann periodic, nperseg 256, detrend constant
    f, p = mova.welch(x, 100.0, window="hann", nperseg=256, nfft=256, detrend="constant")
    assert_close(f, f_ref)
    assert_close(p, p_ref)


@pytest.mark.parametrize("scaling", ["density", "spectrum"])
def test_welch_options_match_scipy(rng, scaling):
    x = tremor_like(rng, 3001, 100.0)
    f_ref, p_ref = scipy.signal.welch(x, 100.0, window="hamming", nperseg=151, noverlap=37,
                                      nfft=301, detrend="linear", scaling=scaling)
    f, p = mova.welch(x, 100.0, window="hamming", nperseg=151, overlap=0.25, nfft=301,
                      detrend="linear", scaling=scaling)
    assert_close(f, f_ref)
    assert_close(p, p_ref)


def test_csd_matches_scipy(rng):
    x = tremor_like(rng, 4000, 100.0)
    y = scipy.signal.lfilter([0.2, 0.3], [1.0, -0.6], x) + 0.1 * rng.standard_normal(x.size)
    nper = 200
    f_ref, s_ref = scipy.signal.csd(x, y, 100.0, window=scipy.signal.windows.hamming(nper),
                                    noverlap=100, nfft=256, detrend=False)
    f, s = mova.csd(x, y, 100.0)
    assert_close(f, f_ref)
    assert_close(s, s_ref)
    f_ref, s_ref = scipy.signal.csd(x, y, 100.0)
    f, s = mova.csd(x, y, 100.0, window="hann", nperseg=256, nfft=256, detrend="constant")
    assert_close(s, s_ref)


def test_windows_match_scipy():
    for n in (1, 2, 7, 200):
        assert_close(mova.make_window("hamming_symmetric", n), scipy.signal.windows.hamming(n))
        assert_close(mova.make_window("hamming", n), scipy.signal.get_window("hamming", n))
        assert_close(mova.make_window("hann_symmetric", n), scipy.signal.windows.hann(n))
        assert_close(mova.make_window("hann", n), scipy.signal.get_window("hann", n))


def test_welch_short_signal_is_a_clear_error():
    with pytest.raises(mova.Error, match="shorter than one Welch segment"):
        mova.welch(np.zeros(150), 100.0)


BUTTER_CASES = [(order, fc, fs, high)
                for order in range(1, 9)
                for fc, fs in [(2.0, 100.0), (0.3, 50.0), (12.5, 128.0), (45.0, 100.0)]
                for high in (False, True)]


@pytest.mark.parametrize("order,fc,fs,high", BUTTER_CASES)
def test_butterworth_sos_matches_scipy(order, fc, fs, high):
    ref = scipy.signal.butter(order, fc, btype="high" if high else "low", fs=fs, output="sos")
    sos = mova.butterworth(order, fc, fs, high)
    # Same sections in the same order, the gain in the first one.
    assert_close(sos, ref, rtol=1e-12)


@pytest.mark.parametrize("order,fc,fs,high", BUTTER_CASES)
def test_sosfiltfilt_matches_scipy(rng, order, fc, fs, high):
    sos = scipy.signal.butter(order, fc, btype="high" if high else "low", fs=fs, output="sos")
    x = tremor_like(rng, 1500, fs)
    assert_close(mova.sosfiltfilt(sos, x), scipy.signal.sosfiltfilt(sos, x))
    m = np.column_stack([x, rng.standard_normal(1500), x[::-1] * 3.0 - 2.0])
    assert_close(mova.sosfiltfilt(sos, m), scipy.signal.sosfiltfilt(sos, m, axis=0))
    # mova's own design through mova's filter, against SciPy end to end.
    ours = mova.sosfiltfilt(mova.butterworth(order, fc, fs, high), m)
    assert_close(ours, scipy.signal.sosfiltfilt(sos, m, axis=0))


@pytest.mark.parametrize("order", range(1, 11))
def test_sosfiltfilt_at_minimum_length_matches_scipy(rng, order):
    sos = scipy.signal.butter(order, 2.0, fs=100.0, output="sos")
    n_sections = sos.shape[0]
    padlen = 3 * (2 * n_sections + 1 - min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum()))
    for n in (padlen + 1, padlen + 2, padlen + 7):
        x = rng.standard_normal((n, 3))
        assert_close(mova.sosfiltfilt(sos, x), scipy.signal.sosfiltfilt(sos, x, axis=0))
        assert_close(mova.sosfiltfilt(sos, x[:, 1]), scipy.signal.sosfiltfilt(sos, x[:, 1]))
    with pytest.raises(ValueError):
        scipy.signal.sosfiltfilt(sos, np.zeros(padlen))
    with pytest.raises(mova.Error, match=f"at least {padlen + 1}"):
        mova.sosfiltfilt(sos, np.zeros(padlen))


def test_tremor_lowpass_matches_scipy(rng):
    # The tremor pipeline's voluntary-movement low-pass: order 4 at 2 Hz, 100 Hz, N x 3.
    sos = mova.butterworth(4, 2.0, 100.0)
    assert_close(sos, scipy.signal.butter(4, 2.0, fs=100.0, output="sos"), rtol=1e-13)
    assert sos.flags.c_contiguous  # usable by scipy.signal.sosfilt as it is
    acc = np.column_stack([tremor_like(rng, 6000, 100.0) for _ in range(3)])
    assert_close(mova.sosfiltfilt(sos, acc), scipy.signal.sosfiltfilt(sos, acc, axis=0))


def test_butterworth_errors():
    with pytest.raises(mova.Error, match="order"):
        mova.butterworth(0, 2.0, 100.0)
    with pytest.raises(mova.Error, match="cutoff"):
        mova.butterworth(4, 50.0, 100.0)
    with pytest.raises(mova.Error, match="6 columns"):
        mova.sosfiltfilt(np.ones((2, 5)), np.zeros(100))
    x = np.ones(100)
    x[7] = np.nan
    with pytest.raises(mova.Error, match="non-finite"):
        mova.sosfiltfilt(mova.butterworth(2, 2.0, 100.0), x)
