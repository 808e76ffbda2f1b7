"""``car = "..."`` with partial [vehicle], [design] and [tyre] overrides (issue 14): every table of the
file that names the car is applied, every key checked; a study's [tyre] is never silently dropped."""

from __future__ import annotations

import pytest
from conftest import SEDAN, SEDAN_TYRES

import rolldesign as rd
from rolldesign.optimization import load_study

STUDY_TAIL = """
[variables]
roll_steer_rear = [-0.1, 0.15]

[[target]]
metric = "understeer_gradient"
value = "2.5 deg/g"
"""

TYRE = """
[tyre]
peak_friction = 1.05
stiffness_peak_load = "6.5 kN"
"""


def _file(tmp_path, text: str, name: str = "study.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_study_tyre_table_on_a_linear_car_makes_it_load_sensitive(tmp_path):
    study = load_study(_file(tmp_path, f'car = "{SEDAN.as_posix()}"\n{TYRE}{STUDY_TAIL}'))
    assert study.vehicle.tyre is not None
    for axle in (study.vehicle.tyre.front, study.vehicle.tyre.rear):
        assert axle.peak_friction == 1.05
        assert axle.stiffness_peak_load == 6500.0
        assert axle.shape_factor == 1.3 and axle.friction_load_sensitivity == 0.0  # the documented defaults
    # the same car as written out in full: the study's tyre is what the metrics see
    full_vehicle, full_design = rd.load(_file(tmp_path, SEDAN.read_text() + TYRE, "full.toml"))
    assert study.vehicle == full_vehicle and study.design == full_design
    at = dict(speed=30.0, lateral_acceleration=5.0)
    assert rd.evaluate(study.vehicle, study.design, **at) == rd.evaluate(full_vehicle, full_design, **at)
    linear = rd.evaluate(*rd.load(SEDAN), **at)
    assert rd.evaluate(study.vehicle, study.design, **at)["understeer_gradient"] != linear["understeer_gradient"]


def test_a_study_tyre_table_overrides_the_car_tyres_key_by_key(tmp_path):
    base, _ = rd.load(SEDAN_TYRES)
    text = f'car = "{SEDAN_TYRES.as_posix()}"\n[tyre]\nshape_factor = 1.5\n[tyre.rear]\npeak_friction = 0.9\n'
    vehicle, _ = rd.load(_file(tmp_path, text))
    assert vehicle.tyre.front == base.tyre.front.replace(shape_factor=1.5)
    assert vehicle.tyre.rear == base.tyre.rear.replace(shape_factor=1.5, peak_friction=0.9)
    # a study reads the same
    study = load_study(_file(tmp_path, text + STUDY_TAIL, "s.toml"))
    assert study.vehicle == vehicle


@pytest.mark.parametrize(
    ("tables", "message"),
    [
        ("[tyre]\npeak_fricton = 1.0\n", r"\[tyre\]: unknown key 'peak_fricton' .*'peak_friction'"),
        (TYRE + "[tyre.front]\nshape_facter = 1.4\n", r"\[tyre.front\]: unknown key 'shape_facter' .*'shape_factor'"),
        ("[tyre]\npeak_friction = 1.0\n", r"\[tyre\] is missing 'stiffness_peak_load' for the front axle"),
        ("[tyre]\npeak_friction = -1.0\n", r"tyre.peak_friction = -1: expected a value > 0"),
        ("[vehicle]\nmas = '1600 kg'\n", r"\[vehicle\]: unknown key 'mas' \(did you mean 'mass'\?\)"),
        ("[vehicle]\nmass = '1 kg'\n", r"vehicle.sprung_mass = 1350: expected at most vehicle.mass = 1"),
        ("[vehicle]\ncg_height = '5 kg'\n", r"vehicle.cg_height = '5 kg': wrong unit"),
        ("[design]\nroll_steer_raer = 0.08\n", r"\[design\]: unknown key 'roll_steer_raer' .*'roll_steer_rear'"),
        ("vehicle = 3\n", r"\[vehicle\] must be a table"),
    ],
)
def test_every_override_key_is_checked_and_the_error_names_the_study(tmp_path, tables, message):
    path = _file(tmp_path, f'car = "{SEDAN.as_posix()}"\n{tables}{STUDY_TAIL}')
    with pytest.raises(rd.InputError, match=message) as caught:
        load_study(path)
    assert str(caught.value).startswith(str(path))
    assert "\n" not in str(caught.value)


def test_a_study_combines_partial_vehicle_design_and_tyre_overrides(tmp_path):
    text = (
        f'car = "{SEDAN.as_posix()}"\n[vehicle]\nmass = "1650 kg"\ncg_to_front_axle = "1.2 m"\n'
        f"[design]\nroll_steer_rear = 0.08\n{TYRE}{STUDY_TAIL}"
    )
    study = load_study(_file(tmp_path, text))
    base_vehicle, base_design = rd.load(SEDAN)
    assert study.vehicle.mass == 1650.0 and study.vehicle.cg_to_front_axle == 1.2
    assert study.vehicle.replace(mass=1500.0, cg_to_front_axle=1.1, tyre=None) == base_vehicle
    assert study.design == base_design.replace(roll_steer_rear=0.08)
    assert study.vehicle.tyre.front.peak_friction == 1.05


def test_a_car_file_may_name_a_car_but_not_itself(tmp_path):
    variant = _file(tmp_path, f'car = "{SEDAN.as_posix()}"\n[vehicle]\nmass = "1600 kg"\n', "variant.toml")
    vehicle, design = rd.load(_file(tmp_path, 'car = "variant.toml"\n[design]\nroll_steer_rear = 0.0\n', "v2.toml"))
    assert vehicle == rd.load(variant)[0] and vehicle.mass == 1600.0
    assert design.roll_steer_rear == 0.0
    _file(tmp_path, 'car = "b.toml"\n', "a.toml")
    _file(tmp_path, 'car = "a.toml"\n', "b.toml")
    with pytest.raises(rd.InputError, match=r"a loop of car = \.\.\."):
        rd.load(tmp_path / "a.toml")
