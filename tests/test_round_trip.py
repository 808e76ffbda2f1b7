"""`rolldesign.save` writes a car file that `rolldesign.load` reads back to identical objects, whose
metrics are identical bit for bit."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import SEDAN, SEDAN_TYRES

import rolldesign as rd


def _same_metrics(a: dict, b: dict) -> bool:
    """Identical keys and bit-identical values (NaN equal to NaN)."""
    return a.keys() == b.keys() and all(
        (math.isnan(a[k]) and math.isnan(b[k])) or np.float64(a[k]).tobytes() == np.float64(b[k]).tobytes() for k in a
    )


@pytest.mark.parametrize("car", [SEDAN, SEDAN_TYRES], ids=["linear", "load-sensitive"])
def test_save_then_load_gives_the_same_car_and_bit_identical_metrics(tmp_path, car):
    vehicle, design = rd.load(car)
    path = rd.save(tmp_path / "car.toml", vehicle, design)
    again = rd.load(path)
    assert again == (vehicle, design)
    at = {"speed": 27.5, "lateral_acceleration": 4.0}
    assert _same_metrics(rd.evaluate(*again, **at), rd.evaluate(vehicle, design, **at))


def test_awkward_floats_and_per_axle_tyres_survive_the_round_trip(tmp_path):
    vehicle, design = rd.load(SEDAN_TYRES)
    rng = np.random.default_rng(7)
    # values with full 17-digit mantissas, tiny and large magnitudes, negative zero
    vehicle = vehicle.replace(
        mass=float(1500 + rng.random()),
        roll_inertia=float(650 * (1 + rng.random() * 1e-9)),
        compliance_steer_front=1.234567890123e-7 / 1000,
        roll_yaw_product=-0.0,
        tyre=rd.TyreModel(
            front=vehicle.tyre.front.replace(peak_friction=float(1 / 3)),
            rear=vehicle.tyre.rear.replace(stiffness_peak_load=float(7000 + math.pi)),
        ),
    )
    design = design.replace(
        roll_stiffness_front=float(65e3 * (1 + rng.random())), camber_rate_rear=float(2 / 3), roll_steer_front=-1e-300
    )
    path = rd.save(tmp_path / "odd.toml", vehicle, design, title="an odd car\nsecond line")
    text = path.read_text()
    assert text.startswith("# an odd car\n# second line\n")
    assert "[tyre.front]" in text and "[tyre.rear]" in text
    v, d = rd.load(path)
    assert (v, d) == (vehicle, design)
    assert all(
        np.float64(getattr(v, n)).tobytes() == np.float64(getattr(vehicle, n)).tobytes()
        for n in rd.Vehicle.field_names()
    )
    assert math.copysign(1.0, v.roll_yaw_product) == -1.0


def test_every_field_is_written_with_its_unit(tmp_path):
    vehicle, design = rd.load(SEDAN_TYRES)
    text = rd.save(tmp_path / "car.toml", vehicle, design).read_text()
    for cls, obj in ((rd.Vehicle, vehicle), (rd.Design, design), (rd.Tyre, vehicle.tyre.front)):
        for name in cls.field_names():
            unit = cls.field_info(name)["unit"]
            line = next(line for line in text.splitlines() if line.startswith(f"{name} = "))
            if unit not in ("", "dimensionless"):
                assert f'{getattr(obj, name)!r} {unit}"' in line, line


def test_save_errors_are_one_line(tmp_path):
    vehicle, design = rd.load(SEDAN)
    with pytest.raises(rd.InputError, match=r"save: .*nowhere.* does not exist"):
        rd.save(tmp_path / "nowhere" / "car.toml", vehicle, design)
    with pytest.raises(rd.InputError, match=r"is a directory"):
        rd.save(tmp_path, vehicle, design)
    with pytest.raises(rd.InputError, match=r"save: vehicle has array fields"):
        rd.save(tmp_path / "b.toml", vehicle.replace(mass=np.array([1500.0, 1600.0])), design)
    with pytest.raises(rd.InputError, match=r"save: design = 3: expected a Design"):
        rd.save(tmp_path / "c.toml", vehicle, 3)
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing half-written


def test_optimize_out_writes_a_car_file_that_reproduces_result_json_exactly(tmp_path, capsys):
    from conftest import STUDIES

    from rolldesign.cli import main

    study = STUDIES / "transient_roll_damping.toml"  # varies roll damping (a vehicle field) too
    out = tmp_path / "out"
    assert main(["optimize", str(study), "--out", str(out)]) == 0
    capsys.readouterr()
    data = json.loads((out / "result.json").read_text())
    vehicle, design = rd.load(out / "car.toml")
    assert design.to_dict() == data["design"]
    assert vehicle.roll_damping == data["roll_damping"]
    speed, a_y = data["metrics"]["speed"], data["metrics"]["lateral_acceleration"]
    again = rd.evaluate(vehicle, design, speed, a_y)
    after = data["metrics"]["after"]
    assert after.keys() == again.keys()
    for name, value in after.items():  # JSON holds the shortest repr: the same double
        assert (value is None and math.isnan(again[name])) or value == again[name], name
    # the commands that take a car accept it
    assert main(["evaluate", str(out / "car.toml"), "--speed", "100 km/h"]) == 0
    assert main(["response", str(out / "car.toml"), "--speed", "100 km/h"]) == 0
    assert main(["handling", str(out / "car.toml"), "--speed", "100 km/h", "--out", str(tmp_path / "h")]) == 0
    assert main(["check", str(study), "--design", str(out / "car.toml")]) in (0, 1)
    text = capsys.readouterr().out
    assert "PASSED" in text or "FAILED" in text


def test_result_and_sweep_export_to_csv_with_names_and_units(tmp_path, capsys):
    import csv

    from conftest import STUDIES

    from rolldesign.cli import main
    from rolldesign.optimization import load_study, optimize

    study = load_study(STUDIES / "laden_and_driver.toml")
    result = optimize(study)
    rows = list(csv.reader(result.to_csv(tmp_path / "result.csv").open()))
    assert rows[0][:5] == ["kind", "name", "case", "speed [m/s]", "lateral_acceleration [m/s**2]"]
    body = [dict(zip(rows[0], row)) for row in rows[1:]]
    constraints = [r for r in body if r["kind"] == "constraint"]
    assert [(r["case"], r["passed"]) for r in constraints] == [
        ("driver", "true"),
        ("laden", "true"),
        ("driver", "true"),
    ]
    for row, c in zip(constraints, result.constraints):
        assert float(row["after"]) == c.value and row["unit"] == "rad/(m/s**2)"
    variables = {r["name"]: r for r in body if r["kind"] == "variable"}
    assert float(variables["roll_stiffness_total"]["after"]) == result.design.roll_stiffness_total
    assert main(["optimize", str(STUDIES / "laden_and_driver.toml"), "--csv", str(tmp_path / "cli.csv")]) == 0
    capsys.readouterr()
    assert (tmp_path / "cli.csv").read_text() == (tmp_path / "result.csv").read_text()

    vehicle, design = rd.load(SEDAN)
    grid = {"roll_steer_rear": [0.0, 0.05, 0.1], "roll_centre_height_front": [0.05, 0.1]}
    swept = rd.sweep(vehicle, design, "100 km/h", grid, metrics=["understeer_gradient", "roll_gradient"])
    rows = list(csv.reader(swept.to_csv(tmp_path / "sweep.csv").open()))
    assert rows[0] == [
        "roll_steer_rear [rad/rad]",
        "roll_centre_height_front [m]",
        "speed [m/s]",
        "lateral_acceleration [m/s**2]",
        "understeer_gradient [rad/(m/s**2)]",
        "roll_gradient [rad/(m/s**2)]",
        "roll_stable",
    ]
    assert len(rows) == 1 + 6
    for row in rows[1:]:
        point = design.replace(roll_steer_rear=float(row[0]), roll_centre_height_front=float(row[1]))
        metrics = rd.evaluate(vehicle, point, float(row[2]))
        assert float(row[4]) == pytest.approx(metrics["understeer_gradient"], rel=1e-12)
        assert row[6] == "true"
    with pytest.raises(rd.InputError, match="does not exist"):
        swept.to_csv(tmp_path / "nowhere" / "s.csv")
