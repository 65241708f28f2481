"""Oracle tests of the control area: mova against SciPy/NumPy, and a simulated closed loop whose
controller is known.

Comparisons are relative to the max-norm of the reference (|a - b|_inf <= rtol |b|_inf), as in
test_signal_scipy.py.
"""
import numpy as np
import pytest
import scipy.linalg
import scipy.signal

import mova
from oracle_support import assert_close


@pytest.fixture(scope="module")
def rng():
    return np.random.default_rng(20240611)


def double_inverted_pendulum():
    """Linearised about upright: M q'' = G q + u with M SPD (inertia) and G SPD (gravity,
    destabilising); state [q1, q2, q1', q2'], inputs the two joint torques."""
    M = np.array([[3.0, 1.0], [1.0, 1.2]])
    G = np.array([[30.0, -5.0], [-5.0, 10.0]])
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [Mi @ G, np.zeros((2, 2))]])
    B = np.vstack([np.zeros((2, 2)), Mi])
    return A, B


# ---- zero-order hold ----

@pytest.mark.parametrize("n,m,Ts", [(1, 1, 0.1), (3, 2, 0.01), (6, 3, 0.25)])
def test_zero_order_hold_matches_cont2discrete(rng, n, m, Ts):
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, m))
    F, G = mova.zero_order_hold(A, B, Ts)
    Fs, Gs, *_ = scipy.signal.cont2discrete((A, B, np.eye(n), np.zeros((n, m))), Ts, method="zoh")
    assert_close(F, Fs, 1e-12)
    assert_close(G, Gs, 1e-12)


def test_zero_order_hold_of_the_pendulum_matches_cont2discrete():
    A, B = double_inverted_pendulum()
    F, G = mova.zero_order_hold(A, B, 0.01)
    Fs, Gs, *_ = scipy.signal.cont2discrete((A, B, np.eye(4), np.zeros((4, 2))), 0.01,
                                            method="zoh")
    assert_close(F, Fs, 1e-12)
    assert_close(G, Gs, 1e-12)


# ---- CARE ----

@pytest.mark.parametrize("n,m", [(1, 1), (2, 1), (3, 2), (5, 2), (8, 3)])
def test_solve_care_matches_scipy_on_random_systems(rng, n, m):
    for _ in range(5):
        # Gaussian (A, B) are controllable with probability one; A has unstable modes in
        # about half of its eigenvalues.
        A = rng.standard_normal((n, n))
        B = rng.standard_normal((n, m))
        C = rng.standard_normal((n, n))
        Q = C.T @ C + 0.1 * np.eye(n)
        D = rng.standard_normal((m, m))
        R = D @ D.T + 0.5 * np.eye(m)
        s = mova.solve_care(A, B, Q, R)
        P = scipy.linalg.solve_continuous_are(A, B, Q, R)
        assert_close(s["P"], P, 1e-9)
        assert_close(s["K"], np.linalg.solve(R, B.T @ P), 1e-9)
        # The residual relative to the size of its terms (a backward error): rounding of the
        # terms alone gives ~1e-16 of them; a broken solution gives O(1).
        S = B @ np.linalg.solve(R, B.T)
        terms = (2 * np.linalg.norm(A) * np.linalg.norm(P) + np.linalg.norm(P @ S @ P)
                 + np.linalg.norm(Q))
        assert s["residual"] * max(1.0, np.linalg.norm(Q)) < 1e-13 * terms
        assert s["closed_loop_abscissa"] < 0
        assert np.isclose(s["closed_loop_abscissa"],
                          np.max(np.linalg.eigvals(A - B @ s["K"]).real), rtol=1e-8)


def test_solve_care_matches_scipy_on_the_double_inverted_pendulum():
    A, B = double_inverted_pendulum()
    Q = np.diag([400.0, 400.0, 10.0, 10.0])
    R = 0.01 * np.eye(2)
    s = mova.solve_care(A, B, Q, R)
    assert_close(s["P"], scipy.linalg.solve_continuous_are(A, B, Q, R), 1e-9)
    assert s["residual"] < 1e-10
    assert np.max(np.linalg.eigvals(A).real) > 0  # upright is unstable ...
    assert s["closed_loop_abscissa"] < 0          # ... until the LQ controller holds it


def test_solve_care_refuses_an_unstabilisable_system():
    A = np.diag([1.0, -1.0])
    B = np.array([[0.0], [1.0]])
    with pytest.raises(mova.Error, match="not stabilisable"):
        mova.solve_care(A, B, np.eye(2), np.eye(1))


# ---- FRF against the same formula on scipy.signal.csd ----

def frf_reference(d, T, phi, fs, f, L, skip=0):
    """H^T = -pinv(S_dphi) S_dT at the bins nearest f, from scipy.signal.csd."""
    d, T, phi = d[skip:], T[skip:], phi[skip:]
    kw = dict(fs=fs, window="boxcar", nperseg=L, noverlap=0, nfft=L, detrend=False,
              scaling="density")

    def spectra(x):
        S = None
        for i in range(d.shape[1]):
            for j in range(x.shape[1]):
                fr, s = scipy.signal.csd(d[:, i], x[:, j], **kw)
                if S is None:
                    S = np.zeros((len(fr), d.shape[1], x.shape[1]), complex)
                S[:, i, j] = s
        return fr, S

    fr, SdT = spectra(T)
    _, Sdp = spectra(phi)
    k = np.rint(np.asarray(f) * L / fs).astype(int)
    H = np.array([-(np.linalg.pinv(Sdp[q]) @ SdT[q]).T for q in k])
    cond = np.array([np.linalg.cond(Sdp[q]) for q in k])
    return fr[k], H, cond


@pytest.mark.parametrize("m,n,skip_s", [(1, 1, 0.0), (2, 2, 0.0), (3, 2, 1.3)])
def test_estimate_frf_matches_scipy_csd(rng, m, n, skip_s):
    fs, L, N = 50.0, 300, 3100
    d = rng.standard_normal((N, m))
    # phi and T correlated with d (and noisy), so that S_dphi is well conditioned.
    phi = d @ rng.standard_normal((m, n)) + 0.3 * rng.standard_normal((N, n))
    T = phi @ rng.standard_normal((n, n)) + 0.3 * rng.standard_normal((N, n))
    f = np.array([0.5, 1.0, 3.3, 10.0, 24.8])
    r = mova.estimate_frf(d, T, phi, fs, f, L, skip_s)
    fr, H, cond = frf_reference(d, T, phi, fs, f, L, int(round(skip_s * fs)))
    assert r["H"].shape == (len(f), n, n)
    assert r["segments"] == (N - int(round(skip_s * fs))) // L
    assert_close(r["f_hz"], fr, 1e-14)
    assert_close(r["H"], H, 1e-10)
    assert_close(r["condition"], cond, 1e-10)


# ---- physical check: a simulated closed loop with a known discrete PD controller ----

def pd_response(Kp, Kd, f, Ts):
    """H(e^{iwTs}) of T_k = -(Kp phi_k + Kd (phi_k - phi_{k-1})/Ts)."""
    z1 = np.exp(-2j * np.pi * np.asarray(f) * Ts)
    return np.array([Kp + Kd * (1 - zk) / Ts for zk in z1])


def simulate_pd_loop(A, B, Kp, Kd, d, Ts):
    """x_{k+1} = F x_k + G (T_k + d_k), phi = first n states, T by the PD law; returns T, phi and
    the spectral radius of the closed loop (state [x_k, phi_{k-1}])."""
    F, G = mova.zero_order_hold(A, B, Ts)
    n = Kp.shape[0]
    C = np.hstack([np.eye(n), np.zeros((n, A.shape[0] - n))])
    Kx = (Kp + Kd / Ts) @ C
    Acl = np.block([[F - G @ Kx, G @ Kd / Ts], [C, np.zeros((n, n))]])
    x = np.zeros(A.shape[0])
    prev = np.zeros(n)
    T = np.zeros((len(d), n))
    phi = np.zeros((len(d), n))
    for k in range(len(d)):
        phi[k] = C @ x
        T[k] = -(Kp @ phi[k] + Kd @ (phi[k] - prev) / Ts)
        prev = phi[k]
        x = F @ x + G @ (T[k] + d[k])
    return T, phi, np.max(np.abs(np.linalg.eigvals(Acl)))


def transient_periods(rho, L, decay=1e-12):
    """Whole periods after which the start-up transient has decayed by `decay` (rho^k)."""
    return int(np.ceil(np.log(decay) / np.log(rho) / L))


def test_frf_of_a_siso_closed_loop_is_the_controller():
    # Inverted pendulum J phi'' = m g l phi + u held upright by a PD controller from the LQ gain.
    fs, Ts = 100.0, 0.01
    A = np.array([[0.0, 1.0], [9.81 / 0.5, 0.0]])
    B = np.array([[0.0], [1.0 / 0.2]])
    K = mova.solve_care(A, B, np.diag([100.0, 1.0]), np.eye(1))["K"]
    Kp, Kd = K[:, :1], K[:, 1:]
    design = mova.design_multisine(f_min_hz=0.2, f_max_hz=8.0, frequencies=9, amplitude=0.3,
                                   period_s=5.0, seed=11)
    L = 500
    # The spectral radius only depends on the loop: simulate once briefly to get it.
    _, _, rho = simulate_pd_loop(A, B, Kp, Kd, np.zeros((1, 1)), Ts)
    assert rho < 1
    skip = transient_periods(rho, L)
    t = np.arange((skip + 4) * L) * Ts
    d = mova.multisine_sample(design, t)
    T, phi, _ = simulate_pd_loop(A, B, Kp, Kd, d, Ts)
    r = mova.estimate_frf(d, T, phi, fs, design["f_hz"], L, skip * 5.0)
    expected = pd_response(Kp, Kd, design["f_hz"], Ts)
    assert r["segments"] == 4
    np.testing.assert_allclose(r["f_hz"], design["f_hz"], rtol=1e-12)
    rel = np.abs(r["H"] - expected).max(axis=(1, 2)) / np.abs(expected).max(axis=(1, 2))
    assert rel.max() < 1e-6, rel


def test_frf_of_a_two_by_two_closed_loop_is_the_controller():
    # The double inverted pendulum with a 2x2 PD controller from the LQ gain, excited by the
    # two-channel multisine whose second channel changes sign (the multiple-experiment design).
    fs, Ts = 100.0, 0.01
    A, B = double_inverted_pendulum()
    K = mova.solve_care(A, B, np.diag([400.0, 400.0, 10.0, 10.0]), 0.01 * np.eye(2))["K"]
    Kp, Kd = K[:, :2], K[:, 2:]
    L = 500
    _, _, rho = simulate_pd_loop(A, B, Kp, Kd, np.zeros((1, 2)), Ts)
    assert rho < 1
    skip = transient_periods(rho, L)
    per_experiment = skip + 2
    design = mova.design_multisine(f_min_hz=0.2, f_max_hz=8.0, frequencies=9, amplitude=0.3,
                                   period_s=5.0, channels=2, invert_after_periods=per_experiment,
                                   seed=5)
    t = np.arange(2 * per_experiment * L) * Ts
    d = mova.multisine_sample(design, t)
    assert np.allclose(d[per_experiment * L:, 1], -d[:per_experiment * L, 1])
    T, phi, _ = simulate_pd_loop(A, B, Kp, Kd, d, Ts)
    # Periodic steady state of each experiment: drop the transient after the start and after
    # the sign change, keep 2 periods of each.
    keep = np.r_[skip * L:per_experiment * L, (per_experiment + skip) * L:2 * per_experiment * L]
    r = mova.estimate_frf(d[keep], T[keep], phi[keep], fs, design["f_hz"], L)
    expected = pd_response(Kp, Kd, design["f_hz"], Ts)
    rel = (np.linalg.norm(r["H"] - expected, axis=(1, 2))
           / np.linalg.norm(expected, axis=(1, 2)))
    assert rel.max() < 1e-6, rel
    assert np.all(np.isfinite(r["condition"]))
    # One experiment alone leaves S_dphi of rank one: the condition number says so.
    single = mova.estimate_frf(d[keep[:2 * L]], T[keep[:2 * L]], phi[keep[:2 * L]], fs,
                               design["f_hz"], L)
    assert single["condition"].min() > 1e8


def test_multisine_and_noise_from_python():
    design = mova.design_multisine(channels=2, invert_after_periods=2, seed=3)
    assert design["period_s"] == 20.0
    assert len(design["f_hz"]) == 27 and design["phase_rad"].shape == (27, 2)
    t = np.arange(2000) / 100.0
    d = mova.multisine_sample(design, t)
    np.testing.assert_allclose(np.sqrt(np.mean(d**2, axis=0)), 10 * np.sqrt(27 / 2), rtol=1e-9)
    v = mova.lowpass_noise(1000, 2, 0.01, seed=4)
    assert v.shape == (1000, 2) and np.all(v[0] == 0)
    np.testing.assert_array_equal(v, mova.lowpass_noise(1000, 2, 0.01, seed=4))
