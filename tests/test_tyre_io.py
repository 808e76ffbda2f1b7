"""The [tyre] table, the handling diagram and `rolldesign handling`."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import SEDAN, SEDAN_TYRES

import rolldesign as rd
from rolldesign.cli import main

G = 9.80665


def car_file(tmp_path, tyre_text: str):
    path = tmp_path / "car.toml"
    path.write_text(SEDAN.read_text() + "\n" + tyre_text)
    return path


# --- the [tyre] table ------------------------------------------------------------------------------------


def test_tyre_table_with_axle_overrides_and_units(tmp_path):
    path = car_file(
        tmp_path,
        """
[tyre]
peak_friction = 1.05
stiffness_peak_load = "7.5 kN"
[tyre.rear]
peak_friction = 0.98
shape_factor = 1.45
friction_load_sensitivity = "12 %"
""",
    )
    vehicle, _ = rd.load(path)
    front, rear = vehicle.tyre.front, vehicle.tyre.rear
    assert (front.peak_friction, front.stiffness_peak_load, front.shape_factor) == (1.05, 7500.0, 1.3)
    assert front.friction_load_sensitivity == 0.0
    assert (rear.peak_friction, rear.stiffness_peak_load, rear.shape_factor) == (0.98, 7500.0, 1.45)
    assert rear.friction_load_sensitivity == pytest.approx(0.12)


@pytest.mark.parametrize(
    ("tyre_text", "message"),
    [
        (
            "[tyre]\npeak_fricton = 1.0\nstiffness_peak_load = 7000",
            "[tyre]: unknown key 'peak_fricton' (did you mean 'peak_friction'?)",
        ),
        (
            "[tyre]\npeak_friction = 1.0\nstiffness_peak_load = 7000\n[tyre.front]\nshape_facter = 1.4",
            "[tyre.front]: unknown key 'shape_facter' (did you mean 'shape_factor'?)",
        ),
        (
            "[tyre]\npeak_friction = 1.0\nstiffness_peak_load = 7000\n[tyre.front]\npeak_friction = -1",
            "tyre.front.peak_friction = -1: expected a value > 0",
        ),
        ("[tyre]\npeak_friction = 1.0\nstiffness_peak_load = '7 kg'", "tyre.stiffness_peak_load = '7 kg': wrong unit"),
        ("[tyre]\npeak_friction = 1.0\nstiffness_peak_load = 7000\nshape_factor = 2.5", "tyre.shape_factor = 2.5"),
        (
            "[tyre]\npeak_friction = 1.0\nstiffness_peak_load = 7000\nfriction_load_sensitivity = 1.0",
            "expected 0 <= value < 1",
        ),
        ("[tyre]\npeak_friction = 1.0", "[tyre] is missing 'stiffness_peak_load' for the front axle"),
        (
            "[tyre.rear]\npeak_friction = 1.0\nstiffness_peak_load = 7000",
            "[tyre] is missing 2 keys for the front axle: 'peak_friction' (peak friction",
        ),
    ],
)
def test_bad_tyre_tables_are_one_line_errors(tmp_path, tyre_text, message):
    path = car_file(tmp_path, tyre_text)
    with pytest.raises(rd.InputError) as info:
        rd.load(path)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_tyre_table_must_be_a_table():
    from rolldesign.car.files import build_tyres

    with pytest.raises(rd.InputError, match=r"\[tyre\] must be a table"):
        build_tyres(3)
    with pytest.raises(rd.InputError, match=r"\[tyre.rear\] must be a table"):
        build_tyres({"peak_friction": 1.0, "stiffness_peak_load": 7000.0, "rear": 2})


def test_tyre_is_not_a_vehicle_key_nor_a_number(sedan):
    with pytest.raises(rd.InputError, match="vehicle.tyre"):
        sedan[0].replace(tyre={"peak_friction": 1.0})
    assert len(rd.Vehicle.field_names()) == len(sedan[0].to_dict())


# --- the handling diagram --------------------------------------------------------------------------------


def test_handling_diagram_arrays_and_figure():
    vehicle, design = rd.load(SEDAN_TYRES)
    diagram = rd.handling_diagram(vehicle, design, "100 km/h")
    a = diagram.lateral_acceleration
    limit = diagram.lateral_acceleration_limit
    assert a[0] == 0.0 and a[-1] == pytest.approx(0.995 * limit) and np.all(np.diff(a) > 0)
    assert diagram.limit_axle == ("front" if diagram.limit_balance > 0 else "rear")
    at = rd.evaluate(vehicle, design, 100 / 3.6, a[30])
    assert diagram["steer_angle"][30] == pytest.approx(at["steer_angle"], rel=1e-12)
    assert diagram["understeer_angle"][30] == pytest.approx(at["understeer_angle"], rel=1e-9)
    # the curve leaves the origin with slope A' l and bends upward (load transfer, then saturation)
    slope = diagram["understeer_angle"][1] / a[1]
    assert slope == pytest.approx(diagram.linear_understeer_gradient, rel=1e-3)
    assert diagram["understeer_angle"][-1] > 2 * diagram.linear_understeer_gradient * a[-1]
    fig = diagram.figure()
    ax = fig.axes[0]
    assert ax.get_xlabel() == "lateral acceleration $a_y$ [g]" and "[deg]" in ax.get_ylabel()
    x, y = ax.lines[0].get_data()
    assert x[-1] == pytest.approx(a[-1] / G) and y[-1] == pytest.approx(math.degrees(diagram["understeer_angle"][-1]))


def test_handling_diagram_beyond_the_limit_raises_and_linear_has_no_limit(sedan):
    vehicle, design = rd.load(SEDAN_TYRES)
    with pytest.raises(rd.LimitExceededError, match="beyond the steady-state limit"):
        rd.handling_diagram(vehicle, design, 30.0, ["0.5 g", "1.2 g"])
    linear = rd.handling_diagram(*sedan, 30.0, points=5)
    assert linear.lateral_acceleration_limit is None and linear.limit_axle is None
    assert linear.lateral_acceleration[-1] == pytest.approx(G)
    assert linear["understeer_angle"] == pytest.approx(linear.linear_understeer_gradient * linear.lateral_acceleration)


# --- the command line ------------------------------------------------------------------------------------


def test_cli_handling_writes_png_csv_json(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["handling", str(SEDAN_TYRES), "--speed", "100 km/h", "--out", str(out), "--points", "21"]) == 0
    text = capsys.readouterr().out
    assert "lateral acceleration limit" in text and " g (front axle saturates first" in text
    assert (out / "handling.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((out / "handling.json").read_text())
    vehicle, design = rd.load(SEDAN_TYRES)
    expected = rd.evaluate(vehicle, design, 100 / 3.6)
    assert data["lateral_acceleration_limit"] == pytest.approx(expected["lateral_acceleration_limit"], rel=1e-12)
    assert len(data["steer_angle"]) == 21 and data["units"]["steer_angle"] == "rad"
    rows = list(csv.reader((out / "handling.csv").open()))
    assert rows[0][0] == "lateral_acceleration [m/s**2]" and len(rows) == 22
    assert float(rows[-1][1]) == pytest.approx(data["steer_angle"][-1], rel=1e-15)
    assert not list(out.glob(".*tmp"))  # no temporary files left behind


def test_cli_handling_with_a_range_in_g(tmp_path, capsys):
    out = tmp_path / "linear"
    args = ["handling", str(SEDAN), "--speed", "80 km/h", "--out", str(out), "--max-lateral-acceleration", "0.6 g"]
    assert main([*args, "--points", "4"]) == 0
    data = json.loads((out / "handling.json").read_text())
    assert data["lateral_acceleration"][-1] == pytest.approx(0.6 * G) and data["lateral_acceleration_limit"] is None
    assert "none (linear tyres" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--max-lateral-acceleration", "1.5 g"], "beyond the steady-state limit"),
        (["--max-lateral-acceleration", "1.5 grams"], "lateral_acceleration = '1.5 grams'"),
        (["--points", "1"], "1 must be at least 2"),
    ],
)
def test_cli_handling_bad_input_exits_2_with_one_line(tmp_path, extra, message):
    args = ["handling", str(SEDAN_TYRES), "--speed", "30", "--out", str(tmp_path / "x"), *extra]
    proc = subprocess.run([sys.executable, "-m", "rolldesign.cli", *args], capture_output=True, text=True)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert proc.stdout == ""


def test_cli_evaluate_beyond_the_limit_exits_2():
    args = ["evaluate", str(SEDAN_TYRES), "--speed", "30", "--lateral-acceleration", "1.1 g"]
    proc = subprocess.run([sys.executable, "-m", "rolldesign.cli", *args], capture_output=True, text=True)
    assert proc.returncode == 2 and "beyond the steady-state limit of 0.93" in proc.stderr
