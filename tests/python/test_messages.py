"""Library messages name options by their C++ member and functions by area; each front-end maps
them to its own names (the CLI's table is kFlagOfMember in apps/mova/report.cpp, Python's is
with_python_names in python/bind_io.cpp). Here: the Python side, for areas beyond io, and a scan
that no library message names a CLI flag or command itself."""
import pathlib
import re
import types

import numpy as np
import pytest

import mova

ROOT = pathlib.Path(__file__).resolve().parents[2]
STRING = re.compile(r'"((?:[^"\\\n]|\\.)*)"')
CLI_WORDS = re.compile(r"(?<![\w-])--[a-z]|\bmova (?:info|stats|calibrate|resample|split|orient|"
                       r"tremor|joint|frf|identify|simulate|torque|demo)\b")


def test_no_library_message_names_a_cli_flag_or_command():
    found = []
    for path in sorted(list((ROOT / "src").rglob("*.[ch]pp")) +
                       list((ROOT / "include").rglob("*.hpp"))):
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if line.lstrip().startswith("//"):
                continue
            for literal in STRING.findall(line):
                if CLI_WORDS.search(literal):
                    found.append(f"{path.relative_to(ROOT)}:{number}: {literal}")
    assert not found, "library messages naming CLI flags:\n" + "\n".join(found)


def still_recording(n=400, rate_hz=100.0):
    t = np.arange(n) / rate_hz
    acc = np.tile([0.0, 0.0, 9.81], (n, 1)) + 0.01 * np.sin(2 * np.pi * 5 * t)[:, None]
    return t, acc


def test_tremor_band_above_nyquist_names_the_keyword():
    _, acc = still_recording(rate_hz=50.0)
    with pytest.raises(mova.Error) as info:
        mova.tremor_spectra(acc, 50.0, band=(3.0, 40.0))
    message = str(info.value)
    assert "above the Nyquist frequency" in message
    assert "(band)" in message, message
    assert "Options::" not in message and "--" not in message, message


def test_orientation_without_gyroscope_names_rename(tmp_path):
    t, acc = still_recording()
    path = tmp_path / "acc_only.csv"
    np.savetxt(path, np.column_stack([t, acc]), delimiter=",", comments="",
               header="t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2")
    with pytest.raises(mova.Error) as info:
        mova.estimate_orientation(mova.read_recording(path))
    message = str(info.value)
    assert "has no gyroscope" in message
    assert "(rename, e.g. GyroX=gyr_x_rad_s)" in message, message
    assert "Options::" not in message and "--" not in message, message


def test_identification_basis_too_large_names_m_and_latent_lags():
    rng = np.random.default_rng(1)
    u = rng.standard_normal((300, 1))
    y = np.zeros((300, 1))
    for k in range(2, 300):
        y[k] = 0.5 * y[k - 1] + 0.3 * u[k - 1] + 0.1 * u[k - 2] ** 2
    with pytest.raises(mova.Error) as info:
        mova.identify([(u, y)], na=4, nb=4, M=6, latent_lags=4)
    message = str(info.value)
    assert "(M)" in message and "(latent_lags)" in message, message
    assert "Options::" not in message and "--" not in message, message


def test_tremor_settings_name_the_keywords():
    t, acc = still_recording(n=1000)
    rec = types.SimpleNamespace(t_s=t, acc=acc, gyr=np.zeros_like(acc), mag=None)
    with pytest.raises(mova.Error) as info:
        mova.analyse_tremor(rec, cycles=[(5.0, 3.0)])
    message = str(info.value)
    assert "a cycle range (cycles) must end after it starts" in message, message
    with pytest.raises(mova.Error) as info:
        mova.analyse_tremor(rec, bootstrap=1)
    message = str(info.value)
    assert "bootstrap must be >= 10" in message, message
    assert "Options::" not in message, message
