"""mova's statistics, moving std and Allan deviation against NumPy oracles."""
import numpy as np
import pytest

import mova


def test_axis_statistics_matches_numpy():
    rng = np.random.default_rng(1)
    x = rng.normal([0.01, -0.02, 9.81], [0.005, 0.006, 0.02], size=(5000, 3))
    s = mova.axis_statistics(x, 100, 4000)
    # Oracle: numpy mean and var(ddof=1), thesis (3.10) and (3.12).
    np.testing.assert_allclose(s.mean, x[100:4000].mean(axis=0), rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.variance, x[100:4000].var(axis=0, ddof=1), rtol=1e-12, atol=0)
    np.testing.assert_allclose(s.covariance, np.diag(x[100:4000].var(axis=0, ddof=1)),
                               rtol=1e-12, atol=1e-300)
    assert s.count == 3900
    whole = mova.axis_statistics(x)
    np.testing.assert_allclose(whole.std, x.std(axis=0, ddof=1), rtol=1e-12)
    b = mova.gyroscope_bias(x, 0, 5000)
    np.testing.assert_allclose(b.mean, x.mean(axis=0), rtol=0, atol=1e-12)


def test_moving_std_matches_direct_windows():
    rng = np.random.default_rng(2)
    x = 9.81 + rng.normal(0, 0.02, 3000)
    w = 21
    got = mova.moving_std(x, w)
    h = w // 2
    # Oracle: numpy std(ddof=1) over each centred window truncated at the ends.
    ref = np.array([x[max(0, i - h):i + h + 1].std(ddof=1) for i in range(len(x))])
    np.testing.assert_allclose(got, ref, rtol=1e-9)


def test_detect_stationary_from_arrays():
    fs = 100.0
    t = np.arange(3000) / fs
    rng = np.random.default_rng(3)
    moving = (t >= 10) & (t < 15)
    acc = np.column_stack([2.0 * np.sin(2 * np.pi * 1.1 * t) * moving, 0 * t, 9.81 + 0 * t])
    acc += rng.normal(0, 0.02, acc.shape)
    res = mova.detect_stationary(t, acc=acc)
    # Simulated ground truth: rest 0-10 s and 15-30 s, boundaries within one window (0.5 s).
    assert len(res.segments) == 2
    assert res.segments[0].begin_s == pytest.approx(0.0, abs=0.5)
    assert res.segments[0].end_s == pytest.approx(10.0, abs=0.5)
    assert res.segments[1].begin_s == pytest.approx(15.0, abs=0.5)
    assert res.used_gyr is False
    assert res.acc_std.shape == (3000,)


def ieee_oadev(y, rate_hz, m):
    """Overlapping ADEV, IEEE Std 952 / NIST SP 1065 (eq. 14), written directly from the
    definition with an explicit average over each cluster rather than a cumulative sum."""
    n = len(y)
    tau0 = 1.0 / rate_hz
    # fractional-frequency averages over every window of m samples, start index j
    means = np.array([y[j:j + m].mean() for j in range(n - m + 1)])
    d = means[m:] - means[:-m]
    return np.sqrt(0.5 * np.mean(d * d))


def test_allan_deviation_matches_ieee_definition():
    # allantools is not packaged for Debian (apt-cache policy python3-allantools: none), so the
    # oracle is a direct implementation of the definition.
    rng = np.random.default_rng(4)
    fs = 50.0
    y = 0.3 + rng.normal(0, 0.01, 4000) + np.cumsum(rng.normal(0, 1e-4, 4000))
    a = mova.allan_deviation(y, fs)
    assert a.tau_s[0] == pytest.approx(1 / fs)
    assert a.cluster_size[-1] <= 4000 // 3
    for tau, m, adev in zip(a.tau_s, a.cluster_size, a.adev):
        assert tau == pytest.approx(m / fs, rel=1e-15)
        assert adev == pytest.approx(ieee_oadev(y, fs, int(m)), rel=1e-9)
    axes = mova.allan_deviation_per_axis(np.column_stack([y, 2 * y, y]), fs)
    np.testing.assert_allclose(axes[1].adev, 2 * a.adev, rtol=1e-12)


def test_errors_are_raised_not_crashes():
    with pytest.raises(mova.Error, match="at least 8 samples"):
        mova.allan_deviation(np.zeros(3), 1.0)
    with pytest.raises(mova.Error, match="neither accelerometer nor gyroscope"):
        mova.detect_stationary(np.arange(10.0))


def _synthesise(rng, psd_one_sided, n, fs):
    """A real signal of length n at fs with the given one-sided PSD (per rfft bin), random phase."""
    spectrum = (rng.normal(size=psd_one_sided.size) + 1j * rng.normal(size=psd_one_sided.size))
    spectrum *= np.sqrt(psd_one_sided * n * fs / 4.0)
    spectrum[0] = 0.0
    return np.fft.irfft(spectrum, n)


def test_allan_recovers_white_noise_and_flicker_floor():
    # IEEE 952: white rate noise N has the two-sided PSD N^2, a flicker floor B the two-sided
    # PSD B^2 / (2 pi f); their ADEVs are N / sqrt(tau) and 0.664 B. One-sided = 2 x two-sided.
    fs, n = 100.0, 2**20  # 2.9 h
    f = np.fft.rfftfreq(n, 1.0 / fs)
    density, instability = 2e-4, 1e-4
    psd = np.full(f.size, 2.0 * density**2)
    psd[1:] += instability**2 / (np.pi * f[1:])
    estimates = []
    for seed in range(1, 7):
        a = mova.allan_deviation(_synthesise(np.random.default_rng(seed), psd, n, fs), fs)
        # The white-noise line is fitted where it dominates (tau < 1 s): within 3 %.
        assert a.noise_density == pytest.approx(density, rel=0.03)
        assert a.bias_instability is not None
        estimates.append(a.bias_instability)
    # One flicker realisation's long-tau ADEV scatters by ~30 % (measured over 10 seeds: 0.62 to
    # 1.10 of B); the mean of six is within 15 % (measured 0.94 B). Leaving out the 0.664 factor
    # (0.64 B) or reading the floor off the white-noise region fails it.
    assert all(0.5 * instability < b < 1.5 * instability for b in estimates)
    assert np.mean(estimates) == pytest.approx(instability, rel=0.15)
