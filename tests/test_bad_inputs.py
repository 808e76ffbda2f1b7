"""Every bad input gets one clear line: exit status 2, the field, the value and what was expected.

Each case is a file (a car or a study, written from the bundled sedan with one change) or command-line
arguments, run through `rolldesign.cli.main` in-process; a few run as subprocesses to show that no
traceback reaches stderr. The Python API raises `InputError` with the same messages.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT, SEDAN

import rolldesign as rd
from rolldesign.cli import commands, main
from rolldesign.optimization import Constraint, Objective, Study, Target, Variable, load_study, optimize

CAR = SEDAN.read_text()
CAR_PATH = SEDAN.as_posix()
STUDY = f"""car = "{CAR_PATH}"

[variables]
roll_steer_rear = [-0.1, 0.15]

[[target]]
metric = "understeer_gradient"
value = "2.5 deg/g"
"""


def car(old: str, new: str) -> str:
    """The sedan with one line changed."""
    assert old in CAR, old
    return CAR.replace(old, new, 1)


def study(old: str, new: str) -> str:
    assert old in STUDY, old
    return STUDY.replace(old, new, 1)


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _one_error_line(err: str, command: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"rolldesign {command}: error: "), err
    assert "Traceback" not in err
    return lines[0]


# (case id, file content (str or bytes), expected regex of the one stderr line)
CAR_CASES = [
    ("nan", car('mass = "1500 kg"', "mass = nan"), r"vehicle\.mass = nan: expected a finite number"),
    ("inf", car('mass = "1500 kg"', "mass = inf"), r"vehicle\.mass = inf: expected a finite number"),
    ("-inf", car('track_rear = "1.54 m"', "track_rear = -inf"), r"vehicle\.track_rear = -inf: expected a finite"),
    (
        "nan unit",
        car('cg_height = "550 mm"', 'cg_height = "nan m"'),
        r"vehicle\.cg_height = 'nan m': expected a finite",
    ),
    ("inf unit", car('cg_height = "550 mm"', 'cg_height = "inf mm"'), r"vehicle\.cg_height = 'inf mm': expected a fin"),
    ("overflow", car('mass = "1500 kg"', 'mass = "1e400 kg"'), r"vehicle\.mass = '1e400 kg': expected a finite"),
    ("bool", car('mass = "1500 kg"', "mass = true"), r"vehicle\.mass = True: expected a number \(SI, kg\)"),
    ("list", car('mass = "1500 kg"', "mass = [1500]"), r"vehicle\.mass = \[1500\]: expected a number"),
    ("inline table", car('mass = "1500 kg"', "mass = {value = 1}"), r"vehicle\.mass = \{'value': 1\}: expected a num"),
    ("date", car('mass = "1500 kg"', "mass = 1979-05-27"), r"vehicle\.mass = datetime\.date\(1979, 5, 27\): expect"),
    ("no unit", car('mass = "1500 kg"', 'mass = "1500"'), r"vehicle\.mass = '1500': wrong unit, expected .*\[mass\]"),
    ("text", car('mass = "1500 kg"', 'mass = "heavy"'), r"vehicle\.mass = 'heavy': not a number with a unit"),
    ("wrong unit", car('cg_height = "550 mm"', 'cg_height = "550 kg"'), r"vehicle\.cg_height = '550 kg': wrong unit"),
    ("unknown unit", car('cg_height = "550 mm"', 'cg_height = "5 furlongz"'), r"'5 furlongz': not a number with a u"),
    ("mass 0", car('mass = "1500 kg"', "mass = 0"), r"vehicle\.mass = 0: expected a value > 0"),
    ("mass < 0", car('mass = "1500 kg"', 'mass = "-1500 kg"'), r"vehicle\.mass = '-1500 kg': expected a value > 0"),
    ("inertia 0", car('yaw_inertia = "2500 kg*m**2"', "yaw_inertia = 0"), r"vehicle\.yaw_inertia = 0: expected a va"),
    ("roll inertia", car('roll_inertia = "650 kg*m**2"', "roll_inertia = -1"), r"vehicle\.roll_inertia = -1: expec"),
    ("track 0", car('track_front = "1.55 m"', "track_front = 0"), r"vehicle\.track_front = 0: expected a value > 0"),
    ("l_f 0", car('cg_to_front_axle = "1.10 m"', "cg_to_front_axle = 0"), r"vehicle\.cg_to_front_axle = 0: expected"),
    ("l_r < 0", car('cg_to_rear_axle = "1.60 m"', 'cg_to_rear_axle = "-0.1 m"'), r"cg_to_rear_axle = '-0.1 m': exp"),
    ("K_f 0", car('cornering_stiffness_front = "55 kN/rad"', "cornering_stiffness_front = 0"), r"stiffness_front = 0"),
    (
        "K_c < 0",
        car('camber_stiffness_rear = "6.0 kN/rad"', "camber_stiffness_rear = -1"),
        r"= -1: expected a value >=",
    ),
    (
        "K_phi < 0",
        car('roll_stiffness_rear = "35 kN*m/rad"', "roll_stiffness_rear = -1"),
        r"design\.roll_stiffness_rear",
    ),
    (
        "K_phi 0",
        car('roll_stiffness_front = "65 kN*m/rad"', "roll_stiffness_front = 0").replace(
            'roll_stiffness_rear = "35 kN*m/rad"', "roll_stiffness_rear = 0"
        ),
        r"expected a total roll stiffness > 0",
    ),
    (
        "sprung > total",
        car('sprung_mass = "1350 kg"', 'sprung_mass = "1600 kg"'),
        r"sprung_mass = 1600: expected at mo",
    ),
    ("gravity", car("[vehicle]", "[vehicle]\ngravity = 0"), r"vehicle\.gravity = 0: expected a value > 0"),
    # 2 x 2.5 kN*m/rad: plausible per axle (no warning line), below m_S g h_s = 6.0 kN*m/rad
    (
        "roll unstable",
        car('roll_stiffness_front = "65 kN*m/rad"', 'roll_stiffness_front = "2.5 kN*m/rad"').replace(
            'roll_stiffness_rear = "35 kN*m/rad"', 'roll_stiffness_rear = "2.5 kN*m/rad"'
        ),
        r"statically unstable in roll: K_phi - m_S g h_s = -?[\d.e+]+ N\*m/rad, expected > 0",
    ),
    (
        "misspelt key",
        car("cg_height", "cg_heigth"),
        r"\[vehicle\]: unknown key 'cg_heigth' \(did you mean 'cg_height'\?\)",
    ),
    ("misspelt table", car("[design]", "[desing]"), r"unknown key 'desing' \(did you mean 'design'\?\)"),
    ("missing key", car('cg_height = "550 mm"', ""), r"\[vehicle\] is missing 'cg_height' \(sprung-mass CG height"),
    ("missing table", CAR[: CAR.index("[design]")], r"missing table \[design\]"),
    ("not a table", "vehicle = 3\n" + CAR[CAR.index("[design]") :], r"\[vehicle\] must be a table .*, got 3"),
    ("empty", "", r"x\.toml: the file is empty: expected \[vehicle\] and \[design\]"),
    ("comments only", "# nothing\n", r"the file is empty"),
    ("not utf-8", b'[vehicle]\nmass = "\xff kg"\n', r"x\.toml:2: byte 0xff is not UTF-8 text"),
    ("syntax", car('mass = "1500 kg"', "mass = = 1"), r"x\.toml:5:8: not valid TOML: Invalid value"),
    ("unterminated", car('mass = "1500 kg"', 'mass = "1500 kg'), r"x\.toml:5:\d+: not valid TOML"),
    ("duplicate", CAR + "\n[vehicle]\nmass = 1\n", r"x\.toml:\d+:\d+: not valid TOML: Cannot declare"),
    ("tyre key", CAR + "\n[tyre]\npeak_frition = 1\n", r"\[tyre\]: unknown key 'peak_frition' \(did you mean 'peak_f"),
    (
        "tyre value",
        CAR + "\n[tyre]\npeak_friction = 1\nstiffness_peak_load = 7000\nshape_factor = 3\n",
        r"tyre\.shape_factor = 3: expected 1 < value < 2",
    ),
    ("tyre missing", CAR + "\n[tyre]\npeak_friction = 1\n", r"\[tyre\] is missing 'stiffness_peak_load'"),
    ("car not str", "car = 3\n", r"car = 3: expected the path of a car file"),
    ("car missing", 'car = "nowhere.toml"\n', r"nowhere\.toml: no such file"),
    ("car NUL in name", 'car = "\\u0000"\n', r"not a usable file name"),  # found by test_fuzz
]


@pytest.mark.parametrize(("content", "expected"), [c[1:] for c in CAR_CASES], ids=[c[0] for c in CAR_CASES])
def test_bad_car_file_exits_2_with_one_line(tmp_path, capsys, content, expected):
    path = tmp_path / "x.toml"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    code, out, err = _run(["evaluate", str(path), "--speed", "100 km/h"], capsys)
    assert code == 2 and out == ""
    line = _one_error_line(err, "evaluate")
    assert re.search(expected, line), line
    with pytest.raises(rd.RolldesignError, match=expected):
        rd.evaluate(*rd.load(path), "100 km/h")


STUDY_CASES = [
    (
        "unknown metric",
        study('"understeer_gradient"', '"understeer_gradiant"'),
        r"target #1: unknown metric 'understeer_gradiant' \(did you mean 'understeer_gradient'\?\)",
    ),
    (
        "metric not str",
        study('metric = "understeer_gradient"', 'metric = ["x"]'),
        r"target #1: metric = \['x'\]: expected a metric name",
    ),
    (
        "objective metric",
        STUDY + '[objective]\nminimize = "rol_gradient"\n',
        r"objective\.minimize: unknown metric 'rol_gradient' \(did you mean 'roll_gradient'\?\)",
    ),
    (
        "constraint metric",
        STUDY + '[[constraint]]\nmetric = "roll_gradent"\nmax = 1\n',
        r"constraint #1: unknown metric 'roll_gradent' \(did you mean 'roll_gradient'\?\)",
    ),
    (
        "unknown variable",
        study("roll_steer_rear =", "roll_steer_back ="),
        r"'roll_steer_back' is not a design quantity \(did you mean 'roll_steer_rear'\?\)",
    ),
    (
        "lower > upper",
        study("[-0.1, 0.15]", "[0.15, -0.1]"),
        r"variables\.roll_steer_rear = \[0\.15, -0\.1\]: expected lo",
    ),
    ("lower = upper", study("[-0.1, 0.15]", "[0.1, 0.1]"), r"= \[0\.1, 0\.1\]: expected lower < upper"),
    (
        "bounds units",
        study("roll_steer_rear = [-0.1, 0.15]", 'roll_centre_height_front = ["150 mm", "10 mm"]'),
        r"variables\.roll_centre_height_front = \['150 mm', '10 mm'\]: expected lower < upper",
    ),
    ("bound nan", study("[-0.1, 0.15]", "[nan, 0.15]"), r"variables\.roll_steer_rear\[0\] = nan: expected a finite"),
    (
        "bound unit",
        study("roll_steer_rear = [-0.1, 0.15]", 'roll_centre_height_front = ["0 kg", "1 m"]'),
        r"variables\.roll_centre_height_front\[0\] = '0 kg': wrong unit",
    ),
    (
        "bounds shape",
        study("[-0.1, 0.15]", "[0.1]"),
        r"variables\.roll_steer_rear = \[0\.1\]: expected \[lower, upper\]",
    ),
    (
        "split bounds",
        study("roll_steer_rear = [-0.1, 0.15]", "roll_stiffness_split = [0.2, 1.3]"),
        r"roll_stiffness_split = \[0\.2, 1\.3\]: expected bounds within \[0, 1\]",
    ),
    ("no variables", STUDY.replace("roll_steer_rear = [-0.1, 0.15]", ""), r"the study varies nothing"),
    (
        "needs speed",
        study('metric = "understeer_gradient"', 'metric = "damping_ratio"').replace('"2.5 deg/g"', "0.7"),
        r"metric 'damping_ratio' depends on speed: give speed =",
    ),
    (
        "speed 0",
        study('value = "2.5 deg/g"', 'value = "2.5 deg/g"\nspeed = 0'),
        r"target #1\.speed = 0: expected a forw",
    ),
    (
        "speed < 0",
        study('value = "2.5 deg/g"', 'value = "2.5 deg/g"\nspeed = "-3 km/h"'),
        r"target #1\.speed = '-3 km/h': expected a forward speed > 0",
    ),
    ("value unit", study('value = "2.5 deg/g"', 'value = "2.5 kg"'), r"target #1\.value = '2\.5 kg': wrong unit"),
    ("value nan", study('value = "2.5 deg/g"', "value = nan"), r"target #1\.value = nan: expected a finite number"),
    ("weight < 0", study('value = "2.5 deg/g"', 'value = "2.5 deg/g"\nweight = -1'), r"weight = -1: expected a weigh"),
    ("target key", study('value = "2.5 deg/g"', 'value = "2.5 deg/g"\nwieght = 2'), r"unknown key 'wieght' \(did you"),
    ("target value", study('value = "2.5 deg/g"', ""), r"target #1: needs metric = \.\.\. and value = \.\.\."),
    (
        "min > max",
        STUDY + '[[constraint]]\nmetric = "roll_gradient"\nmin = "5 deg/g"\nmax = "3 deg/g"\n',
        r"constraint #1 \(roll_gradient\): min = '5 deg/g' > max = '3 deg/g': expected min <= max",
    ),
    ("no bound", STUDY + '[[constraint]]\nmetric = "roll_gradient"\n', r"constraint #1 \(roll_gradient\): give min"),
    (
        "tyre metric",
        study('metric = "understeer_gradient"', 'metric = "limit_balance"').replace('"2.5 deg/g"', "0.1"),
        r"metric 'limit_balance' needs load-sensitive tyres",
    ),
    (
        "both senses",
        STUDY + '[objective]\nminimize = "roll_gradient"\nmaximize = "roll_gradient"\n',
        r"\[objective\]: give minimize or maximize, not both",
    ),
    ("car and vehicle", STUDY + "[vehicle]\nmass = 1\n", r"vehicle.sprung_mass = 1350: expected at most vehicle.mass"),
    ("override", STUDY + '[design]\nroll_steer_rear = "x"\n', r"design\.roll_steer_rear = 'x': not a number with a u"),
]


@pytest.mark.parametrize(("content", "expected"), [c[1:] for c in STUDY_CASES], ids=[c[0] for c in STUDY_CASES])
def test_bad_study_file_exits_2_with_one_line(tmp_path, capsys, content, expected):
    path = tmp_path / "study.toml"
    path.write_text(content)
    code, out, err = _run(["optimize", str(path)], capsys)
    assert code == 2 and out == ""
    line = _one_error_line(err, "optimize")
    assert re.search(expected, line), line
    with pytest.raises(rd.InputError, match=expected):
        load_study(path)


ARG_CASES = [
    (["evaluate", CAR_PATH, "--speed", "0"], r"speed = 0 m/s: expected a forward speed > 0"),
    (["evaluate", CAR_PATH, "--speed", "-20 km/h"], r"expected a forward speed > 0"),
    (["evaluate", CAR_PATH, "--speed", "nan"], r"speed = nan: expected a finite number"),
    (["evaluate", CAR_PATH, "--speed", "inf km/h"], r"speed = 'inf km/h': expected a finite number"),
    (["evaluate", CAR_PATH, "--speed", "20 kg"], r"speed = '20 kg': wrong unit, expected .* 'm/s'"),
    (["evaluate", CAR_PATH, "--speed", "fast"], r"speed = 'fast': not a number with a unit"),
    (["evaluate", CAR_PATH, "--speed", "20", "--lateral-acceleration", "nan g"], r"lateral_acceleration = 'nan g'"),
    (["evaluate", CAR_PATH, "--speed", "20", "--lateral-acceleration", "3 m"], r"lateral_acceleration = '3 m': wrong"),
    (["evaluate", str(ROOT), "--speed", "20"], r": is a directory, expected a TOML file"),
    (["evaluate", "missing.toml", "--speed", "20"], r"missing\.toml: no such file"),
    (["evaluate", CAR_PATH], r"the following arguments are required: --speed"),
    (["optimize", "--starts", "0"], r"argument --starts: 0 must be at least 1"),
    (["optimize", "--seed", "-1"], r"argument --seed: -1 must be at least 0"),
    (["optimize", "--seed", "x"], r"argument --seed: 'x' is not a whole number"),
    (["optimize", str(ROOT / "studies")], r"studies: is a directory, expected a TOML file"),
    (["optimize", "--out", CAR_PATH], r"--out .*sedan\.toml: exists and is not a folder"),
    (["sensitivity", CAR_PATH, "--speed", "20", "--metrics", "roll_gradent"], r"unknown metric 'roll_gradent' \(did"),
    (
        ["handling", CAR_PATH, "--speed", "20", "--out", "h", "--max-lateral-acceleration", "0"],
        r"--max-lateral-acceleration = 0\.0: expected a lateral acceleration > 0",
    ),
    (
        ["handling", CAR_PATH, "--speed", "20", "--out", "h", "--points", "1"],
        r"argument --points: 1 must be at least 2",
    ),
    (["handling", CAR_PATH, "--speed", "20", "--out", "h", "--points", "10000000"], r"10000000 must be at most 100000"),
    (["response", CAR_PATH, "--speed", "0 km/h"], r"speed = '0 km/h': expected a forward speed > 0"),
    (["frobnicate"], r"invalid choice: 'frobnicate'"),
]


@pytest.mark.parametrize(("argv", "expected"), ARG_CASES, ids=[" ".join(a[0:1] + a[2:]) for a, _ in ARG_CASES])
def test_bad_arguments_exit_2_with_one_line(tmp_path, monkeypatch, capsys, argv, expected):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(argv, capsys)
    assert code == 2 and out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert re.search(expected, lines[0]), lines[0]
    assert not (tmp_path / "h").exists()  # nothing written for a bad input


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["evaluate", "{car}", "--speed", "20"], r"^rolldesign evaluate: error: .*x\.toml:1: byte 0xff is not UTF-8"),
        (["optimize", "{car}"], r"^rolldesign optimize: error: .*x\.toml:1: byte 0xff is not UTF-8"),
        (["evaluate", CAR_PATH, "--speed", "nan km/h"], r"^rolldesign evaluate: error: speed = 'nan km/h'"),
    ],
)
def test_no_traceback_reaches_stderr_of_the_real_command(tmp_path, argv, expected):
    path = tmp_path / "x.toml"
    path.write_bytes(b"\xff\xfe[vehicle]\n")
    argv = [a.replace("{car}", str(path)) for a in argv]
    proc = subprocess.run([sys.executable, "-m", "rolldesign.cli", *argv], capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert re.search(expected, proc.stderr), proc.stderr


def test_debug_shows_the_traceback(tmp_path):
    argv = ["evaluate", "missing.toml", "--speed", "20"]
    for debug in (["--debug", *argv], [*argv, "--debug"]):
        proc = subprocess.run(
            [sys.executable, "-m", "rolldesign.cli", *debug], capture_output=True, text=True, cwd=tmp_path
        )
        assert proc.returncode == 1
        assert "Traceback (most recent call last)" in proc.stderr
        assert "rolldesign.errors.InputError: missing.toml: no such file" in proc.stderr


def _crash(args):
    raise ZeroDivisionError("float division\nby zero")


def test_a_bug_is_one_line_internal_error_exit_1(monkeypatch, capsys):
    monkeypatch.setattr(commands, "_cmd_evaluate", _crash)
    code, out, err = _run(["evaluate", CAR_PATH, "--speed", "20"], capsys)
    assert code == 1 and out == ""
    assert err == (
        "rolldesign evaluate: internal error: ZeroDivisionError: float division by zero "
        "(run with --debug for the traceback)\n"
    )
    with pytest.raises(ZeroDivisionError):
        main(["--debug", "evaluate", CAR_PATH, "--speed", "20"])


def test_keyboard_interrupt_is_one_line_exit_130(monkeypatch, capsys):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(commands, "_cmd_optimize", interrupted)
    code, out, err = _run(["optimize"], capsys)
    assert (code, out, err) == (130, "", "rolldesign optimize: interrupted\n")


def test_help_exits_0(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "--debug" in out and "130 interrupted" in " ".join(out.split())


# The Python API: the same one-line InputErrors, never a TypeError/AttributeError from deep inside.
VEHICLE, DESIGN = rd.load(SEDAN)
GOOD_VARIABLE = Variable("roll_steer_rear", -0.1, 0.15)
GOOD_TARGET = Target("understeer_gradient", "2.5 deg/g")

API_CASES = [
    ("huge int", lambda: VEHICLE.replace(mass=10**400), r"vehicle\.mass = <an integer beyond the float range>: exp"),
    ("numpy bool", lambda: VEHICLE.replace(mass=np.bool_(True)), r"vehicle\.mass = .*True.*: expected a number"),
    ("None", lambda: VEHICLE.replace(cg_height=None), r"vehicle\.cg_height = None: expected a number"),
    ("complex", lambda: VEHICLE.replace(cg_height=1j), r"vehicle\.cg_height = 1j: expected a number"),
    ("replace typo", lambda: DESIGN.replace(roll_stifness_front=1), r"design: unknown field 'roll_stifness_front' \(d"),
    ("unknown field", lambda: rd.Design(**DESIGN.to_dict(), camber_front=1), r"design: unknown field 'camber_front'"),
    ("missing field", lambda: rd.Vehicle(mass=1500), r"vehicle: missing 13 fields: 'sprung_mass' .*'roll_damping'"),
    (
        "tyre type",
        lambda: VEHICLE.replace(tyre="pacejka"),
        r"vehicle\.tyre = 'pacejka': expected a TyreModel, MagicFormulaTyres or None",
    ),
    ("load type", lambda: rd.load(None), r"path = None: expected the path of a TOML file"),
    ("load_study type", lambda: load_study(3), r"path = 3: expected the path of a TOML file"),
    ("variable bounds", lambda: Variable("roll_steer_rear", 0.2, 0.1), r"= \[0\.2, 0\.1\]: expected lower < upper"),
    ("variable name", lambda: Variable(["x"], 0, 1), r"variables: \['x'\] is not a design quantity"),
    ("target metric", lambda: Target(None, 1.0), r"target: metric = None: expected a metric name \(a string\)"),
    ("constraint metric", lambda: Constraint(["roll_gradient"], max=1.0), r"constraint: metric = \['roll_gradient'\]"),
    ("objective metric", lambda: Objective(metric=3), r"objective\.minimize: metric = 3: expected a metric name"),
    ("objective sense", lambda: Objective(sense="max"), r"objective\.sense = 'max': expected 'minimize' or 'maxi"),
    (
        "study vehicle",
        lambda: Study("car", DESIGN, (GOOD_VARIABLE,), (GOOD_TARGET,)),
        r"study\.vehicle: expected a Veh",
    ),
    ("study design", lambda: Study(VEHICLE, None, (GOOD_VARIABLE,), (GOOD_TARGET,)), r"study\.design: expected a De"),
    (
        "study variables",
        lambda: Study(VEHICLE, DESIGN, ("roll_steer_rear",), (GOOD_TARGET,)),
        r"study\.variables: expected Variable items, got str 'roll_steer_rear'",
    ),
    (
        "study targets",
        lambda: Study(VEHICLE, DESIGN, (GOOD_VARIABLE,), GOOD_TARGET),
        r"study\.targets: expected a sequence of Target, got Target",
    ),
    (
        "study objective",
        lambda: Study(VEHICLE, DESIGN, (GOOD_VARIABLE,), (GOOD_TARGET,), objective="min"),
        r"study\.objective: expected an Objective, got str",
    ),
    ("optimize study", lambda: optimize("study.toml"), r"study: expected a Study, got str"),
    (
        "starts str",
        lambda: optimize(Study(VEHICLE, DESIGN, (GOOD_VARIABLE,), (GOOD_TARGET,)), starts="3"),
        r"starts = '3': expected a whole number >= 1",
    ),
    (
        "starts float",
        lambda: optimize(Study(VEHICLE, DESIGN, (GOOD_VARIABLE,), (GOOD_TARGET,)), starts=2.5),
        r"starts = 2\.5: expected a whole number >= 1",
    ),
    (
        "seed < 0",
        lambda: optimize(Study(VEHICLE, DESIGN, (GOOD_VARIABLE,), (GOOD_TARGET,)), starts=2, seed=-1),
        r"seed = -1: expected a whole number >= 0",
    ),
    ("speed list", lambda: rd.evaluate(VEHICLE, DESIGN, [20.0]), r"speed = \[20\.0\]: expected a number \(SI, m/s\)"),
]


@pytest.mark.parametrize("make", [c[1] for c in API_CASES], ids=[c[0] for c in API_CASES])
def test_bad_python_arguments_raise_one_line_input_errors(make):
    expected = next(c[2] for c in API_CASES if c[1] is make)
    with pytest.raises(rd.InputError, match=expected) as err:
        make()
    assert "\n" not in str(err.value)


def test_numpy_scalars_are_numbers():
    vehicle = VEHICLE.replace(mass=np.int64(1500), cg_height=np.float32(0.5))
    assert vehicle.mass == 1500.0 and type(vehicle.mass) is float
    assert vehicle.cg_height == pytest.approx(0.5) and type(vehicle.cg_height) is float
    assert json.dumps(vehicle.to_dict())  # plain floats, JSON-ready
