"""The extension module loads and reports the library version; its module-level functions keep
their names and docs through the wrapper that turns argument mismatches into mova.Error."""
import pickle
import re

import mova


def test_version_is_semantic():
    assert re.fullmatch(r"\d+\.\d+\.\d+", mova.__version__)


def test_functions_are_wrapped_with_their_names_and_docs():
    for name in ("read_recording", "welch", "detect_stationary", "estimate_frf", "quat_mul"):
        function = getattr(mova, name)
        assert function is not getattr(mova._mova, name)  # the wrapper
        assert function.__name__ == name
        assert function.__doc__ == getattr(mova._mova, name).__doc__
        assert function.__wrapped__ is getattr(mova._mova, name)
    # What the wrapper passes on is the function's result.
    assert mova.quat_conj([1.0, 0.0, 0.0, 0.0]).tolist() == [1.0, -0.0, -0.0, -0.0]


def test_wrapped_functions_pickle_by_name():
    # multiprocessing sends functions by reference.
    assert pickle.loads(pickle.dumps(mova.welch)) is mova.welch
