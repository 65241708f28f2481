"""Paper III's identification from Python, against oracles written here: the ARX estimate against
numpy.linalg.lstsq on the regressor matrix (7.3) built with NumPy, the free-run simulation of an
identified ARX model against scipy.signal.lfilter, and the recursive LAVA against the shared,
independently computed test vector."""
import json
import os
from pathlib import Path

import numpy as np
import pytest
import scipy.signal

import mova

DATA = Path(os.environ.get("MOVA_DATA_DIR", Path(__file__).resolve().parents[3] / "shared" / "data"))
SYSID = DATA / "sysid"


def arx_system(rng, n, a=(1.2, -0.5), b=(0.8, 0.3), nk=0, c=0.05, noise=0.02):
    """y(t) = a1 y(t-1) + a2 y(t-2) + b0 u(t-nk) + b1 u(t-nk-1) + c + e(t)."""
    u = rng.normal(0, 1, n)
    y = np.zeros(n)
    for t in range(n):
        y[t] = c + noise * rng.normal()
        for i, ai in enumerate(a, start=1):
            if t - i >= 0:
                y[t] += ai * y[t - i]
        for i, bi in enumerate(b):
            if t - nk - i >= 0:
                y[t] += bi * u[t - nk - i]
    return u, y


def regressor_matrix(u, y, na, nb, nk, intercept=True):
    """Rows phi(t)^T = [y(t-1) .. y(t-na), u(t-nk) .. u(t-nk-nb+1), 1], t >= max lag."""
    lag = max(na, nk + nb - 1 if nb > 0 else 0)
    cols = [y[lag - i:len(y) - i] for i in range(1, na + 1)]
    cols += [u[lag - nk - i:len(u) - nk - i] for i in range(nb)]
    if intercept:
        cols.append(np.ones(len(y) - lag))
    return np.column_stack(cols), y[lag:]


@pytest.mark.parametrize("nk", [0, 1])
def test_arx_equals_numpy_lstsq(nk):
    # The recursive least squares starts from P(0) = 1e5 I, Theta(0) = 0, on the regressors
    # divided by their rms s: the ridge estimate (Phi^T Phi + 1e-5 S^2)^-1 Phi^T y, S = diag(s),
    # which is lstsq's to about 1e-5 / N relative.
    rng = np.random.default_rng(3)
    u, y = arx_system(rng, 4000, nk=nk)
    model = mova.identify(train=[(u, y)], na=2, nb=2, nk=nk, basis="none")
    Phi, target = regressor_matrix(u, y, 2, 2, nk)
    theta_ls = np.linalg.lstsq(Phi, target, rcond=None)[0]
    assert model.theta.shape == (1, 5)
    assert model.nz == 0 and model.nonzero == 0
    np.testing.assert_allclose(model.theta[0], theta_ls, rtol=1e-6, atol=1e-9)
    s = np.sqrt(np.mean(Phi**2, axis=0))
    ridge = np.linalg.solve(Phi.T @ Phi + 1e-5 * np.diag(s**2), Phi.T @ target)
    np.testing.assert_allclose(model.theta[0], ridge, rtol=1e-9, atol=1e-12)


def test_arx_simulation_equals_scipy_lfilter():
    rng = np.random.default_rng(11)
    u, y = arx_system(rng, 3000)
    model = mova.identify(train=[(u, y)], na=2, nb=2, nk=0, basis="none")
    a1, a2, b0, b1, c = model.theta[0]
    u_val, y_val = arx_system(rng, 800)
    init = 5
    sim = mova.simulate(model, u_val, y_val, init)
    assert sim.diverged_at == -1 and sim.clamped == 0 and sim.init == init
    np.testing.assert_array_equal(sim.output[:init, 0], y_val[:init])
    # The intercept is a shift of the output by its steady state: y' = y - c / (1 - a1 - a2).
    a = np.array([1.0, -a1, -a2])
    b = np.array([b0, b1])
    shift = c / (1 - a1 - a2)
    past_y = (y_val[init - 2:init] - shift)[::-1]
    past_u = u_val[init - 1:init][::-1]
    zi = scipy.signal.lfiltic(b, a, past_y, past_u)
    ref = scipy.signal.lfilter(b, a, u_val[init:], zi=zi)[0] + shift
    np.testing.assert_allclose(sim.output[init:, 0], ref, rtol=0, atol=1e-9 * np.abs(ref).max())
    # One step ahead: Theta phi(t) from the measured data.
    pred = mova.predict(model, u_val, y_val, init)
    Phi, _ = regressor_matrix(u_val, y_val, 2, 2, 0)
    np.testing.assert_allclose(pred.output[init:, 0], (Phi @ model.theta[0])[init - 2:], rtol=1e-12,
                               atol=1e-12)


@pytest.mark.skipif(not SYSID.is_dir(), reason="shared reference data not found (sysid)")
def test_lava_test_vector():
    data = np.loadtxt(SYSID / "lava_testvector_siso.csv", delimiter=",", skiprows=1)
    expected = json.loads((SYSID / "lava_testvector_siso_expected.json").read_text())
    u, y = data[:, 1], data[:, 2]
    basis = mova.LatentBasis("laplace", 4, np.zeros(2), np.full(2, 3.0))
    np.testing.assert_allclose(basis.evaluate([0.5, -1.0]), expected["gamma_at_x=[0.5,-1.0]"],
                               rtol=0, atol=1e-15)
    lava = mova.Lava(3, 16, 1)
    for t in range(len(y)):
        if t == 0:
            phi, gamma = np.array([0.0, 0.0, 1.0]), np.zeros(16)
        else:
            phi = np.array([y[t - 1], u[t - 1], 1.0])
            gamma = basis.evaluate([y[t - 1], u[t - 1]])
        lava.update(phi, gamma, y[t])
        step = str(t + 1)
        if step in ("50", "300"):
            e = expected["expected_after_steps"][step]
            np.testing.assert_allclose(lava.theta, e["Theta"], rtol=0, atol=1e-12)
            np.testing.assert_allclose(lava.z, e["Z"], rtol=0, atol=1e-12)
    assert lava.samples == 300


def test_lava_model_json_round_trip_and_nonlinear_fit():
    rng = np.random.default_rng(5)
    n = 3000
    u = rng.uniform(-1, 1, n)
    y = np.zeros(n)
    for t in range(1, n):
        y[t] = 0.6 * y[t - 1] + 0.5 * u[t - 1] - 0.4 * np.tanh(3 * y[t - 1]) + 0.005 * rng.normal()
    arx = mova.identify([(u, y)], na=1, nb=1, nk=1, basis="none")
    lava = mova.identify([(u, y)], na=1, nb=1, nk=1, basis="laplace", M=6)
    assert lava.nz == 36 and 0 < lava.nonzero <= 36
    assert lava.basis.size == 36 and lava.basis.dimension == 2
    rms = [np.sqrt(np.mean((mova.simulate(m, u, y, 1).output[1:, 0] - y[1:]) ** 2))
           for m in (arx, lava)]
    assert rms[1] < 0.5 * rms[0]
    d = lava.to_json()
    assert d["nz"] == 36 and d["nonzero"] == lava.nonzero
    for again in (mova.model_from_json(d), mova.model_from_json(json.dumps(d))):
        np.testing.assert_array_equal(again.theta, lava.theta)
        np.testing.assert_array_equal(again.z, lava.z)
        np.testing.assert_array_equal(mova.simulate(again, u, y, 1).output,
                                      mova.simulate(lava, u, y, 1).output)


def test_errors_are_mova_errors():
    u = np.linspace(0, 1, 50)
    with pytest.raises(mova.Error, match="basis"):
        mova.identify([(u, u)], na=1, nb=1, basis="spline")
    with pytest.raises(mova.Error, match="samples"):
        mova.identify([(u, u[:40])], na=1, nb=1)
    model = mova.identify([(np.sin(7 * u), np.cos(5 * u))], na=1, nb=1, basis="none")
    with pytest.raises(mova.Error, match="initial samples"):
        mova.simulate(model, u, u, 0)
    with pytest.raises(mova.Error):
        mova.model_from_json({"config": {}})
    with pytest.raises(mova.Error):
        mova.Lava(3, 4, 1).update(np.ones(2), np.ones(4), 1.0)


def test_model_to_dict_is_the_model_files_json():
    rng = np.random.default_rng(5)
    u = rng.standard_normal(400)
    y = scipy.signal.lfilter([0.0, 0.5], [1.0, -0.7], u)
    model = mova.identify([(u, y)], na=1, nb=1, nk=1, basis="none")
    assert model.to_dict() == model.to_json()
    # Theta of the noise-free ARX y(t) = 0.7 y(t-1) + 0.5 u(t-1): the recursion's exact values
    np.testing.assert_allclose(np.array(model.to_dict()["Theta"])[0, :2], [0.7, 0.5], atol=1e-6)
    # LatentBasis.fit and evaluate run without the GIL and still give the same basis
    v = rng.standard_normal((50, 2))
    basis = mova.LatentBasis.fit("laplace", 3, v)
    rows = basis.evaluate(v)
    np.testing.assert_array_equal(rows[7], basis.evaluate(v[7]))


def test_identification_options_are_keywords_with_the_cpp_member_names():
    rng = np.random.default_rng(6)
    u = rng.standard_normal(300)
    y = scipy.signal.lfilter([0.0, 0.5], [1.0, -0.7], u) + 0.01 * rng.standard_normal(300)
    by_flags = mova.identify([(u, y)], na=1, nb=1, nk=1, M=4, sweeps=2)
    options = mova.IdentificationOptions(orders={"na": 1, "nb": 1, "nk": 1}, basis_functions=4,
                                         lava=mova.LavaOptions(sweeps=2))
    by_members = mova.identify([(u, y)], options=options)
    assert by_flags.to_dict() == by_members.to_dict()
    assert by_members.to_dict()["config"]["M"] == 4 and by_members.to_dict()["config"]["sweeps"] == 2
    with pytest.raises(mova.Error, match=r"unknown option 'order' of IdentificationOptions; "
                       r"valid: orders, basis, .*; and na, nb"):
        mova.identify([(u, y)], order=2)
    with pytest.raises(mova.Error, match=r"ArxOrders.na must be"):
        mova.identify([(u, y)], na="two")
