"""What a new user trips over (issue 18): unit spellings, plausibility warnings, messages, the evaluate table."""

from __future__ import annotations

import math
import warnings

import pytest
from conftest import DEFAULT_STUDY, SEDAN, SEDAN_TYRES, STUDIES

import rolldesign as rd
from rolldesign import Constraint, Study, Target, Variable
from rolldesign.car.plausibility import RANGES, plausibility_message
from rolldesign.cli import main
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
    assert label("characteristic_speed") == "linear"
    # issue 13: the yaw-rate gain and the 3-DOF response are those of the model linearised at a_y
    assert label("yaw_rate_gain") == "a_y" and rows["yaw_damping_ratio"].split()[2] == "a_y"
    assert rows["damping_ratio"].split()[2] == "linear"  # no display unit: the label is the third column
    assert label("lateral_acceleration_limit") == "limit"
    assert rows["steady_state_exists"].split()[1] == "1" and rows["wheel_lift_front"].split()[1] == "0"


# --- progress bars -----------------------------------------------------------------------------------------


def test_progress_bars_are_tqdm_and_quiet_when_stderr_is_not_a_terminal(sedan, capsys):
    from rolldesign.optimization import load_study

    study = load_study(DEFAULT_STUDY)
    quiet = rd.optimize(study, starts=3, seed=1)  # stderr captured: not a terminal, no bar
    assert capsys.readouterr().err == ""
    shown = rd.optimize(study, starts=3, seed=1, progress=True)
    err = capsys.readouterr().err
    assert "starts" in err and "/3 " in err  # tqdm bar of 3 starts (leave=False clears it at the end)
    assert shown.design == quiet.design  # the bar changes nothing
    seen = []
    rd.sweep(*sedan, 30.0, {"roll_steer_rear": [0.0, 0.1]}, progress=lambda done, total: seen.append((done, total)))
    rd.sweep(*sedan, 30.0, {"roll_steer_rear": [0.0, 0.1]}, progress=True)
    assert seen == [(2, 2)] and "sweep" in capsys.readouterr().err


# --- reads beyond the tyres' limit -------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["target", "constraint"])
def test_a_read_beyond_the_limit_is_said_so_not_invalid_number(kind):
    from rolldesign.car.files import read_toml
    from rolldesign.optimization.study_file import study_from_dict

    data = read_toml(STUDIES / "roll_balance_tyres.toml")
    if kind == "target":
        data["target"][0]["lateral_acceleration"] = "1.2 g"
    else:
        data["constraint"][0]["lateral_acceleration"] = "1.2 g"
    study = study_from_dict(data, str(STUDIES / "roll_balance_tyres.toml"), STUDIES)
    result = rd.optimize(study)
    assert not result.success
    limit = rd.evaluate(study.vehicle, study.design, 30.0)["lateral_acceleration_limit"] / 9.80665
    assert result.message.startswith(f"{kind} ") and "1.2 g is beyond the steady-state limit of " in result.message
    assert f"{limit:.4g} g" in result.message  # the baseline's limit (the design shown may differ)
    assert "Invalid_Number" not in result.message and "least-violation" not in result.message
    assert "undefined   deg/g per" not in result.report()  # no derivative of an undefined value


# --- a variable no requirement depends on ------------------------------------------------------------------


@pytest.mark.parametrize(("method", "starts"), [("ipopt", 1), ("ipopt", 4), ("sqp", 4)])
def test_a_variable_without_effect_stays_at_its_baseline_and_the_report_says_why(sedan, method, starts):
    vehicle, design = sedan  # linear tyres: the split does not act on understeer or damping (theory section 9)
    variables = (
        Variable("roll_stiffness_split", 0.4, 0.8),
        Variable("roll_steer_rear", -0.1, 0.1),
        Variable("roll_stiffness_total", "60 kNm/rad", "160 kNm/rad"),
    )
    targets = (Target("understeer_gradient", "3 deg/g"), Target("damping_ratio", 0.75, speed="100 km/h"))
    study = Study(vehicle, design, variables, targets, objective=rd.Objective(change_weight=0.0))
    result = rd.optimize(study, method=method, starts=starts, seed=2)
    assert result.design.roll_stiffness_split == pytest.approx(design.roll_stiffness_split, rel=1e-12)
    (note,) = [n for n in result.notes if "no effect" in n]
    assert note.startswith("roll_stiffness_split has no effect") and "theory section 9" in note
    assert "left at its baseline 65 %" in note
    # the other variables act: they are not fixed, and the same study with tyres moves the split
    assert not any(n.startswith(("roll_steer_rear", "roll_stiffness_total")) for n in result.notes)
    tyred = study.replace(
        vehicle=rd.load(SEDAN_TYRES)[0],
        targets=(Target("understeer_gradient", "3 deg/g", lateral_acceleration="0.6 g"),),
    )
    assert not any("no effect" in n for n in rd.optimize(tyred).notes)


# --- figures -----------------------------------------------------------------------------------------------


def test_sensitivity_ranks_design_parameters_by_default_with_engineering_units(sedan):
    s = rd.sensitivity(*sedan, "100 km/h", metrics=["understeer_gradient", "damping_ratio"])
    design = s.ranked("understeer_gradient")
    assert design and all(name.startswith("design.") for name, _, _ in design)
    vehicle = s.ranked("understeer_gradient", parameters="vehicle")
    assert vehicle and all(name.startswith("vehicle.") for name, _, _ in vehicle)
    assert len(s.ranked("understeer_gradient", parameters="all")) == len(design) + len(vehicle)
    assert "vehicle.gravity" not in [name for name, _, _ in design]
    with pytest.raises(rd.InputError, match="parameters = 'cars'"):
        s.ranked("understeer_gradient", parameters="cars")
    # the derivative in display units: deg/g per deg/deg = d(rad per m/s^2)/d(rad/rad) * g * 180/pi
    j = s.parameters.index("design.roll_steer_rear")
    expected = s.derivatives[0, j] * 9.80665 * 180 / math.pi
    text = s.display_derivative("understeer_gradient", "design.roll_steer_rear")
    assert text.endswith(" deg/g per deg/deg") and float(text.split()[0]) == pytest.approx(expected, rel=1e-3)
    assert "design.roll_steer_rear" in s.table("understeer_gradient")


def _legend_labels(fig) -> list[str]:
    return [
        t.get_text()
        for legend in [*fig.legends, *(ax.get_legend() for ax in fig.axes)]
        if legend
        for t in legend.get_texts()
    ]


def test_sensitivity_figure_is_readable(sedan, tmp_path):
    s = rd.sensitivity(
        *sedan, "100 km/h", metrics=["understeer_gradient", "damping_ratio", "natural_frequency", "roll_gradient"]
    )
    fig = s.figure()
    width, height = fig.get_size_inches() * 120
    assert width <= 1800 and height <= 1400  # 2 x 2 panels, not one wide strip
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels and all(label.startswith("design.") for label in labels)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert any("deg/g per" in text for text in texts)  # the engineering-unit derivative at each bar
    assert len(fig.axes[0].get_xticks()) <= 7


def test_linear_handling_diagram_has_one_legend_entry_per_line(sedan):
    fig = rd.handling_diagram(*sedan, "100 km/h").figure()
    labels = _legend_labels(fig)
    assert len(labels) == 1 and labels[0].startswith("linear tyres (the linear model), A'l =")


def test_design_change_names_an_infeasible_design_honestly_and_draws_two_sided_constraints(sedan):
    from rolldesign.plots.optimum import design_change_figure

    vehicle, design = sedan
    study = Study(
        vehicle,
        design,
        (Variable("roll_stiffness_total", "60 kNm/rad", "160 kNm/rad"), Variable("roll_steer_rear", -0.1, 0.1)),
        constraints=(
            Constraint("roll_gradient", min="2 deg/g", max="2.5 deg/g"),
            Constraint("understeer_gradient", min="6 deg/g"),  # not reachable with these bounds
        ),
    )
    result = rd.optimize(study)
    assert not result.success
    fig = design_change_figure(study, result)
    assert "optimum" not in " ".join(_legend_labels(fig)) and "NOT optimal" in " ".join(_legend_labels(fig))
    rows = [t.get_text() for t in fig.axes[1].get_yticklabels()]
    assert any(row.startswith("2 <= roll_gradient <= 2.5 deg/g") for row in rows)
    variables = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert variables[0].startswith("roll_stiffness_total [60, 160] kN*m/rad\n100 -> ")  # physical values
    assert all(" -> " in row for row in rows)


def test_optimize_out_writes_before_and_after_overlays(tmp_path, capsys):
    assert main(["optimize", "--out", str(tmp_path)]) == 0
    for name in ("design_change.png", "handling_comparison.png", "step_comparison.png", "yaw_gain_comparison.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    assert "yaw_gain_comparison.png" in capsys.readouterr().out
