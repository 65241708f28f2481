"""Every script in examples/python runs to its verdict: exit 0 and 'verdict: ok' on stdout.

Each one checks a paper's method against the simulator's truth (see the script's docstring),
so a regression in the method fails here too. They run as a user would: a fresh interpreter
(sys.executable, the same mova as this test), from an empty working directory.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import mova

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "python"
SCRIPTS = sorted(p.name for p in EXAMPLES.glob("*.py"))


def test_the_examples_are_all_here():
    assert SCRIPTS == [
        "balance_identification_paper3.py",
        "calibration_paper1.py",
        "joint_centre_paper2.py",
        "streaming_orientation.py",
        "tremor_paper4.py",
    ]


@pytest.mark.parametrize("script", SCRIPTS)
def test_example_runs_to_an_ok_verdict(script, tmp_path):
    env = dict(os.environ)
    # The child must import the same mova as this test, wherever it came from.
    package_parent = str(Path(mova.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join(
        [package_parent] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    done = subprocess.run([sys.executable, str(EXAMPLES / script)], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, f"{script} exited {done.returncode}:\n{done.stdout}{done.stderr}"
    verdicts = [line for line in done.stdout.splitlines() if line.startswith("verdict: ")]
    assert len(verdicts) == 1 and verdicts[0].startswith("verdict: ok"), done.stdout
