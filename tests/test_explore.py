"""Sensitivities, sweeps (numpy replay of the SX graph) and Pareto fronts."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from conftest import DEFAULT_STUDY

import rolldesign as rd
from rolldesign.analysis.local_sensitivity import sensitivity
from rolldesign.analysis.parameter_sweep import sweep
from rolldesign.compute.vectorize import NumpyFunction
from rolldesign.optimization import Constraint, Objective, load_study
from rolldesign.optimization.pareto_front import pareto

DEFAULT = DEFAULT_STUDY


def test_sensitivity_matches_the_analytic_derivative_of_the_roll_gradient(sedan):
    vehicle, design = sedan
    s = sensitivity(vehicle, design, 25.0, metrics=["roll_gradient", "understeer_gradient"])
    m = rd.evaluate(vehicle, design, 25.0)
    k_eff = m["effective_roll_stiffness"]
    j = s.parameters.index("design.roll_stiffness_front")
    # d/dK_phi_f of m_S h_s / (K_phi - m_S g h_s) = -m_S h_s / K_phi'^2
    assert s.derivatives[0, j] == pytest.approx(-vehicle.sprung_mass * m["roll_arm"] / k_eff**2, rel=1e-12)
    # elasticity of the roll gradient w.r.t. the sprung mass: h_s fixed, so d ln(phi/a)/d ln m_S = K_phi/K_phi'
    i = s.parameters.index("vehicle.sprung_mass")
    assert s.elasticities[0, i] == pytest.approx(design.roll_stiffness_total / k_eff, rel=1e-12)


def test_sensitivity_agrees_with_central_differences_for_every_parameter(sedan):
    vehicle, design = sedan
    s = sensitivity(vehicle, design, 30.0, metrics=["damping_ratio", "yaw_rate_gain", "load_transfer_front"])
    typical = {"compliance_steer_front": 1e-6, "compliance_steer_rear": 1e-6, "roll_yaw_product": 10.0}
    for j, name in enumerate(s.parameters):
        section, field = name.split(".")
        x = getattr(vehicle if section == "vehicle" else design, field)
        h = 1e-6 * (abs(x) or typical.get(field, 1.0))
        lower = x - h if (x != 0 or field == "roll_yaw_product") else x  # one-sided at a zero lower limit
        plus = rd.evaluate(*_with(vehicle, design, section, field, x + h), 30.0)
        minus = rd.evaluate(*_with(vehicle, design, section, field, lower), 30.0)
        for i, metric in enumerate(s.metrics):
            fd = (plus[metric] - minus[metric]) / (x + h - lower)
            assert s.derivatives[i, j] == pytest.approx(fd, rel=2e-5, abs=1e-9 * abs(plus[metric]) / h), (metric, name)


def _with(vehicle, design, section, field, value):
    if section == "vehicle":
        return vehicle.replace(**{field: value}), design
    return vehicle, design.replace(**{field: value})


def test_sensitivity_ranks_by_effect_over_the_range_or_by_elasticity(sedan):
    s = sensitivity(*sedan, "100 km/h", metrics=["understeer_gradient"])
    effects = [abs(s.effect("understeer_gradient", name)) for name, _, _ in s.ranked("understeer_gradient")]
    assert effects == sorted(effects, reverse=True)
    ranked = s.ranked("understeer_gradient", by="elasticity")
    magnitudes = [abs(e) for _, _, e in ranked]
    assert magnitudes == sorted(magnitudes, reverse=True)
    assert "cornering_stiffness_front" in s.table("understeer_gradient", parameters="vehicle").splitlines()[2]
    with pytest.raises(rd.InputError, match="unknown metric 'understeer'"):
        sensitivity(*sedan, 20.0, metrics=["understeer"])


def test_numpy_replay_equals_casadi_on_random_inputs():
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y")
    expr = ca.vertcat(
        ca.sin(x[0]) * y + ca.sqrt(ca.fabs(x[1])),
        ca.atan2(x[2], y) - ca.exp(-(x[0] ** 2)) / (1 + y**2),
        ca.if_else(x[0] > y, ca.tanh(x[1]), ca.log(1 + x[2] ** 2)),
        ca.fmax(x[0], x[1]) ** 1.7,
    )
    f = ca.Function("f", [x, y], [expr])
    replay = NumpyFunction(f)
    rng = np.random.default_rng(0)
    X, Y = rng.normal(size=(3, 500)), rng.normal(size=500) + 0.1
    got = replay(X, Y[None, :])[0]
    want = np.hstack([np.asarray(f(X[:, k], Y[k])) for k in range(500)])
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14)


def test_sweep_equals_pointwise_evaluate_and_flags_roll_instability(sedan):
    vehicle, design = sedan
    grid = {"roll_steer_rear": np.linspace(-0.1, 0.15, 7), "roll_stiffness_front": np.linspace(0.0, 8e4, 5)}
    seen = []
    result = sweep(
        vehicle,
        design.replace(roll_stiffness_rear=2e3),
        27.0,
        grid,
        lateral_acceleration="0.3 g",
        progress=lambda done, total: seen.append((done, total)),
    )
    assert seen[-1] == (35, 35)
    for i, steer in enumerate(grid["roll_steer_rear"]):
        for j, front in enumerate(grid["roll_stiffness_front"]):
            d = design.replace(roll_steer_rear=steer, roll_stiffness_front=front, roll_stiffness_rear=2e3)
            try:
                m = rd.evaluate(vehicle, d, 27.0, lateral_acceleration=0.3 * 9.80665)
            except rd.RollInstabilityError:
                assert not result.roll_stable[i, j] and math.isnan(result.metrics["understeer_gradient"][i, j])
                continue
            assert result.roll_stable[i, j]
            for name in ("understeer_gradient", "damping_ratio", "roll_angle", "inner_wheel_load_front"):
                assert result.metrics[name][i, j] == pytest.approx(m[name], rel=1e-13)
    assert not result.roll_stable.all() and result.roll_stable.any()


def test_sweep_rejects_unknown_parameters(sedan):
    with pytest.raises(rd.InputError, match="'roll_stear_rear' is not a Vehicle or Design field"):
        sweep(*sedan, 20.0, {"roll_stear_rear": [0.0, 0.1]})


def test_pareto_front_is_monotone_feasible_and_ends_at_the_single_optima():
    study = load_study(DEFAULT)  # with the constraints of the former default study (steady state, 2-DOF)
    kept = tuple(c for c in study.constraints if not c.metric.startswith("yaw_"))
    study = study.replace(constraints=(*kept, Constraint("natural_frequency", min="1.1 Hz", speed="100 km/h")))
    first = Objective(metric="understeer_gradient", sense="maximize")
    second = Objective(metric="damping_ratio", sense="minimize", speed="100 km/h")
    front = pareto(study, first, second, points=7)
    assert front.success.all()
    assert np.all(np.diff(front.first) < 0) and np.all(np.diff(front.second) < 0)
    for result in front.results:
        for c in result.constraints:
            assert c.margin >= 0
    cold = pareto(study, first, second, points=7, warm_start=False)
    np.testing.assert_allclose(cold.first, front.first, rtol=1e-6)
    assert front.iterations <= cold.iterations
