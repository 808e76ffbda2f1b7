"""`rolldesign sweep` and `rolldesign pareto`: the CSV, the figure and the table against the Python API."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest
from conftest import EXAMPLES, SEDAN

import rolldesign as rd
from rolldesign.cli import main

STUDY = """car = "{car}"

[variables]
roll_stiffness_split = [0.45, 0.75]
roll_steer_rear = [-0.2, 0.2]

[[target]]
metric = "understeer_gradient"
value = "2.2 deg/g"

[[constraint]]
metric = "roll_gradient"
max = "5 deg/g"
"""


def _csv(path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    return rows[0], rows[1:]


def test_sweep_of_two_quantities_writes_the_grid_and_a_carpet(tmp_path, capsys):
    args = ["sweep", str(SEDAN), "--vary", "roll_steer_rear=-0.1:0.15:6", "--vary",
            "roll_stiffness_front=40 kNm/rad:90 kNm/rad:3", "--speed", "100 km/h", "--lateral-acceleration", "0.3 g",
            "--metrics", "understeer_gradient,roll_angle", "--out", str(tmp_path)]  # fmt: skip
    assert main(args) == 0
    out = capsys.readouterr().out
    assert out.startswith("sweep at V = 100 km/h, a_y = 0.3 g: roll_steer_rear -0.1 to 0.15 deg/deg (6 points)")
    header, rows = _csv(tmp_path / "sweep.csv")
    assert header[:2] == ["roll_steer_rear [rad/rad]", "roll_stiffness_front [N*m/rad]"] and len(rows) == 18
    vehicle, design = rd.load(SEDAN)
    for row in rows[::5]:
        d = design.replace(roll_steer_rear=float(row[0]), roll_stiffness_front=float(row[1]))
        m = rd.evaluate(vehicle, d, "100 km/h", lateral_acceleration="0.3 g")
        assert float(row[header.index("understeer_gradient [rad/(m/s**2)]")]) == pytest.approx(
            m["understeer_gradient"], rel=1e-13
        )
        assert float(row[header.index("roll_angle [rad]")]) == pytest.approx(m["roll_angle"], rel=1e-13)
    # the table's largest understeer gradient is the grid's, where the CSV has it
    column = [float(r[header.index("understeer_gradient [rad/(m/s**2)]")]) for r in rows]
    best = rows[int(np.argmax(column))]
    cells = re.split(r"\s{2,}", out.splitlines()[2])  # metric, least, at, largest, at, unit
    assert cells[0] == "understeer_gradient" and float(cells[3]) == pytest.approx(
        max(column) * 180 / np.pi * 9.80665, rel=1e-3
    )
    assert cells[4].startswith(f"roll_steer_rear = {float(best[0]):.4g} deg/deg")
    assert (tmp_path / "sweep.png").stat().st_size > 10_000


def test_sweep_of_a_study_variable_takes_its_bounds(tmp_path, capsys):
    study = EXAMPLES / "default_study.toml"
    args = ["sweep", str(study), "--vary", "roll_steer_rear=5", "--speed", "100 km/h", "--out", str(tmp_path)]
    assert main(args) == 0
    header, rows = _csv(tmp_path / "sweep.csv")
    assert [float(r[0]) for r in rows] == pytest.approx(np.linspace(-0.10, 0.15, 5), abs=1e-15)
    # with a study and no --metrics, the metrics are the study's
    names = {h.split(" [")[0] for h in header}
    assert {"understeer_gradient", "yaw_damping_ratio", "yaw_rate_overshoot", "roll_gradient"} <= names
    assert (tmp_path / "sweep.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    ("vary", "message"),
    [
        (
            "roll_stear_rear=0:1:3",
            "'roll_stear_rear' is not a Vehicle or Design field (did you mean 'roll_steer_rear'?)",
        ),
        ("roll_steer_rear=0:1", "expected NAME=LO:HI:N (three parts after '=', got 2)"),
        ("roll_steer_rear=0:1:one", "points = 'one': expected a whole number >= 2"),
        ("roll_steer_rear", "NAME alone needs a study variable"),
        ("cg_height=1 kg:2 kg:3", "--vary cg_height"),
    ],
)
def test_sweep_bad_vary_is_one_line(vary, message, capsys):
    assert main(["sweep", str(SEDAN), "--vary", vary, "--speed", "30"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("rolldesign sweep: error: ") and message in err


def test_pareto_writes_the_front_of_the_python_api(tmp_path, capsys):
    study_file = tmp_path / "study.toml"
    study_file.write_text(STUDY.format(car=SEDAN.as_posix()))
    args = ["pareto", str(study_file), "--first", "max:understeer_gradient", "--second", "min:roll_gradient",
            "--points", "3", "--out", str(tmp_path)]  # fmt: skip
    assert main(args) == 0
    out = capsys.readouterr().out
    assert out.startswith("Pareto front of understeer_gradient (maximize) against roll_gradient (minimize): 3 points")
    front = rd.pareto(
        rd.load_study(study_file),
        rd.Objective(metric="understeer_gradient", sense="maximize"),
        rd.Objective(metric="roll_gradient", sense="minimize"),
        points=3,
        progress=False,
    )
    header, rows = _csv(tmp_path / "pareto.csv")
    assert header[:4] == ["point", "understeer_gradient [rad/(m/s**2)]", "roll_gradient [rad/(m/s**2)]", "success"]
    np.testing.assert_allclose([float(r[1]) for r in rows], front.first, rtol=1e-9)
    np.testing.assert_allclose([float(r[2]) for r in rows], front.second, rtol=1e-9)
    assert [float(r[header.index("roll_steer_rear [rad/rad]")]) for r in rows] == pytest.approx(
        [r.design.roll_steer_rear for r in front.results], rel=1e-9
    )
    assert (tmp_path / "pareto.png").stat().st_size > 10_000


def test_pareto_needs_a_speed_for_a_speed_dependent_metric(tmp_path, capsys):
    study = EXAMPLES / "default_study.toml"
    assert main(["pareto", str(study), "--first", "understeer_gradient", "--second", "yaw_damping_ratio"]) == 2
    assert "--second yaw_damping_ratio: depends on the speed: give --speed" in capsys.readouterr().err
