"""Parameters, files and units: every bad input is rejected with a message naming field and value."""

from __future__ import annotations

import math

import pytest
from conftest import SEDAN, textbook_car

import rolldesign as rd


def test_load_converts_unit_strings_to_si(sedan):
    vehicle, design = sedan
    assert vehicle.cg_height == pytest.approx(0.55)
    assert vehicle.cornering_stiffness_front == pytest.approx(55e3)
    assert design.roll_stiffness_front == pytest.approx(65e3)
    assert design.roll_stiffness_split == pytest.approx(0.65)
    assert vehicle.gravity == 9.81 and vehicle.roll_yaw_product == 0.0


def test_unit_strings_in_constructors():
    _, design = textbook_car(roll_stiffness_front="1135 N*m/deg")
    assert design.roll_stiffness_front == pytest.approx(1135 * 180 / math.pi)
    vehicle, _ = textbook_car(gravity="1 g")
    assert vehicle.gravity == pytest.approx(9.80665)


def test_frozen():
    vehicle, _ = textbook_car()
    with pytest.raises(AttributeError):
        vehicle.mass = 1.0


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"mass": 0.0}, "vehicle.mass = 0: expected a value > 0"),
        ({"mass": -5}, "vehicle.mass = -5: expected a value > 0"),
        ({"yaw_inertia": 0}, "vehicle.yaw_inertia = 0: expected a value > 0"),
        ({"roll_inertia": -1}, "vehicle.roll_inertia = -1: expected a value > 0"),
        ({"sprung_mass": 2000.0}, "vehicle.sprung_mass = 2000: expected at most vehicle.mass = 1500"),
        ({"track_front": -1.5}, "vehicle.track_front = -1.5: expected a value > 0"),
        ({"cg_height": math.nan}, "vehicle.cg_height = nan: expected a finite number"),
        ({"cornering_stiffness_rear": math.inf}, "vehicle.cornering_stiffness_rear = inf: expected a finite number"),
        ({"mass": "1500 m"}, "vehicle.mass = '1500 m': wrong unit, expected a quantity of dimension [mass]"),
        ({"mass": "heavy"}, "vehicle.mass = 'heavy': not a number with a unit"),
        ({"mass": True}, "vehicle.mass = True: expected a number"),
        ({"camber_stiffness_front": -1}, "vehicle.camber_stiffness_front = -1: expected a value >= 0"),
        ({"roll_damping": -1}, "vehicle.roll_damping = -1: expected a value >= 0"),
        ({"roll_stiffness_front": -1e3}, "design.roll_stiffness_front = -1000: expected a value >= 0"),
        ({"roll_stiffness_front": 0, "roll_stiffness_rear": 0}, "expected a total roll stiffness > 0"),
        ({"roll_steer_rear": "nan"}, "design.roll_steer_rear = 'nan': expected a finite number"),
    ],
)
def test_impossible_values_are_rejected(change, message):
    with pytest.raises(rd.InputError) as err:
        textbook_car(**change)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def _write(tmp_path, text):
    path = tmp_path / "car.toml"
    path.write_text(text)
    return path


def test_unknown_key_suggests_nearest(tmp_path):
    text = SEDAN.read_text().replace("roll_centre_height_front", "roll_center_height_front")
    with pytest.raises(
        rd.InputError,
        match=r"unknown key 'roll_center_height_front' \(did you mean "
        r"'roll_centre_height_front'\?\)",
    ):
        rd.load(_write(tmp_path, text))


def test_unknown_table_and_missing_key_and_missing_table(tmp_path):
    with pytest.raises(rd.InputError, match="unknown key 'vehicel'.*did you mean 'vehicle'"):
        rd.load(_write(tmp_path, SEDAN.read_text().replace("[vehicle]", "[vehicel]")))
    lines = [line for line in SEDAN.read_text().splitlines() if not line.startswith("yaw_inertia")]
    with pytest.raises(rd.InputError, match=r"\[vehicle\] is missing 'yaw_inertia'"):
        rd.load(_write(tmp_path, "\n".join(lines)))
    with pytest.raises(rd.InputError, match=r"missing table \[design\]"):
        rd.load(_write(tmp_path, SEDAN.read_text().split("[design]")[0]))


def test_bad_files(tmp_path):
    with pytest.raises(rd.InputError, match="no such file"):
        rd.load(tmp_path / "absent.toml")
    with pytest.raises(rd.InputError, match="not valid TOML"):
        rd.load(_write(tmp_path, "[vehicle\nmass = 3"))
    with pytest.raises(rd.InputError, match=r"vehicle.track_rear = '1.5 kg': wrong unit"):
        rd.load(_write(tmp_path, SEDAN.read_text().replace('track_rear = "1.54 m"', 'track_rear = "1.5 kg"')))


def test_speed_must_be_positive_and_a_speed(sedan):
    with pytest.raises(rd.InputError, match="speed = 0 m/s: expected a forward speed > 0"):
        rd.evaluate(*sedan, 0.0)
    with pytest.raises(rd.InputError, match="speed = '3 m': wrong unit"):
        rd.evaluate(*sedan, "3 m")
    assert rd.evaluate(*sedan, "36 km/h")["yaw_rate_gain"] == pytest.approx(rd.evaluate(*sedan, 10.0)["yaw_rate_gain"])


def test_roll_unstable_design_is_an_error_not_a_number(sedan):
    vehicle, design = sedan
    soft = design.replace(roll_stiffness_front=3e3, roll_stiffness_rear=2e3)
    with pytest.raises(rd.RollInstabilityError, match="statically unstable in roll"):
        rd.evaluate(vehicle, soft, 20.0)
    with pytest.raises(rd.RollInstabilityError):
        rd.state_space(vehicle, soft, 20.0)


def test_no_oscillatory_yaw_mode_is_flagged(sedan):
    vehicle, design = sedan
    oversteer = vehicle.replace(cg_to_front_axle=1.8, cg_to_rear_axle=0.9)
    m = rd.evaluate(oversteer, design.replace(roll_steer_rear=0.0, roll_steer_front=0.0), 60.0)
    assert m["equivalent_stability_factor"] < 0
    assert m["oscillatory_yaw_mode"] == 0.0
    assert math.isnan(m["natural_frequency"]) and math.isnan(m["damping_ratio"])
    assert "critical_speed" in m and "characteristic_speed" not in m
    assert m["critical_speed"] < 60.0
    ok = rd.evaluate(*sedan, 20.0)
    assert ok["oscillatory_yaw_mode"] == 1.0 and "critical_speed" not in ok
    assert ok["characteristic_speed"] == pytest.approx(1 / math.sqrt(ok["equivalent_stability_factor"]))


def test_a_file_can_name_its_car_and_override_part_of_the_design(tmp_path):
    path = tmp_path / "variant.toml"
    path.write_text(f'car = "{SEDAN.as_posix()}"\n[design]\nroll_steer_rear = 0.08\n')
    vehicle, design = rd.load(path)
    base_vehicle, base_design = rd.load(SEDAN)
    assert vehicle == base_vehicle
    assert design == base_design.replace(roll_steer_rear=0.08)
    path.write_text("car = 3\n")
    with pytest.raises(rd.InputError, match="car = 3: expected the path of a car file"):
        rd.load(path)
    path.write_text(f'car = "{SEDAN.as_posix()}"\n[vehicle]\nmass = 1\n')  # checked like any vehicle
    with pytest.raises(rd.InputError, match=r"vehicle.sprung_mass = 1350: expected at most vehicle.mass = 1"):
        rd.load(path)
    path.write_text(f'car = "{SEDAN.as_posix()}"\n[design]\nroll_steer_raer = 0.08\n')
    with pytest.raises(rd.InputError, match="did you mean 'roll_steer_rear'"):
        rd.load(path)
    path.write_text('car = "nowhere.toml"\n')
    with pytest.raises(rd.InputError, match="nowhere.toml: no such file"):
        rd.load(path)


@pytest.mark.parametrize(
    ("text", "unit", "expected"),
    [
        ("0.7g", "m/s**2", 0.7 * 9.80665),
        ("0.7 g", "m/s**2", 0.7 * 9.80665),
        ("4deg/g", "rad/(m/s**2)", math.radians(4) / 9.80665),
        ("1.1Hz", "rad/s", 2 * math.pi * 1.1),
        ("5 kHz", "rad/s", 2 * math.pi * 5000),
        ("100km/h", "m/s", 100 / 3.6),
        ("1500kg", "kg", 1500.0),
    ],
)
def test_unit_strings_written_without_spaces_mean_the_same(text, unit, expected):
    from rolldesign.units import to_si

    assert to_si(text, unit, "x") == pytest.approx(expected, rel=1e-12)
