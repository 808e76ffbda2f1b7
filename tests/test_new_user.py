"""What a new user trips over (issue 18): unit spellings, plausibility warnings, messages, the evaluate table."""

from __future__ import annotations

import math
import warnings

import pytest
from conftest import SEDAN, SEDAN_TYRES

import rolldesign as rd
from rolldesign import Constraint, Study, Target, Variable
from rolldesign.cli import main
from rolldesign.plausibility import RANGES, plausibility_message
from rolldesign.units import to_si

# --- unit spellings --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "unit", "expected"),
    [
        ("1135 Nm/deg", "N*m/rad", 1135 * 180 / math.pi),
        ("65 kNm/rad", "N*m/rad", 65e3),
        ("6000 Nms/rad", "N*m*s/rad", 6000.0),
        ("6 kNms/rad", "N*m*s/rad", 6000.0),
        ("1.1e6 Nmm/rad", "N*m/rad", 1.1e3),
        ("100 kph", "m/s", 100 / 3.6),
        ("100 kmh", "m/s", 100 / 3.6),
        ("65 kN*m/rad", "N*m/rad", 65e3),  # pint's own spelling still works
    ],
)
def test_compact_unit_spellings_are_accepted(text, unit, expected):
    assert to_si(text, unit, "x") == pytest.approx(expected, rel=1e-12)


def test_a_car_file_with_compact_spellings_loads(tmp_path):
    text = SEDAN.read_text().replace('"65 kN*m/rad"', '"65 kNm/rad"').replace('"6000 N*m*s/rad"', '"6000 Nms/rad"')
    assert "kNm/rad" in text and "Nms/rad" in text
    (tmp_path / "car.toml").write_text(text)
    vehicle, design = rd.load(tmp_path / "car.toml")
    assert (design.roll_stiffness_front, vehicle.roll_damping) == (65e3, 6000.0)


# --- plausibility ----------------------------------------------------------------------------------------


def test_the_bundled_cars_are_plausible():
    for path in (SEDAN, SEDAN_TYRES):
        with warnings.catch_warnings():
            warnings.simplefilter("error", rd.RolldesignWarning)
            rd.load(path)


def test_cg_height_in_mm_warns_with_the_likely_slip(tmp_path):
    (tmp_path / "car.toml").write_text(SEDAN.read_text().replace('cg_height = "550 mm"', "cg_height = 550"))
    with pytest.warns(rd.PlausibilityWarning) as record:
        vehicle, _ = rd.load(tmp_path / "car.toml")
    assert vehicle.cg_height == 550.0  # read as given: a warning, not an error
    (message,) = [str(w.message) for w in record]
    assert "vehicle.cg_height = 550 m" in message and "given in mm? (550 mm = 0.55 m)" in message


def test_roll_stiffness_in_kn_suggests_kn_and_a_speed_in_kmh_suggests_kmh():
    assert "given in kN*m/rad" in plausibility_message("roll_stiffness_front", 65.0, "N*m/rad")
    assert "100 km/h = 27.78 m/s" in plausibility_message("speed", 100.0, "m/s")
    assert plausibility_message("speed", 27.8, "m/s") is None
    assert "given in" not in plausibility_message("mass", 1e6, "kg")  # no slip brings it in range: no guess
    assert all(low < high for low, high in RANGES.values())


def test_cli_warns_on_one_line_and_quiet_silences_it(capsys):
    assert main(["evaluate", str(SEDAN), "--speed", "100"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("rolldesign evaluate: warning: --speed = 100 m/s: outside")
    assert "km/h" in err[0]
    for argv in (
        ["--quiet", "evaluate", str(SEDAN), "--speed", "100"],
        ["evaluate", str(SEDAN), "--speed", "100", "--quiet"],
    ):
        assert main(argv) == 0
        assert capsys.readouterr().err == ""
    assert main(["evaluate", str(SEDAN), "--speed", "100 km/h"]) == 0
    assert capsys.readouterr().err == ""


# --- messages --------------------------------------------------------------------------------------------


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"rolldesign {rd.__version__}"


def test_missing_file_shows_the_resolved_path(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["evaluate", "nothere.toml", "--speed", "30"]) == 2
    assert f"nothere.toml: no such file ({tmp_path.resolve() / 'nothere.toml'})" in capsys.readouterr().err


def test_every_missing_vehicle_key_is_reported(tmp_path):
    text = SEDAN.read_text()
    for line in ('mass = "1500 kg"', 'cg_height = "550 mm"', "track_rear"):
        text = "\n".join(row for row in text.splitlines() if not row.startswith(line))
    (tmp_path / "car.toml").write_text(text)
    with pytest.raises(rd.InputError, match=r"\[vehicle\] is missing 3 keys: 'mass' .*'cg_height' .*'track_rear'"):
        rd.load(tmp_path / "car.toml")


def test_min_above_max_is_shown_as_written():
    with pytest.raises(rd.InputError, match=r"min = '5 deg/g' > max = '4 deg/g': expected min <= max"):
        Constraint("roll_gradient", min="5 deg/g", max="4 deg/g")


def test_speed_on_a_speed_independent_metric_is_said_to_be_ignored():
    with pytest.warns(rd.StudyWarning, match=r"speed = '100 km/h' is ignored: 'roll_gradient' does not depend"):
        Target("roll_gradient", "4 deg/g", speed="100 km/h")
    with warnings.catch_warnings():
        warnings.simplefilter("error", rd.RolldesignWarning)
        Target("damping_ratio", 0.7, speed="100 km/h")  # needs the speed: no remark


def test_baseline_outside_the_bounds_warns(sedan):
    vehicle, design = sedan  # split 65 %, total 100 kN*m/rad
    with pytest.warns(rd.StudyWarning) as record:
        Study(
            vehicle,
            design,
            (Variable("roll_stiffness_split", 0.7, 0.9), Variable("roll_stiffness_total", "60 kNm/rad", "160 kNm/rad")),
            (Target("roll_gradient", "4 deg/g"),),
        )
    (message,) = [str(w.message) for w in record]
    assert "variables.roll_stiffness_split = [70, 90] %: the baseline 65 % is outside the bounds" in message


# --- the evaluate table ----------------------------------------------------------------------------------


def test_evaluate_table_shows_the_flags(capsys):
    assert main(["evaluate", str(SEDAN), "--speed", "100 km/h"]) == 0
    out = capsys.readouterr().out
    for flag in rd.FLAGS:
        if flag not in ("steady_state_exists", "steady_state_converged", "wheel_lift_front", "wheel_lift_rear"):
            assert any(
                line.split()[:2] == [flag, "0" if flag in ("oversteering", "above_critical_speed") else "1"]
                for line in out.splitlines()
            )
    assert "read at" not in out  # a linear car: every value is the linear car's


def test_evaluate_table_labels_local_and_linear_values_with_tyres(capsys):
    assert main(["evaluate", str(SEDAN_TYRES), "--speed", "100 km/h", "--lateral-acceleration", "0.5 g"]) == 0
    rows = {line.split()[0]: line for line in capsys.readouterr().out.splitlines() if line.strip()}
    label = lambda name: rows[name].split()[3]  # noqa: E731  (name, value, unit, read at, ...)
    assert label("understeer_gradient") == "a_y" and label("steer_angle") == "a_y"
    assert label("characteristic_speed") == "linear" and label("yaw_rate_gain") == "linear"
    assert rows["damping_ratio"].split()[2] == "linear"  # no display unit: the label is the third column
    assert label("lateral_acceleration_limit") == "limit"
    assert rows["steady_state_exists"].split()[1] == "1" and rows["wheel_lift_front"].split()[1] == "0"
