"""A car on Magic Formula tyres from .tir files: reading, the linear car from the tyre, the a_y -> 0 limit,
bulk evaluation, the handling diagram, the optimiser and the `rolldesign tyre` command (docs/tyres.md)."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import rolldesign as rd
from rolldesign.car.tir import MagicFormulaTyres, read_tir
from rolldesign.car.tyre_input import linear_car
from rolldesign.cli import main
from rolldesign.errors import InputWarning
from rolldesign.model import geometry, magic_formula, nonlinear
from rolldesign.model.compiled import compiled_model, tyre_kind
from rolldesign.model.tyre import CarTyres
from rolldesign.optimization import load_study, optimize

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "rolldesign" / "examples"
TIR = EXAMPLES / "passenger_205_55R16.tir"
SEDAN_MF = EXAMPLES / "sedan_mf.toml"
G = 9.80665


@pytest.fixture(scope="module")
def mf_car():
    return rd.load(SEDAN_MF)


def static_loads(vehicle):
    return geometry.static_wheel_load_front(vehicle), geometry.static_wheel_load_rear(vehicle)


def test_the_car_reads_its_stiffnesses_off_the_tyre_file(mf_car):
    vehicle, _ = mf_car
    assert isinstance(vehicle.tyre, MagicFormulaTyres) and tyre_kind(vehicle) == "magic_formula_61"
    coefficients = read_tir(TIR)
    for axle, load in zip(("front", "rear"), static_loads(vehicle)):
        k, kc = magic_formula.stiffnesses(coefficients, load)
        assert getattr(vehicle, f"cornering_stiffness_{axle}") == k
        assert getattr(vehicle, f"camber_stiffness_{axle}") == kc
    assert vehicle.cornering_stiffness_front == pytest.approx(55.62e3, rel=1e-3)  # the file's header numbers
    assert vehicle.cornering_stiffness_rear == pytest.approx(45.18e3, rel=1e-3)


def car_text(vehicle_extra: str = "", tyre: str = 'file = "{tir}"') -> str:
    text = SEDAN_MF.read_text().replace('file = "passenger_205_55R16.tir"', tyre.format(tir=TIR))
    return text.replace('roll_damping = "6000 N*m*s/rad"', f'roll_damping = "6000 N*m*s/rad"\n{vehicle_extra}')


def test_given_stiffnesses_within_one_percent_are_accepted_silently(tmp_path, mf_car):
    path = tmp_path / "car.toml"
    path.write_text(car_text('cornering_stiffness_front = "55.4 kN/rad"\ncamber_stiffness_rear = "3.76 kN/rad"'))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vehicle, _ = rd.load(path)
    assert vehicle.cornering_stiffness_front == mf_car[0].cornering_stiffness_front  # the file's value
    assert vehicle.camber_stiffness_rear == mf_car[0].camber_stiffness_rear


def test_a_stiffness_off_by_more_than_one_percent_warns_in_one_line_and_the_file_wins(tmp_path, mf_car):
    path = tmp_path / "car.toml"
    path.write_text(car_text('cornering_stiffness_rear = "50 kN/rad"'))
    with pytest.warns(InputWarning) as caught:
        vehicle, _ = rd.load(path)
    (warning,) = caught
    message = str(warning.message)
    assert "\n" not in message
    assert re.search(
        r"cornering_stiffness_rear = 50000 N/rad differs by 10\.\d % from the tyre file's 45176\.6", message
    )
    assert "the file's value is used" in message
    assert vehicle.cornering_stiffness_rear == mf_car[0].cornering_stiffness_rear


def pac2002_file(tmp_path: Path) -> Path:
    text = (ROOT / "tests" / "data" / "pac2002_asymmetric.tir").read_text()
    path = tmp_path / "rear.tir"
    path.write_text(text)
    return path


def test_per_axle_files_and_mixed_versions(tmp_path):
    rear = pac2002_file(tmp_path)
    path = tmp_path / "car.toml"
    path.write_text(
        car_text(tyre=f'[tyre.front]\nfile = "{TIR}"\n[tyre.rear]\nfile = "rear.tir"').replace("[tyre]\n", "")
    )
    vehicle, design = rd.load(path)
    assert vehicle.tyre.families == ("6.1", "5.2") and tyre_kind(vehicle) == "magic_formula_61_52"
    k, _ = magic_formula.stiffnesses(read_tir(rear), static_loads(vehicle)[1])
    assert vehicle.cornering_stiffness_rear == k
    front, rear = vehicle.tyre.front, vehicle.tyre.rear
    tyres = CarTyres(magic_formula.kind_of(front), front.coefficients, magic_formula.kind_of(rear), rear.coefficients)
    for axle in ("front", "rear"):  # the steady state on the two kinds (the compiled kind is the same code)
        _, a_star = (float(x) for x in nonlinear.axle_limit(vehicle, design, tyres, axle))
        assert 0.5 * G < a_star < 1.3 * G


@pytest.mark.parametrize(
    "tyre, pattern",
    [
        ('file = "{tir}"\npeak_friction = 1.0', r"\[tyre\]: key 'peak_friction' cannot be combined with file"),
        ('[tyre.front]\nfile = "{tir}"', r"\[tyre\] names no \.tir file for the rear axle"),
        ("file = 3", r"tyre\.file = 3: expected the path of a \.tir file"),
        ('file = "missing.tir"', r"missing\.tir: no such file"),
        ('file = "{tir}"\n[tyre.rear]\nshape_factor = 1.2', r"\[tyre\.rear\]: key 'shape_factor' cannot be combined"),
    ],
)
def test_bad_tyre_tables_are_one_line_errors(tmp_path, tyre, pattern):
    path = tmp_path / "car.toml"
    text = car_text(tyre=tyre)
    if tyre.startswith("[tyre.front]"):
        text = text.replace("[tyre]\n", "")
    path.write_text(text)
    with pytest.raises(rd.InputError, match=pattern) as error:
        rd.load(path)
    assert "\n" not in str(error.value)


def test_a_broken_tir_file_names_its_file_and_line(tmp_path):
    broken = tmp_path / "broken.tir"
    broken.write_text(TIR.read_text().replace("PKY4                     = 2.0", "PKY4 = two"))
    path = tmp_path / "car.toml"
    path.write_text(car_text(tyre='file = "broken.tir"'))
    with pytest.raises(
        rd.InputError, match=r"broken\.tir:\d+: \[LATERAL_COEFFICIENTS\] PKY4 = 'two': expected a number"
    ):
        rd.load(path)


def test_at_zero_a_y_the_nonlinear_car_is_the_linear_car_built_from_the_file(mf_car):
    vehicle, design = mf_car
    names = ["understeer_gradient", "front_slip_angle", "steer_angle", "yaw_rate_gain", "natural_frequency"]
    nonlinear = rd.evaluate(vehicle, design, 30.0, metrics=names)
    linear = rd.evaluate(vehicle.replace(tyre=None), design, 30.0, metrics=names)
    assert nonlinear["understeer_gradient"] == pytest.approx(linear["understeer_gradient"], rel=1e-10)
    for name in names[1:]:
        assert nonlinear[name] == pytest.approx(linear[name], rel=1e-10, abs=1e-15), name
    small = rd.evaluate(vehicle, design, 30.0, 1e-4, metrics=names)
    assert small["front_slip_angle"] / 1e-4 == pytest.approx(
        rd.evaluate(vehicle.replace(tyre=None), design, 30.0, 1e-4, metrics=names)["front_slip_angle"] / 1e-4, rel=1e-6
    )


def test_the_compiled_model_takes_the_stiffnesses_from_the_tyre_at_each_cars_own_loads(mf_car):
    """Bulk evaluation over mass: each car's K, K_c are the curve's at its static loads (not the stored ones)."""
    vehicle, design = mf_car
    masses = np.array([1300.0, 1500.0, 1800.0])
    heavy = vehicle.replace(mass=masses, sprung_mass=masses * 0.9)
    bulk = rd.evaluate(heavy, design, 30.0, metrics=["understeer_gradient", "equivalent_stability_factor"])
    for i, mass in enumerate(masses):
        one = linear_car(vehicle.replace(mass=mass, sprung_mass=mass * 0.9)).replace(tyre=None)
        single = rd.evaluate(one, design, 30.0, metrics=["understeer_gradient"])
        assert bulk["understeer_gradient"][i] == pytest.approx(single["understeer_gradient"], rel=1e-9)


def test_bulk_evaluation_equals_single_evaluations(mf_car):
    vehicle, design = mf_car
    front = np.linspace(40e3, 80e3, 5)
    swept = design.replace(roll_stiffness_front=front, roll_stiffness_rear=100e3 - front)
    names = ["understeer_gradient", "lateral_acceleration_limit", "limit_balance", "front_slip_angle"]
    bulk = rd.evaluate(vehicle, swept, 27.8, 0.6 * G, metrics=names)
    assert bulk["steady_state_exists"].all()
    for i, k in enumerate(front):
        single = rd.evaluate(
            vehicle, design.replace(roll_stiffness_front=k, roll_stiffness_rear=100e3 - k), 27.8, 0.6 * G, metrics=names
        )
        for name in names:
            assert bulk[name][i] == pytest.approx(single[name], rel=1e-10), name
    assert np.all(np.diff(bulk["understeer_gradient"]) > 0)  # a front-biased split understeers more at 0.6 g


def test_handling_diagram_and_limit(mf_car):
    vehicle, design = mf_car
    diagram = rd.handling_diagram(vehicle, design, 27.8, points=21)
    limit = diagram.lateral_acceleration_limit
    assert 0.8 * G < limit < 1.1 * G
    assert diagram.limit_axle in ("front", "rear")
    angle = np.asarray(diagram["understeer_angle"])
    assert np.all(np.diff(angle) > 0) and angle[0] == 0.0
    with pytest.raises(rd.LimitExceededError):
        rd.evaluate(vehicle, design, 27.8, 1.02 * limit)


def test_compiled_kind_extends_the_linear_model():
    linear, mf = compiled_model("linear"), compiled_model("magic_formula_61")
    assert mf.names[: len(linear.names)] == linear.names
    assert mf.function.size_in("tyre") == (2 * len(magic_formula.MAGIC_FORMULA_61.parameter_names()), 1)


def test_an_optimisation_with_a_magic_formula_car():
    study = load_study(ROOT / "studies" / "roll_balance_mf.toml")
    assert tyre_kind(study.vehicle) == "magic_formula_61"
    result = optimize(study)
    assert result.success, result.report()
    check = rd.evaluate(study.vehicle, result.design, study.targets[0].speed or 27.8, 0.6 * G)
    assert rd.units.convert(check["understeer_gradient"], "rad/(m/s**2)", "deg/g") == pytest.approx(3.0, abs=1e-4)


def test_the_tyre_command_prints_the_stiffnesses_and_draws_the_curves(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["tyre", str(TIR), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "MF 6.1" in printed and "K [kN/rad]" in printed
    assert re.search(r"4\.00\s+53\.49\s+934\s+5\.200\s+1\.000", printed)  # FNOMIN: K = -PKY1 FNOMIN sin(2 atan(1/1.7))
    png = out / "tyre.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.glob(".*.tmp"))
    assert main(["tyre", str(TIR), "--loads", "3 kN", "5000"]) == 0
    assert re.search(r"3\.00\s+45\.20.*\n\s+5\.00\s+58\.42", capsys.readouterr().out)
    assert main(["tyre", str(EXAMPLES / "sedan.toml")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "sedan.toml:1:" in error and "not a tyre property file" in error
