"""Study files and `rolldesign optimize`: exit status 0 / 1 / 2, JSON, --out, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import SEDAN, STUDIES

import rolldesign as rd
from rolldesign.cli import main
from rolldesign.optimization import load_study

CAR = SEDAN.as_posix()


def _study(tmp_path, body: str):
    path = tmp_path / "study.toml"
    path.write_text(f'car = "{CAR}"\n{body}')
    return path


GOOD = """
[variables]
roll_steer_rear = [-0.1, 0.15]

[[target]]
metric = "understeer_gradient"
value = "2.5 deg/g"
"""


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            GOOD.replace('"understeer_gradient"', '"understeer_gradiant"'),
            "unknown metric 'understeer_gradiant' (did you mean 'understeer_gradient'?)",
        ),
        (GOOD.replace("roll_steer_rear =", "roll_steer_back ="), "'roll_steer_back' is not a design quantity"),
        (
            GOOD.replace("[-0.1, 0.15]", "[0.15, -0.1]"),
            "variables.roll_steer_rear = [0.15, -0.1]: expected lower < upper",
        ),
        (
            GOOD.replace('metric = "understeer_gradient"', 'metric = "damping_ratio"').replace('"2.5 deg/g"', "0.7"),
            "metric 'damping_ratio' depends on speed: give speed =",
        ),
        (
            GOOD.replace('metric = "understeer_gradient"', 'metric = "roll_angle"').replace('"2.5 deg/g"', '"2 deg"'),
            "metric 'roll_angle' is read at a lateral acceleration",
        ),
        (GOOD.replace('value = "2.5 deg/g"', 'value = "2.5 kg"'), "target #1.value = '2.5 kg': wrong unit"),
        (GOOD.replace('value = "2.5 deg/g"', "value = 1\nwieght = 2"), "unknown key 'wieght' (did you mean 'weight'?)"),
        (GOOD + '\n[[constraint]]\nmetric = "roll_gradient"\n', "constraint #1 (roll_gradient): give min, max or both"),
        (GOOD + '\n[[constraint]]\nmetric = "roll_gradient"\nmin = "5 deg/g"\nmax = "3 deg/g"\n', "min = "),
        (
            GOOD.replace("roll_steer_rear = [-0.1, 0.15]", "roll_stiffness_split = [0.2, 1.3]"),
            "expected bounds within [0, 1]",
        ),
        (
            GOOD.replace(
                "roll_steer_rear = [-0.1, 0.15]", "roll_stiffness_split = [0.4, 0.7]\nroll_stiffness_front = [1, 2]"
            ),
            "use either front/rear or total/split",
        ),
        ("[variables]\nroll_steer_rear = [-0.1, 0.15]\n", "nothing to optimise"),
    ],
)
def test_bad_study_files_exit_2_with_one_clear_line(tmp_path, body, message):
    path = _study(tmp_path, body)
    with pytest.raises(rd.InputError, match=None) as err:
        load_study(path)
    assert message in str(err.value)
    proc = subprocess.run(
        [sys.executable, "-m", "rolldesign.cli", "optimize", str(path)], capture_output=True, text=True
    )
    assert proc.returncode == 2
    assert message in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert proc.stdout == ""


def test_default_study_runs_without_arguments(capsys):
    assert main(["optimize"]) == 0
    out = capsys.readouterr().out
    assert "SOLVED" in out and "understeer_gradient" in out and "deg/g" in out and "kN*m/rad" in out


def test_json_output_and_out_folder(tmp_path, capsys):
    out_dir = tmp_path / "run"
    assert main(["optimize", str(STUDIES / "minimum_change_roll_cap.toml"), "--json", "--out", str(out_dir)]) == 0
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads((out_dir / "result.json").read_text())
    assert printed == saved
    assert printed["success"] is True and printed["status"] == "Solve_Succeeded"
    assert set(printed["design"]) == set(rd.Design.field_names())
    assert (out_dir / "design_change.png").stat().st_size > 10_000
    assert not [p for p in out_dir.iterdir() if p.name.startswith(".")]  # no temp files left


def test_infeasible_study_exits_1_and_still_reports(capsys):
    code = main(["optimize", str(STUDIES / "infeasible_roll_versus_understeer.toml")])
    assert code == 1
    out = capsys.readouterr().out
    assert "NOT SOLVED" in out and "misses by" in out


def test_out_must_be_a_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    proc = subprocess.run(
        [sys.executable, "-m", "rolldesign.cli", "optimize", "--out", str(blocker)], capture_output=True, text=True
    )
    assert proc.returncode == 2 and "exists and is not a folder" in proc.stderr


def test_starts_must_be_positive():
    proc = subprocess.run(
        [sys.executable, "-m", "rolldesign.cli", "optimize", "--starts", "0"], capture_output=True, text=True
    )
    assert proc.returncode == 2 and "must be at least 1" in proc.stderr
