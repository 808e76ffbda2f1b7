"""Load-case input layer (rolldesign.car.loadcase): a case's car from overrides, payload and [case.tyre];
load-sensitive tyres moved to the case's own static loads (theory 11.7-11.10)."""

from __future__ import annotations

import pytest
from conftest import SEDAN, SEDAN_TYRES

import rolldesign as rd
from rolldesign.car.loadcase import at_case_loads, load_case, static_tyre_loads, tyre_at_load

BOOT = {"mass": "350 kg", "x": "2.9 m", "z": "0.6 m"}


def test_the_worked_number_of_the_case_tyres():
    vehicle, design = rd.load(SEDAN_TYRES)
    case = load_case({"name": "laden", "payload": [BOOT]}, vehicle, design)
    car = case.vehicle
    assert static_tyre_loads(vehicle) == pytest.approx((4360.0, 2997.5), rel=1e-15)
    assert static_tyre_loads(car) == pytest.approx((8465.666666666668 / 2, 9682.833333333332 / 2), rel=1e-13)
    # docs/theory.md section 11, by hand
    assert car.cornering_stiffness_front == pytest.approx(54267.76, abs=0.01)
    assert car.cornering_stiffness_rear == pytest.approx(77572.16, abs=0.01)
    assert car.camber_stiffness_front == pytest.approx(5500 * 4232.833333333334 / 4360, rel=1e-12)
    assert car.camber_stiffness_rear == pytest.approx(9690.909, abs=1e-3)
    assert car.tyre.front.peak_friction == pytest.approx(1.004375, rel=1e-12)
    assert car.tyre.rear.peak_friction == pytest.approx(0.90772727, rel=1e-8)
    assert car.tyre.rear.friction_load_sensitivity == pytest.approx(0.26690035, rel=1e-7)
    assert car.tyre.front.stiffness_peak_load == 7000.0 and car.tyre.rear.shape_factor == 1.3
    assert car.mass == 1850.0 and case.payload[0].mass == 350.0


def _curves(tyre, stiffness, camber, static, load):
    """The tyre of docs/tyres.md written out: K(F), K_c(F), mu(F) about static load F_s (no smoothing)."""
    g = lambda x: 2 * x / (1 + x * x)  # noqa: E731
    p = tyre.stiffness_peak_load
    return (
        stiffness * g(load / p) / g(static / p),
        camber * load / static,
        tyre.peak_friction * (1 - tyre.friction_load_sensitivity * (load / static - 1)),
    )


@pytest.mark.parametrize("new_load", [1500.0, 4232.8, 6000.0, 9000.0])
def test_the_moved_tyre_has_the_same_curves(new_load):
    vehicle, _ = rd.load(SEDAN_TYRES)
    tyre, static = vehicle.tyre.rear, 2997.5
    moved = tyre_at_load(tyre, 60e3, 6e3, static, new_load)
    for load in (500.0, 2000.0, 2997.5, 5000.0, 8000.0):
        before = _curves(tyre, 60e3, 6e3, static, load)
        after = _curves(moved[2], moved[0], moved[1], new_load, load)
        assert after == pytest.approx(before, rel=1e-12)
    # and back again
    back = tyre_at_load(moved[2], moved[0], moved[1], new_load, static)
    assert back[:2] == pytest.approx((60e3, 6e3), rel=1e-12)
    assert back[2].peak_friction == pytest.approx(tyre.peak_friction, rel=1e-12)
    assert back[2].friction_load_sensitivity == pytest.approx(tyre.friction_load_sensitivity, rel=1e-12)


def test_overrides_stated_by_the_case_are_kept_and_linear_tyres_do_not_move():
    vehicle, design = rd.load(SEDAN_TYRES)
    case = load_case({"name": "heavy", "mass": "1700 kg", "cornering_stiffness_rear": "70 kN/rad"}, vehicle, design)
    assert case.vehicle.mass == 1700.0 and case.vehicle.sprung_mass == vehicle.sprung_mass + 200.0  # added: sprung
    both = load_case({"name": "b", "mass": "1700 kg", "sprung_mass": "1400 kg"}, vehicle, design).vehicle
    assert both.sprung_mass == 1400.0  # stated: kept
    assert case.vehicle.cornering_stiffness_rear == 70e3  # stated: the case's own value at its load
    assert case.vehicle.cornering_stiffness_front != vehicle.cornering_stiffness_front  # moved along the curve
    linear, design = rd.load(SEDAN)
    laden = load_case({"name": "laden", "payload": [BOOT]}, linear, design).vehicle
    assert laden.cornering_stiffness_front == linear.cornering_stiffness_front and laden.tyre is None
    assert at_case_loads(linear, laden) is laden


def test_a_case_tyre_table_overrides_keys_at_the_case_loads():
    vehicle, design = rd.load(SEDAN_TYRES)
    case = load_case({"name": "winter", "tyre": {"peak_friction": 0.6}}, vehicle, design)
    assert case.vehicle.tyre.front == vehicle.tyre.front.replace(peak_friction=0.6)
    assert case.vehicle.cornering_stiffness_front == vehicle.cornering_stiffness_front  # same loads
    linear, design = rd.load(SEDAN)
    full = {"peak_friction": 1.0, "stiffness_peak_load": "7 kN"}
    assert load_case({"name": "t", "tyre": full}, linear, design).vehicle.tyre.rear.stiffness_peak_load == 7000.0


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ({"mass": 1600}, r'needs name = "\.\.\."'),
        ({"name": "", "mass": 1600}, r"name = '': expected a non-empty string"),
        ({"name": "a", "mas": 1600}, r"case 'a': unknown key 'mas' \(did you mean 'mass'\?\)"),
        ({"name": "a", "payload": [BOOT], "cg_height": 0.6}, r"case 'a': payload sets 'cg_height'.*not both"),
        ({"name": "a", "payload": [{"mass": 1, "x": 1}]}, r"case 'a': payload\[1\]: missing 'z'"),
        ({"name": "a", "mass": -3}, r"case 'a': vehicle.mass = -3: expected a value > 0"),
        ({"name": "a", "tyre": {"peak_fricton": 1}}, r"case 'a': \[tyre\]: unknown key 'peak_fricton'"),
    ],
)
def test_bad_cases_are_one_line_errors(table, message):
    vehicle, design = rd.load(SEDAN_TYRES)
    with pytest.raises(rd.InputError, match=message):
        load_case(table, vehicle, design)


def test_magic_formula_cases_read_their_stiffnesses_at_their_own_loads(tmp_path):
    from conftest import EXAMPLES

    from rolldesign.car.tyre_input import linear_car, read_tyre_files
    from rolldesign.model.magic_formula import stiffnesses

    linear, design = rd.load(SEDAN)
    tyres = read_tyre_files({"file": (EXAMPLES / "passenger_205_55R16.tir").as_posix()})
    vehicle = linear_car(linear.replace(tyre=tyres))
    case = load_case({"name": "laden", "payload": [BOOT]}, vehicle, design).vehicle
    front, rear = static_tyre_loads(case)
    assert (case.cornering_stiffness_front, case.camber_stiffness_front) == stiffnesses(case.tyre.front, front)
    assert (case.cornering_stiffness_rear, case.camber_stiffness_rear) == stiffnesses(case.tyre.rear, rear)
    assert case.cornering_stiffness_rear > vehicle.cornering_stiffness_rear  # the heavier rear
    stated = load_case({"name": "k", "payload": [BOOT], "cornering_stiffness_rear": 70e3}, vehicle, design).vehicle
    assert (
        stated.cornering_stiffness_rear == 70e3 and stated.cornering_stiffness_front == case.cornering_stiffness_front
    )
    with pytest.raises(rd.InputError, match=r"save: the car has Magic Formula \(.tir\) tyres"):
        rd.save(tmp_path / "mf.toml", vehicle, design)
