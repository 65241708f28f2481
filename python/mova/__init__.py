"""mova: inertial sensors for human movement analysis.

Arrays are NumPy arrays in SI units (m/s², rad/s, s, Hz); quaternions are [w, x, y, z].
"""
from ._mova import *  # noqa: F401,F403
from ._mova import __version__  # noqa: F401
from ._package import cli_path, sample_data_dir  # noqa: F401
