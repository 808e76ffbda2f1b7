"""The bundled measured car (studies/measured/): its files are what make_tests.py makes, and calibrating
the car file to them recovers the car they were made from (issue 28 item 8)."""

from __future__ import annotations

import importlib.util

import pytest
from conftest import SEDAN, STUDIES

import rolldesign as rd

FILES = ("step_80", "steady_100", "kc_roll")


def _make_tests():
    spec = importlib.util.spec_from_file_location("make_tests", STUDIES / "measured" / "make_tests.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_bundled_files_are_what_the_script_makes(tmp_path):
    written = _make_tests().main(tmp_path)
    assert [p.name for p in written] == [f"{name}.csv" for name in FILES]
    for path in written:
        assert path.read_bytes() == (STUDIES / "measured" / path.name).read_bytes(), path.name


def test_calibrating_the_car_file_recovers_the_car_as_built():
    truth_vehicle, truth_design = _make_tests().measured_car()
    vehicle, design = rd.load(SEDAN)
    with pytest.warns(rd.RolldesignWarning, match=r"K&C roll_stiffness_front = 69\.\d+ \+/- 0\.\d+ kN\*m/rad"):
        calibration = rd.calibrate(vehicle, design, [STUDIES / "measured" / f"{name}.csv" for name in FILES])
    assert calibration.converged
    truth = truth_vehicle.to_dict() | truth_design.to_dict()
    for name, value in calibration.values.items():
        assert abs(value - truth[name]) < 4 * calibration.std[name], name
    assert calibration.design.roll_stiffness_front == calibration.values["roll_stiffness_front"]
