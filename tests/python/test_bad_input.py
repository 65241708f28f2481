"""Bad input to the io, statistics, signal, control, rotation and plausibility functions: wrong
dtype or shape, NaN, a wrong keyword are a mova.Error (a ValueError) whose message names the
Python argument, never a crash or a silent NaN; read-only and non-contiguous arrays are accepted
and give the same result as C-contiguous copies."""
import re
import types

import numpy as np
import pytest

import mova

RNG = np.random.default_rng(7)
N = 600
T_S = np.arange(N) / 100.0
ACC = RNG.normal([0.0, 0.0, 9.81], 0.02, size=(N, 3))
GYR = RNG.normal(0.0, 0.01, size=(N, 3))
X = RNG.normal(size=N)


def recording(**changes):
    fields = dict(t_s=T_S, acc=ACC, gyr=GYR)
    fields.update(changes)
    return types.SimpleNamespace(**fields)


def with_nan(a, index=0):
    a = np.array(a, dtype=float)
    a.flat[index] = np.nan
    return a


def check_message(error, *words):
    message = str(error.value)
    for word in words:
        assert word in message, (word, message)
    # Python names, not the CLI's flags nor the C++ members.
    assert not re.search(r"(?<![\w-])--[a-z]", message), message
    assert "Options::" not in message, message


def test_argument_error_is_a_mova_error_a_value_error_and_a_type_error():
    assert issubclass(mova.ArgumentError, mova.Error)
    assert issubclass(mova.Error, ValueError)
    assert issubclass(mova.ArgumentError, TypeError)
    with pytest.raises(TypeError):
        mova.axis_statistics("not an array")


def test_wrapped_functions_keep_name_and_doc():
    assert mova.welch.__name__ == "welch"
    assert "Welch PSD" in mova.welch.__doc__
    assert mova.read_recording.__wrapped__ is mova._mova.read_recording


# (call, words the message must hold): each one a mova.Error.
CASES = {
    # shapes and dtypes that pybind11 rejects before C++ runs: named by the signature
    "axis_statistics (N,2)": (lambda: mova.axis_statistics(np.zeros((10, 2))), ["samples"]),
    "axis_statistics str": (lambda: mova.axis_statistics("abc"), ["samples"]),
    "axis_statistics complex": (lambda: mova.axis_statistics(ACC * 1j), ["argument 1", "real"]),
    "welch 2-D": (lambda: mova.welch(np.ones((300, 2)), 100.0), ["x:"]),
    "welch complex keyword": (lambda: mova.welch(x=X * 1j, fs=100.0), ["welch(): x is"]),
    "welch unknown keyword": (lambda: mova.welch(X, 100.0, segment=64), ["nperseg"]),
    "quat_mul length 3": (lambda: mova.quat_mul(np.ones(3), np.ones(4)), ["p:"]),
    "read_recording path int": (lambda: mova.read_recording(3), ["path"]),
    "detect_stationary options int": (
        lambda: mova.detect_stationary(T_S, ACC, GYR, options=3), ["StationaryOptions"]),
    # checked in C++, in Python's words
    "axis_statistics NaN": (lambda: mova.axis_statistics(with_nan(ACC, 4)), ["nan"]),
    "detect_stationary unknown keyword": (
        lambda: mova.detect_stationary(T_S, ACC, GYR, window=1.0),
        ["unknown option 'window'", "window_s", "max_gap_s"]),
    "detect_stationary keyword type": (
        lambda: mova.detect_stationary(T_S, ACC, GYR, window_s="long"), ["window_s", "float"]),
    "detect_stationary NaN gyr": (
        lambda: mova.detect_stationary(T_S, ACC, with_nan(GYR, 30)), ["gyr", "sample 10"]),
    "detect_stationary NaN t_s": (
        lambda: mova.detect_stationary(with_nan(T_S, 3), ACC, GYR), ["t_s", "sample 3"]),
    "allan_deviation unknown keyword": (
        lambda: mova.allan_deviation(X, 100.0, points=10), ["points_per_decade"]),
    "allan_deviation NaN": (lambda: mova.allan_deviation(with_nan(X, 5), 100.0), ["sample 5"]),
    "allan_deviation rate NaN": (lambda: mova.allan_deviation(X, float("nan")), ["rate_hz"]),
    "moving_std NaN": (lambda: mova.moving_std(with_nan(X, 2), 5), ["sample 2"]),
    "welch NaN": (lambda: mova.welch(with_nan(X, 9), 100.0), ["sample 9"]),
    "csd NaN": (lambda: mova.csd(X, with_nan(X, 1), 100.0), ["sample 1"]),
    "welch bad window": (lambda: mova.welch(X, 100.0, window="triangle"), ["triangle"]),
    "detrend 3-D": (lambda: mova.detrend(np.ones((3, 3, 3))), ["3 dimensions"]),
    "detrend complex": (lambda: mova.detrend(X * 1j), ["argument 1", "real"]),
    "detrend NaN": (lambda: mova.detrend(with_nan(X)), ["sample 0"]),
    "savgol_filter NaN": (lambda: mova.savgol_filter(with_nan(X, 7), 11, 3), ["sample 7"]),
    "sosfiltfilt NaN": (
        lambda: mova.sosfiltfilt(mova.butterworth(2, 5.0, 100.0), with_nan(X, 8)), ["sample 8"]),
    "sosfiltfilt sos shape": (
        lambda: mova.sosfiltfilt(np.ones((2, 5)), X), ["sos", "6 columns"]),
    "gradient NaN": (lambda: mova.gradient(with_nan(X, 4), 0.01), ["sample 4"]),
    "cumulative_trapezoid NaN": (
        lambda: mova.cumulative_trapezoid(with_nan(X, 4), 0.01), ["sample 4"]),
    "double_integrate NaN": (lambda: mova.double_integrate(with_nan(X, 4), 0.01), ["sample 4"]),
    "solve_care NaN": (
        lambda: mova.solve_care(with_nan(-np.eye(2)), np.ones((2, 1)), np.eye(2), np.eye(1)),
        ["nan"]),
    "solve_care non-square": (
        lambda: mova.solve_care(np.ones((2, 3)), np.ones((2, 1)), np.eye(2), np.eye(1)),
        ["square", "2x3"]),
    "estimate_frf NaN": (
        lambda: mova.estimate_frf(with_nan(X), X, X, 100.0, np.array([1.0]), 100), ["d"]),
    "estimate_frf complex": (
        lambda: mova.estimate_frf(X, X * 1j, X, 100.0, np.array([1.0]), 100), ["argument 2"]),
    "design_multisine NaN": (
        lambda: mova.design_multisine(f_min_hz=float("nan")), ["f_min_hz"]),
    "lowpass_noise NaN": (lambda: mova.lowpass_noise(10, 1, float("nan")), ["nan"]),
    "rotation_matrix NaN": (
        lambda: mova.rotation_matrix(np.array([np.nan, 0, 0, 0])), ["q must be finite"]),
    "quat_normalize zero": (lambda: mova.quat_normalize(np.zeros(4)), ["non-zero"]),
    "shortest_arc zero": (lambda: mova.shortest_arc(np.zeros(3), np.ones(3)), ["a must be"]),
    "read_recording unknown keyword": (
        lambda: mova.read_recording("x.csv", rate=100), ["unknown option 'rate'", "rate_hz"]),
    "read_recording delimiter": (
        lambda: mova.read_recording("x.csv", delimiter=";;"), ["ReadOptions.delimiter must be"]),
    "ReadOptions unknown enum-like name": (
        lambda: mova.ReadOptions(speed=3), ["unknown option 'speed' of ReadOptions"]),
    "read_recording keyword type": (
        lambda: mova.read_recording("x.csv", rate_hz="fast"),
        ["ReadOptions.rate_hz must be of type float", "'fast'"]),
    "timing_report no t_s": (
        lambda: mova.timing_report(types.SimpleNamespace(acc=ACC)), ["no t_s"]),
    "timing_report t_s str": (
        lambda: mova.timing_report(recording(t_s="abc")), ["t_s must be", "str"]),
    "timing_report acc (N,2)": (
        lambda: mova.timing_report(recording(acc=ACC[:, :2])), ["acc must be", "600×2"]),
    "resample acc str": (
        lambda: mova.resample(recording(acc=np.full((N, 3), "x")), 50.0), ["acc must be"]),
    "crop NaN t_s": (lambda: mova.crop(recording(t_s=with_nan(T_S, 2)), 0.0, 1.0), ["t_s[2]"]),
    "split extra length": (
        lambda: mova.split(recording(extra={"force": np.ones(3)})), ["extra['force']"]),
    "write_recording_csv NaN t_s": (
        lambda: mova.write_recording_csv("never-written.csv", recording(t_s=with_nan(T_S))),
        ["t_s[0]"]),
    "check_plausibility no t_s": (
        lambda: mova.check_plausibility(types.SimpleNamespace(gyr=GYR)), ["no t_s"]),
    "check_gyroscope_unit gyr (N,1)": (
        lambda: mova.check_gyroscope_unit(recording(gyr=GYR[:, :1])), ["gyr must be"]),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input_is_a_mova_error_in_python_words(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing may be written, even on a bug
    call, words = CASES[name]
    with pytest.raises(mova.Error) as error:
        call()
    check_message(error, *words)
    assert not any(tmp_path.iterdir())


def read_only(a):
    a = np.array(a)
    a.setflags(write=False)
    return a


def strided(a):
    """The same values as a, in a non-contiguous view (every other element of a bigger array)."""
    a = np.asarray(a)
    big = np.zeros((a.shape[0] * 2,) + a.shape[1:])
    big[::2] = a
    view = big[::2]
    assert not view.flags["C_CONTIGUOUS"]
    return view


def fortran(a):
    return np.asfortranarray(a)


LAYOUTS = {"read-only": read_only, "strided": strided, "fortran": fortran,
           "int": lambda a: np.asarray(np.round(np.asarray(a) * 1000), dtype=np.int64)}


def same(a, b):
    if isinstance(a, (tuple, list)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            same(x, y)
    elif hasattr(a, "to_dict"):
        assert a.to_dict() == b.to_dict()
    else:
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("layout", sorted(LAYOUTS))
@pytest.mark.parametrize("name,call", [
    ("axis_statistics", lambda f: mova.axis_statistics(f(ACC))),
    ("moving_std", lambda f: mova.moving_std(f(X), 11)),
    ("allan_deviation", lambda f: mova.allan_deviation(f(X), 100.0)),
    ("welch", lambda f: mova.welch(f(X), 100.0, nperseg=128)),
    ("detrend 2-D", lambda f: mova.detrend(f(ACC))),
    ("savgol_filter", lambda f: mova.savgol_filter(f(ACC), 11, 3)),
    ("sosfiltfilt", lambda f: mova.sosfiltfilt(mova.butterworth(2, 5.0, 100.0), f(ACC))),
    ("cumulative_trapezoid", lambda f: mova.cumulative_trapezoid(f(X), 0.01)),
    ("rotation_matrix", lambda f: mova.rotation_matrix(f(np.array([0.5, 0.5, 0.5, 0.5])))),
    ("timing_report", lambda f: mova.timing_report(recording(t_s=T_S, acc=f(ACC), gyr=f(GYR)))),
    ("check_plausibility", lambda f: mova.check_plausibility(recording(acc=f(ACC), gyr=f(GYR)))),
])
def test_any_layout_gives_the_result_of_a_contiguous_float64_copy(name, call, layout):
    transform = LAYOUTS[layout]
    def contiguous(a):
        return np.ascontiguousarray(transform(a), dtype=np.float64)

    same(call(transform), call(contiguous))


def test_the_caller_arrays_are_not_modified():
    acc = ACC.copy()
    mova.detrend(acc)
    mova.sosfiltfilt(mova.butterworth(2, 5.0, 100.0), acc)
    np.testing.assert_array_equal(acc, ACC)


def test_a_callback_type_error_is_left_as_it_is():
    # A TypeError of the caller's own code is not an argument mismatch of mova's.
    class Odd:
        @property
        def t_s(self):
            raise TypeError("my own bug")

    with pytest.raises(TypeError, match="my own bug") as error:
        mova.timing_report(Odd())
    assert not isinstance(error.value, mova.Error)
