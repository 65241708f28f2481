"""mova.OrientationEkf, the streaming filter: update_batch against a per-sample update() loop, the
state through pickle, bad input, a filter shared between threads, and agreement with the batch
estimator (mova.estimate_orientation) on the simulator's recordings."""
import copy
import pickle
import threading
import types

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mova


def to_scipy(q_wxyz):
    return Rotation.from_quat(np.asarray(q_wxyz)[..., [1, 2, 3, 0]])


@pytest.fixture(scope="module")
def sim():
    # 60 s at 100 Hz: a 5 s rest, then random hand motion (MEMS noise and biases).
    s = mova.simulate("random-motion", seed=2)
    s["dt"] = np.diff(s["t"], prepend=s["t"][0])  # 0 for the first sample, as update() wants
    return s


def vector_filter():
    return mova.OrientationEkf(magnetometer="vector")


def per_sample(ekf, s, rows):
    out = []
    for k in rows:
        ekf.update(s["gyr"][k], s["acc"][k], s["dt"][k], mag=s["mag"][k])
        out.append(ekf.q_ns)
    return np.array(out)


def test_update_batch_is_the_update_loop_bit_for_bit(sim):
    rows = range(len(sim["t"]))
    loop = per_sample(vector_filter(), sim, rows)
    batch_filter = vector_filter()
    batch = batch_filter.update_batch(sim["gyr"], sim["acc"], sim["dt"], mag=sim["mag"])
    assert batch.shape == (len(sim["t"]), 4) and batch.dtype == np.float64
    assert np.array_equal(batch, loop)
    # The motion turns the filter far from where it started: the comparison is not trivial.
    assert to_scipy(batch[-1]).magnitude() > 0.1
    # The same through tuples, a constant dt, and no magnetometer.
    a, b = mova.OrientationEkf(), mova.OrientationEkf()
    for k in range(300):
        a.update(tuple(sim["gyr"][k]), list(sim["acc"][k]), 0.01)
    assert np.array_equal(b.update_batch(sim["gyr"][:300], sim["acc"][:300], 0.01)[-1], a.q_ns)
    assert np.array_equal(a.covariance, b.covariance)
    assert np.array_equal(a.gyr_bias, b.gyr_bias)


def test_f_order_strided_integer_and_read_only_inputs_give_the_same_result(sim):
    n = 500
    gyr, acc, mag = (np.ascontiguousarray(sim[k][:n]) for k in ("gyr", "acc", "mag"))
    expected = vector_filter().update_batch(gyr, acc, 0.01, mag=mag)
    f_order = vector_filter().update_batch(np.asfortranarray(gyr), np.asfortranarray(acc), 0.01,
                                           mag=np.asfortranarray(mag))
    assert np.array_equal(f_order, expected)
    wide = np.zeros((n, 6))
    wide[:, ::2] = gyr  # a strided view
    readonly = acc.copy()
    readonly.setflags(write=False)
    got = vector_filter().update_batch(wide[:, ::2], readonly, np.full(n, 0.01), mag=mag.tolist())
    assert np.array_equal(got, expected)
    # Integer counts are converted (the filter's result differs, but it runs).
    assert np.isfinite(mova.OrientationEkf().update_batch(np.zeros((3, 3), dtype=np.int64),
                                                           np.array([[0, 0, 10]] * 3), 0.01)).all()


def test_state_through_pickle_continues_like_a_straight_run(sim):
    n, half = len(sim["t"]), len(sim["t"]) // 2
    straight = vector_filter()
    straight.update_batch(sim["gyr"][:half], sim["acc"][:half], sim["dt"][:half],
                          mag=sim["mag"][:half])
    state = pickle.loads(pickle.dumps(straight.state()))
    assert state == straight.state() and isinstance(state, mova.OrientationEkf.State)
    assert state.to_dict()["version"] == 1
    assert np.array_equal(state.q_ns, straight.q_ns)
    restored = vector_filter()
    restored.set_state(state)
    whole_filter = pickle.loads(pickle.dumps(straight))  # options + state
    deep = copy.deepcopy(straight)
    assert whole_filter.options == straight.options
    rest = slice(half, n)
    expected = straight.update_batch(sim["gyr"][rest], sim["acc"][rest], sim["dt"][rest],
                                     mag=sim["mag"][rest])
    for other in (restored, whole_filter, deep):
        got = other.update_batch(sim["gyr"][rest], sim["acc"][rest], sim["dt"][rest],
                                 mag=sim["mag"][rest])
        assert np.array_equal(got, expected)
        assert np.array_equal(other.covariance, straight.covariance)
    # The state is more than the estimate: a filter initialised from the estimate alone (without
    # the low-pass and detector memories) drifts away, so the equality above could fail.
    estimate_only = vector_filter()
    estimate_only.initialize(state.q_ns, state.gyr_bias, state.covariance, state.mag_reference)
    got = estimate_only.update_batch(sim["gyr"][rest], sim["acc"][rest], sim["dt"][rest],
                                     mag=sim["mag"][rest])
    assert not np.array_equal(got, expected)
    # JSON text round trip, and a bad state named by its member.
    assert mova.OrientationEkf.State.from_json(state.to_json()) == state
    with pytest.raises(mova.Error, match="member 'q_is' is missing"):
        mova.OrientationEkf.State.from_json(state.to_json().replace('"q_is"', '"q_xx"'))


def test_properties_last_and_options_are_copies(sim):
    ekf = mova.OrientationEkf(mova.OrientationOptions(frame="ned"), acc_gate_rel=0.1)
    assert ekf.options.frame == "ned" and ekf.options.acc_gate_rel == 0.1
    ekf.options.acc_gate_rel = 0.5  # changes a copy only
    assert ekf.options.acc_gate_rel == 0.1
    ekf.update(np.full(3, np.nan), [0.0, 0.0, -9.81], 0.01)  # NED: gravity reads -z at rest
    assert not ekf.last.gyr_valid and ekf.last.acc_used
    with pytest.raises(AttributeError):
        ekf.last.acc_used = False
    ekf.initialize([2.0, 0.0, 0.0, 0.0], gyr_bias=[0.01, 0.0, 0.0])
    assert np.array_equal(ekf.q_ns, [1.0, 0.0, 0.0, 0.0])  # normalised
    assert ekf.gyr_bias[0] == 0.01 and ekf.covariance.shape == (6, 6)
    assert "OrientationEkf(q_ns=[1.0, 0.0, 0.0, 0.0]" in repr(ekf)


def test_bad_input_is_a_mova_error_naming_the_argument():
    ekf = mova.OrientationEkf()
    acc = [0.0, 0.0, 9.81]
    with pytest.raises(mova.Error, match=r"gyr must have 3 values \[rad/s\], got shape \(2,\)"):
        ekf.update(np.zeros(2), acc, 0.01)
    with pytest.raises(mova.Error, match="acc must have 3 values"):
        ekf.update(np.zeros(3), [1.0, 2.0], 0.01)
    with pytest.raises(mova.Error, match="mag must have 3 values"):
        ekf.update(np.zeros(3), acc, 0.01, mag=np.zeros((3, 1)))
    with pytest.raises(mova.Error, match="gyr must have 3 values.*non-number"):
        ekf.update([0.0, "x", 0.0], acc, 0.01)
    with pytest.raises(mova.Error, match="dt must be a finite time step >= 0"):
        ekf.update(np.zeros(3), acc, float("nan"))
    with pytest.raises(mova.Error, match="dt must be a finite time step >= 0"):
        ekf.update(np.zeros(3), acc, -0.01)
    with pytest.raises(mova.Error, match="gyr must hold numbers.*dtype object"):
        ekf.update_batch(np.zeros((4, 3), dtype=object), np.zeros((4, 3)), 0.01)
    with pytest.raises(mova.Error, match=r"acc must be an \(N, 3\) array .*shape \(4, 2\)"):
        ekf.update_batch(np.zeros((4, 3)), np.zeros((4, 2)), 0.01)
    with pytest.raises(mova.Error, match="acc has 5 rows but gyr has 4"):
        ekf.update_batch(np.zeros((4, 3)), np.zeros((5, 3)), 0.01)
    with pytest.raises(mova.Error, match=r"dt\[2\] must be a finite time step"):
        ekf.update_batch(np.zeros((4, 3)), np.zeros((4, 3)), [0.01, 0.01, np.nan, 0.01])
    with pytest.raises(mova.Error, match=r"dt must be a number or an \(N,\) array"):
        ekf.update_batch(np.zeros((4, 3)), np.zeros((4, 3)), np.full(3, 0.01))
    with pytest.raises(mova.Error, match="unknown option 'acc_gate' of OrientationOptions; "
                                         "valid: frame, magnetometer, .*acc_gate_rel"):
        mova.OrientationEkf(acc_gate=0.1)
    with pytest.raises(mova.Error, match="acc_gate_rel"):
        mova.OrientationEkf(acc_gate_rel=-1.0)  # validate(): out of range
    with pytest.raises(mova.Error, match="unknown magnetometer use 'compass'"):
        mova.OrientationEkf(magnetometer="compass")
    with pytest.raises(mova.Error, match="q_ns must have 4 values"):
        ekf.initialize([1.0, 0.0, 0.0])
    # The bad calls above changed nothing.
    assert np.array_equal(ekf.q_ns, [1.0, 0.0, 0.0, 0.0])


def test_a_filter_busy_in_update_batch_refuses_other_threads():
    n = 2_000_000  # long enough (~1 s) for the main thread to try while it runs
    rng = np.random.default_rng(1)
    gyr = rng.normal(scale=0.1, size=(n, 3))
    acc = np.tile([0.0, 0.0, 9.81], (n, 1))
    ekf = mova.OrientationEkf()
    worker = threading.Thread(target=ekf.update_batch, args=(gyr, acc, 0.005))
    worker.start()
    refused = None
    while worker.is_alive() and refused is None:
        try:
            ekf.q_ns
        except mova.Error as error:
            refused = str(error)
    worker.join()
    assert refused is not None and "running update_batch in another thread" in refused
    assert np.isfinite(ekf.q_ns).all()  # usable again once the batch returned


def test_batch_agrees_with_estimate_orientation_from_its_initial_state(sim):
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])
    r = mova.estimate_orientation(rec, magnetometer="none")
    assert r.init_rest_s is not None
    # The batch estimator's initial covariance after a rest (src/orientation/estimate.cpp): 1° of
    # tilt, 0.1° of heading (6D), and a bias variance from the rest's sample variance that the
    # result does not carry; 1e-6 (rad/s)² stands in for it (the estimator's floor is (1e-3)²).
    deg = np.pi / 180
    up = np.array([0.0, 0.0, 1.0])  # ENU
    P = np.zeros((6, 6))
    P[:3, :3] = deg**2 * (np.eye(3) - np.outer(up, up)) + (0.1 * deg) ** 2 * np.outer(up, up)
    P[3:, 3:] = 1e-6 * np.eye(3)
    ekf = mova.OrientationEkf(magnetometer="none")
    ekf.initialize(r.init_q_ns, r.init_gyr_bias, covariance=P)
    ekf.reset_filters(sim["acc"][0])  # as the estimator does after initialising
    q = ekf.update_batch(sim["gyr"], sim["acc"], sim["dt"])
    gap_deg = np.degrees((to_scipy(q) * to_scipy(r.q_ns).inv()).magnitude())
    # The same equations on the same samples from the same pose: only the bias covariance differs,
    # and the bias estimates from the same rest agree closely, so the two differ by ~2e-5°
    # (measured); 1e-3° is far below the filter's own inclination error (over 0.05°, below).
    assert gap_deg.max() < 1e-3
    up_est = to_scipy(q).apply(up, inverse=True)
    up_true = to_scipy(sim["true_q"]).apply(up, inverse=True)
    incl_deg = np.degrees(np.arccos(np.clip(np.sum(up_est * up_true, axis=1), -1, 1)))
    assert 0.05 < np.sqrt(np.mean(incl_deg**2)) < 2.0  # a real estimate, with MEMS errors


def test_an_impossible_sample_that_overflows_the_filter_is_an_error(sim):
    # NaN is skipped, but a finite 1e200 rad/s (no gyroscope measures it) overflows the
    # orientation; before this check every later quaternion came back NaN without a word.
    gyr = sim["gyr"].copy()
    gyr[1500, 0] = 1e200
    with pytest.raises(mova.Error, match=r"not finite after row 1500 \(gyr = \[1e\+200"):
        mova.OrientationEkf().update_batch(gyr, sim["acc"], 0.01, mag=sim["mag"])
    with pytest.raises(mova.Error, match="not finite after this sample"):
        mova.OrientationEkf().update([1e300, 0, 0], [0, 0, 9.81], 0.01)
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=gyr, mag=sim["mag"])
    with pytest.raises(mova.Error, match=r"not finite from sample 1500 \(t_s = "):
        mova.estimate_orientation(rec)


@pytest.mark.parametrize("covariance, message", [
    (-np.eye(6), "positive semi-definite, got an eigenvalue of -1.0"),
    (np.eye(6) + np.triu(np.ones((6, 6)), 1), "symmetric"),
])
def test_initialize_refuses_a_covariance_that_is_not_one(covariance, message):
    with pytest.raises(mova.Error, match=message):
        mova.OrientationEkf().initialize([1, 0, 0, 0], covariance=covariance)
    mova.OrientationEkf().initialize([1, 0, 0, 0], covariance=np.diag([1e-4] * 3 + [1e-6] * 3))


def test_started_like_the_estimate_with_its_field_the_9d_filter_follows_it(sim):
    # The heading needs the field the batch estimator found at the initial rest
    # (init_mag_reference); without it the filter learns the field on the way and is 2° off
    # here. With it, the rest differs only in the bias block of the initial covariance.
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])
    est = mova.estimate_orientation(rec)
    assert est.magnetometer == "heading" and est.init_mag_reference is not None
    ekf = mova.OrientationEkf()
    ekf.initialize(est.init_q_ns, gyr_bias=est.init_gyr_bias,
                   mag_reference=est.init_mag_reference)
    ekf.reset_filters(sim["acc"][0])
    q = ekf.update_batch(sim["gyr"], sim["acc"], sim["dt"], mag=sim["mag"])
    angle = np.degrees(2 * np.arccos(np.clip(np.abs(np.sum(q * est.q_ns, axis=1)), 0, 1)))
    assert angle.max() < 0.3, angle.max()  # measured 0.09°
