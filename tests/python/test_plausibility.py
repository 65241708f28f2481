"""mova.check_plausibility and mova.check_gyroscope_unit against the simulator's known units."""
import types

import numpy as np
import pytest

import mova


def simulated(name="rotations"):
    s = mova.simulate(name)
    return types.SimpleNamespace(t_s=s["t"], acc=s["acc"], gyr=s["gyr"], mag=s["mag"])


def test_correct_units_give_no_warning_and_a_unit_scale():
    rec = simulated()
    assert mova.check_plausibility(rec) == []
    c = mova.check_gyroscope_unit(rec)
    assert c["verdict"] == "consistent"
    assert c["scale"] == pytest.approx(1.0, abs=0.1)


def test_rad_per_second_read_as_degrees_is_found():
    rec = simulated()
    rec.gyr = np.radians(rec.gyr)  # what a reader does to rad/s values labelled deg/s
    c = mova.check_gyroscope_unit(rec)
    assert c["verdict"] == "rad_s_read_as_deg_s"
    assert c["scale"] == pytest.approx(np.degrees(1.0), rel=0.1)  # 57.3
    codes = {w["code"]: w for w in mova.check_plausibility(rec)}
    assert codes["gyr_unit_mismatch"]["option"] == "gyr_unit"
    assert codes["gyr_unit_mismatch"]["value"] == "rad_s"
    message = codes["gyr_unit_mismatch"]["message"]
    assert "Fix: gyr_unit='rad_s'" in message and "Options::" not in message, message


def test_accelerometer_in_g_read_as_metres_per_second_squared():
    rec = simulated()
    rec.acc = rec.acc / 9.80665
    codes = {w["code"]: w for w in mova.check_plausibility(rec)}
    assert codes["acc_norm_off"]["value"] == "g"
