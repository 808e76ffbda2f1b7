"""The design optimiser: bundled studies, independent constraint checks, known answers, diagnosis."""

from __future__ import annotations

import math

import pytest
from conftest import DEFAULT_STUDY, SEDAN_TYRES, STUDIES

import rolldesign as rd
from rolldesign.optimization import Constraint, Objective, Study, Target, Variable, load_study, optimize
from rolldesign.optimization.problem import Problem
from rolldesign.units import convert

DEFAULT = DEFAULT_STUDY


def _holds(constraint: Constraint, value: float, tol: float = 1e-6) -> bool:
    scale = max(abs(b) for b in (constraint.min, constraint.max, 1e-12) if b is not None)
    low = constraint.min is None or value >= constraint.min - tol * scale
    high = constraint.max is None or value <= constraint.max + tol * scale
    return low and high


def _reevaluate(study: Study, result) -> list[float]:
    """Each constraint's metric at the returned design, through rd.evaluate (not the NLP graph), on the
    study's own vehicle (its tyres) with only the varied fields taken from the result."""
    vehicle = study.vehicle.replace(roll_damping=result.vehicle.roll_damping)
    return [
        rd.evaluate(vehicle, result.design, c.speed or 27.0, c.lateral_acceleration or 0.0)[c.metric]
        for c in study.constraints
    ]


@pytest.mark.parametrize(
    "path",
    [
        DEFAULT,
        STUDIES / "understeer_and_damping.toml",
        STUDIES / "roll_balance_tyres.toml",
        STUDIES / "transient_roll_damping.toml",
    ],
)
def test_target_studies_hit_their_targets_and_hold_their_constraints(path):
    study = load_study(path)
    result = optimize(study)
    assert result.success and result.status == "Solve_Succeeded"
    assert result.iterations < 60
    vehicle = study.vehicle.replace(roll_damping=result.vehicle.roll_damping)
    for target, spec in zip(result.targets, study.targets):
        assert target.achieved == pytest.approx(target.requested, rel=1e-3)
        again = rd.evaluate(vehicle, result.design, spec.speed or 27.0, spec.lateral_acceleration or 0.0)
        assert again[spec.metric] == pytest.approx(target.requested, rel=1e-3)
    for constraint, value in zip(study.constraints, _reevaluate(study, result)):
        assert _holds(constraint, value)


def test_default_study_constraints_by_hand():
    """Roll gradient (6.1) and inner-wheel loads (6.4-6.5) recomputed from the theory sheet in the test."""
    study = load_study(DEFAULT)
    result = optimize(study)
    v, d = result.vehicle, result.design
    l = v.cg_to_front_axle + v.cg_to_rear_axle
    h_s = (
        v.cg_height
        - (d.roll_centre_height_front * v.cg_to_rear_axle + d.roll_centre_height_rear * v.cg_to_front_axle) / l
    )
    k_eff = d.roll_stiffness_front + d.roll_stiffness_rear - v.sprung_mass * v.gravity * h_s
    roll_gradient = v.sprung_mass * h_s / k_eff
    assert convert(roll_gradient, "rad/(m/s**2)", "deg/g") <= 5.0 + 1e-6
    a_y = 0.8 * 9.80665
    dw_front = (
        v.sprung_mass
        / v.track_front
        * (d.roll_stiffness_front * h_s / k_eff + v.cg_to_rear_axle * d.roll_centre_height_front / l)
    )
    assert v.mass * v.gravity * v.cg_to_rear_axle / (2 * l) - dw_front * a_y >= 0
    assert result.design.roll_stiffness_split == pytest.approx(study.design.roll_stiffness_split, abs=1e-6)


def test_minimum_change_study_moves_the_baseline_only_as_far_as_the_roll_cap_needs():
    study = load_study(STUDIES / "minimum_change_roll_cap.toml")
    result = optimize(study)
    assert result.success
    roll = next(c for c in result.constraints if c.metric == "roll_gradient")
    assert roll.active and roll.value == pytest.approx(roll.max, rel=1e-6)
    assert roll.multiplier > 0  # the upper bound binds (CasADi sign convention)
    for constraint, value in zip(study.constraints, _reevaluate(study, result)):
        assert _holds(constraint, value)
    # every variable moved towards more roll stiffness / higher roll centres, none to a bound
    for name in ("roll_stiffness_front", "roll_stiffness_rear", "roll_centre_height_front", "roll_centre_height_rear"):
        assert getattr(result.design, name) > getattr(study.design, name)


def test_infeasible_study_names_the_conflict_and_the_least_violation():
    study = load_study(STUDIES / "infeasible_roll_versus_understeer.toml")
    result = optimize(study)
    assert not result.success
    assert [c.metric for c in result.conflicts] == ["understeer_gradient"]
    missed = result.conflicts[0]
    assert missed.violation > convert(1.0, "deg/g", "rad/(m/s**2)")
    assert missed.violation == pytest.approx(missed.min - missed.value, rel=1e-9)
    assert "understeer_gradient >= 4 deg/g misses by" in result.message
    assert "roll_gradient <= 3 deg/g" in result.message
    # the least-violation design really holds the other constraint
    assert _holds(study.constraints[0], _reevaluate(study, result)[0])
    # relax the cap: the same structure is re-solved without a rebuild and becomes feasible
    builds = Problem.builds
    relaxed = study.replace(constraints=(study.constraints[0], Constraint("understeer_gradient", min="2.5 deg/g")))
    assert optimize(relaxed).success
    assert Problem.builds == builds


def test_competing_targets_are_explained():
    result = optimize(load_study(STUDIES / "competing_targets.toml"))
    assert result.success  # feasible, but the targets cannot both be met
    assert all(abs(t.error) > 1e-3 * abs(t.requested) for t in result.targets)
    assert any("depend on the design only through the equivalent stability factor A'" in n for n in result.notes)


def test_known_answer_is_recovered_from_elsewhere(sedan):
    vehicle, baseline = sedan
    answer = baseline.replace(roll_steer_rear=0.09, camber_rate_front=0.85, roll_stiffness_rear=48e3)
    at = rd.evaluate(vehicle, answer, 100 / 3.6)
    study = Study(
        vehicle,
        baseline,
        variables=(
            Variable("roll_steer_rear", -0.1, 0.15),
            Variable("camber_rate_front", 0, 1),
            Variable("roll_stiffness_rear", "20 kN*m/rad", "80 kN*m/rad"),
        ),
        targets=(
            Target("understeer_gradient", at["understeer_gradient"]),
            Target("damping_ratio", at["damping_ratio"], speed=100 / 3.6),
            Target("roll_gradient", at["roll_gradient"]),
        ),
    )
    result = optimize(study)
    assert result.success and result.iterations < 40
    assert result.design.roll_steer_rear == pytest.approx(0.09, rel=1e-6)
    assert result.design.camber_rate_front == pytest.approx(0.85, rel=1e-6)
    assert result.design.roll_stiffness_rear == pytest.approx(48e3, rel=1e-6)
    assert result.objective == pytest.approx(0.0, abs=1e-12)


def test_resolving_with_new_numbers_reuses_the_built_solver():
    study = load_study(DEFAULT)
    optimize(study)
    builds = Problem.builds
    for value in ("2.2 deg/g", "2.7 deg/g"):
        targets = (Target("understeer_gradient", value), *study.targets[1:])
        result = optimize(study.replace(targets=targets))
        assert result.success
        requested = convert(float(value.split()[0]), "deg/g", "rad/(m/s**2)")
        assert result.targets[0].achieved == pytest.approx(requested, rel=1e-2)
    assert Problem.builds == builds


def test_multistart_reports_the_best_and_how_many_reached_it():
    study = load_study(DEFAULT)
    single = optimize(study)
    multi = optimize(study, starts=6, seed=3)
    assert multi.success and multi.starts == 6
    assert 1 <= multi.starts_reached <= 6
    assert multi.objective <= single.objective + 1e-9
    with pytest.raises(rd.InputError, match="starts = 0"):
        optimize(study, starts=0)


def test_split_parametrisation_and_maximise_objective(sedan):
    vehicle, baseline = sedan
    study = Study(
        vehicle,
        baseline,
        variables=(
            Variable("roll_stiffness_split", 0.4, 0.7),
            Variable("roll_stiffness_total", 6e4, 1.6e5),
            Variable("roll_centre_height_rear", 0.0, 0.2),
        ),
        constraints=(Constraint("roll_gradient", max="4 deg/g"),),
        objective=Objective(metric="wheel_lift_lateral_acceleration_front", sense="maximize"),
    )
    result = optimize(study)
    assert result.success
    d = result.design
    assert d.roll_stiffness_front + d.roll_stiffness_rear == pytest.approx(d.roll_stiffness_total)
    # front wheel lift is pushed out by less front load transfer (6.4): the smallest front share, the
    # stiffest total (elastic part K_phi_f h_s / K_phi' falls) and the highest rear roll centre (h_s falls)
    assert d.roll_stiffness_split == pytest.approx(0.4, abs=1e-9)
    assert d.roll_stiffness_total == pytest.approx(1.6e5, rel=1e-9)
    assert d.roll_centre_height_rear == pytest.approx(0.2, rel=1e-9)
    best = rd.evaluate(vehicle, d, 20.0)["wheel_lift_lateral_acceleration_front"]
    assert best > rd.evaluate(vehicle, baseline, 20.0)["wheel_lift_lateral_acceleration_front"]


def test_result_to_dict_has_the_documented_keys():
    result = optimize(load_study(DEFAULT))
    data = result.to_dict()
    for key in ("success", "status", "design", "metrics", "targets", "constraints"):
        assert key in data
    assert set(data["design"]) == set(rd.Design.field_names())
    assert {"requested", "achieved", "error"} <= set(data["targets"][0])
    assert {"min", "max", "value", "margin", "active", "multiplier"} <= set(data["constraints"][0])
    assert math.isfinite(data["solve_time"]) and data["iterations"] == result.iterations


def test_post_optimal_sensitivities_match_finite_differences_of_resolves():
    study = load_study(STUDIES / "minimum_change_roll_cap.toml")
    base = optimize(study)
    cap = study.constraints[0]
    cost = next(r for r in base.requirement_sensitivities if r.requirement == "max roll_gradient")
    h = 1e-4 * cap.max
    moved = optimize(study.replace(constraints=(Constraint("roll_gradient", max=cap.max + h), *study.constraints[1:])))
    assert cost.derivative == pytest.approx((moved.objective - base.objective) / h, rel=1e-3)
    assert cost.derivative < 0  # relaxing the cap lowers the change needed

    targets = load_study(DEFAULT)
    base = optimize(targets)
    first = targets.targets[0]
    cost = next(r for r in base.requirement_sensitivities if r.requirement == "target understeer_gradient")
    h = 1e-4 * first.value
    moved = optimize(targets.replace(targets=(Target(first.metric, first.value + h), *targets.targets[1:])))
    assert cost.derivative == pytest.approx((moved.objective - base.objective) / h, rel=2e-2)


def test_with_load_sensitive_tyres_the_split_moves_understeer_and_without_it_does_not():
    study = load_study(STUDIES / "roll_balance_tyres.toml")
    result = optimize(study)
    split = dict(((result.targets[i].metric, name), d) for i, name, d in result.target_gradients)
    per_percent = convert(split[("understeer_gradient", "roll_stiffness_split")], "rad/(m/s**2)", "deg/g") / 100
    assert per_percent > 0.05  # deg/g of understeer at 0.6 g per % of front roll-stiffness share
    assert "roll_stiffness_split" in result.report() and "How each variable moves each target" in result.report()
    linear = optimize(study.replace(vehicle=study.vehicle.replace(tyre=None)))
    split = dict(((linear.targets[i].metric, name), d) for i, name, d in linear.target_gradients)
    assert split[("understeer_gradient", "roll_stiffness_split")] == 0.0


def test_tyre_only_metric_on_a_linear_car_is_a_clear_error(sedan):
    vehicle, design = sedan
    with pytest.raises(rd.InputError, match="'lateral_acceleration_limit' needs load-sensitive tyres"):
        Study(
            vehicle,
            design,
            variables=(Variable("roll_steer_rear", 0, 0.1),),
            constraints=(Constraint("lateral_acceleration_limit", min="0.8 g"),),
        )


def test_multistart_in_worker_processes_gives_the_serial_answer():
    study = load_study(DEFAULT)
    serial = optimize(study, starts=4, seed=2)
    parallel = optimize(study, starts=4, seed=2, workers=2)
    assert parallel.objective == serial.objective
    assert parallel.starts_reached == serial.starts_reached and parallel.design == serial.design
    with pytest.raises(rd.InputError, match="workers = 0"):
        optimize(study, starts=2, workers=0)


def test_a_study_beyond_the_reachable_limit_is_reported_not_raised():
    vehicle, design = rd.load(SEDAN_TYRES)
    study = Study(
        vehicle,
        design,
        variables=(Variable("roll_stiffness_split", 0.4, 0.75), Variable("roll_centre_height_rear", 0.0, 0.2)),
        constraints=(Constraint("understeer_gradient", max="8 deg/g", lateral_acceleration="0.99 g"),),
    )
    result = optimize(study)
    assert not result.success
    assert result.message.startswith("constraint understeer_gradient: lateral_acceleration = 0.99 g is beyond")
    assert "the steady-state limit of" in result.message and "Invalid_Number" not in result.message
    row = result.constraints[0]
    assert math.isnan(row.value) and math.isnan(row.baseline) and not row.active
    assert result.to_dict()["constraints"][0]["value"] is None
