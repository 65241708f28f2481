"""The extension module loads and reports the library version."""
import re

import mova


def test_version_is_semantic():
    assert re.fullmatch(r"\d+\.\d+\.\d+", mova.__version__)
