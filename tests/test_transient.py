"""Transient response of the 3-DOF model: modes, step steer and frequency response against numpy/scipy."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
from conftest import SEDAN, hand_matrices, textbook_car
from hypothesis import assume, given, reject, settings
from hypothesis import strategies as st

import rolldesign as rd
from rolldesign.analysis import transient
from rolldesign.cli import main
from rolldesign.errors import TransientError
from rolldesign.model.compiled import compiled_model
from rolldesign.model.geometry import effective_roll_stiffness, roll_arm
from rolldesign.model.symbols import design_values, vehicle_values


@st.composite
def physical_cars(draw):
    """Random cars with I_phi = I_xxS + m_S h_s^2 (about the roll axis) and roll damping ratio 0.15-0.7."""
    f = lambda lo, hi: draw(st.floats(lo, hi, allow_nan=False))
    mass = f(900, 2500)
    design = rd.Design(
        roll_stiffness_front=f(3e4, 1.5e5),
        roll_stiffness_rear=f(2e4, 1.2e5),
        roll_centre_height_front=f(-0.02, 0.15),
        roll_centre_height_rear=f(0.0, 0.2),
        camber_rate_front=f(-1, 1),
        camber_rate_rear=f(-1, 1),
        roll_steer_front=f(-0.1, 0.1),
        roll_steer_rear=f(-0.1, 0.1),
    )
    vehicle = rd.Vehicle(
        mass=mass,
        sprung_mass=mass * f(0.8, 0.92),
        yaw_inertia=mass * f(1.2, 2.2),
        roll_inertia=1.0,
        roll_yaw_product=mass * f(-0.03, 0.03),
        cg_to_front_axle=f(1.0, 1.6),
        cg_to_rear_axle=f(1.0, 1.6),
        cg_height=f(0.4, 0.7),
        track_front=1.5,
        track_rear=1.5,
        cornering_stiffness_front=f(3e4, 1e5),
        cornering_stiffness_rear=f(3e4, 1e5),
        camber_stiffness_front=f(0, 8e3),
        camber_stiffness_rear=f(0, 8e3),
        roll_damping=1.0,
    )
    hs = roll_arm(vehicle, design)
    inertia = vehicle.sprung_mass * (hs**2 + f(0.2, 0.45))
    k_eff = effective_roll_stiffness(vehicle.replace(roll_inertia=inertia), design)
    assume(k_eff > 0.2 * design.roll_stiffness_total)
    damping = 2 * f(0.15, 0.7) * math.sqrt(k_eff * inertia)
    return vehicle.replace(roll_inertia=inertia, roll_damping=damping), design, f(5.0, 60.0)


def _match(roots, reference, rtol):
    scale = np.max(np.abs(reference))
    for r in roots:
        assert np.min(np.abs(reference - r)) < rtol * scale, (roots, reference)


@settings(max_examples=80, deadline=None)
@given(physical_cars())
def test_mode_roots_are_the_eigenvalues_of_the_hand_assembled_matrices(car):
    vehicle, design, V = car
    M, F, _ = hand_matrices(vehicle, design, V)
    reference = np.linalg.eigvals(np.linalg.solve(M, F))
    try:
        m = transient.modes(vehicle, design, V)
    except rd.TransientError as exc:
        # the known limitation (docs/transient.md): strongly mixed, heavily damped modes may not
        # factor; then the failure is reported and evaluate flags it, never returns a number
        assert "did not converge" in str(exc)
        flagged = rd.evaluate(vehicle, design, V)
        assert flagged["modes_converged"] == 0.0 and math.isnan(flagged["yaw_damping_ratio"])
        reject()
    roots = np.concatenate([m.yaw_eigenvalues, m.roll_eigenvalues]).astype(complex)
    _match(roots, reference, 1e-7)
    _match(reference, roots, 1e-7)
    assert m.max_real_eigenvalue == pytest.approx(reference.real.max(), rel=1e-7, abs=1e-9)
    # labelling: the yaw factor's eigenvalues carry the larger (beta, r) participation (numpy eigenvectors)
    w, right = np.linalg.eig(np.linalg.solve(M, F))
    participation = np.real(np.linalg.inv(right).T * right)
    yaw_idx = [int(np.argmin(np.abs(w - r))) for r in m.yaw_eigenvalues]
    assert participation[:2, yaw_idx].sum() / 2 == pytest.approx(m.yaw_mode_participation, abs=1e-6)
    assert m.yaw_mode_participation >= 0.5


def test_decoupled_roll_gives_the_two_dof_yaw_mode():
    """m_S h_s -> 0 (roll axis through the CG) and I_xz = 0: the yaw mode is the 2-DOF omega_n, zeta."""
    vehicle, design = textbook_car(roll_centre_height_front=0.52, roll_centre_height_rear=0.52, roll_steer_rear=0.05)
    for V in (8.0, 20.0, 40.0):
        m = rd.evaluate(vehicle, design, V)
        assert m["roll_arm"] == pytest.approx(0.0, abs=1e-15)
        assert m["yaw_natural_frequency"] == pytest.approx(m["natural_frequency"], rel=1e-10)
        assert m["yaw_damping_ratio"] == pytest.approx(m["damping_ratio"], rel=1e-10)
        wn = math.sqrt(design.roll_stiffness_total / vehicle.roll_inertia)
        assert m["roll_natural_frequency"] == pytest.approx(wn, rel=1e-10)
        assert m["roll_damping_ratio"] == pytest.approx(
            vehicle.roll_damping / (2 * vehicle.roll_inertia * wn), rel=1e-10
        )


def test_equivalent_two_dof_has_the_section_7_roots_and_the_same_steady_state(sedan):
    vehicle, design = sedan
    for V in (10.0, 30.0):
        m = rd.evaluate(vehicle, design, V)
        two = transient.equivalent_two_dof(vehicle, design, V)
        roots = np.sort_complex(np.linalg.eigvals(two.A))
        expected = np.sort_complex(
            np.roots([1, 2 * m["damping_ratio"] * m["natural_frequency"], m["natural_frequency_squared"]])
        )
        np.testing.assert_allclose(roots, expected, rtol=1e-10)
        assert two.steady_state()["yaw_rate"] == pytest.approx(m["yaw_rate_gain"], rel=1e-10)
        assert two.steady_state()["roll_angle"] == pytest.approx(
            rd.state_space(vehicle, design, V).steady_state()["roll_angle"], rel=1e-10
        )


def _integrate(vehicle, design, V, t_end, dt=2e-4):
    """Fine fixed-step RK4 integration of the step response (reference only)."""
    ss = rd.state_space(vehicle, design, V)
    A, b = ss.A, ss.B.ravel()
    f = lambda x: A @ x + b
    n = int(round(t_end / dt))
    x, xs = np.zeros(4), [np.zeros(4)]
    for _ in range(n):
        k1 = f(x)
        k2 = f(x + dt / 2 * k1)
        k3 = f(x + dt / 2 * k2)
        k4 = f(x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        xs.append(x)
    return np.arange(n + 1) * dt, np.array(xs), ss


@pytest.mark.parametrize("speed", [12.0, 27.8, 45.0])
def test_step_metrics_against_fine_step_integration(sedan, speed):
    vehicle, design = sedan
    metrics = transient.transient_metrics(vehicle, design, speed)
    t, x, ss = _integrate(vehicle, design, speed, 4.0)
    steady = ss.steady_state()
    r, phi = x[:, 1] / steady["yaw_rate"], x[:, 2] / steady["roll_angle"]
    k = int(np.argmax(r))
    overshoot = max(r[k] - 1, 0.0)
    assert metrics["yaw_rate_overshoot"] == pytest.approx(overshoot, abs=1e-6)
    if overshoot > 1e-3:
        assert metrics["yaw_rate_peak_time"] == pytest.approx(t[k], abs=2e-3)
    assert metrics["roll_angle_overshoot"] == pytest.approx(max(phi.max() - 1, 0.0), abs=1e-6)
    i = int(np.argmax(r >= 0.9))
    t90 = t[i - 1] + (0.9 - r[i - 1]) / (r[i] - r[i - 1]) * (t[i] - t[i - 1])
    assert metrics["yaw_rate_response_time"] == pytest.approx(t90, abs=1e-5)


def test_step_response_is_the_matrix_exponential_and_settles_at_the_yaw_rate_gain(sedan):
    vehicle, design = sedan
    V = 30.0
    ss = rd.state_space(vehicle, design, V)
    times = np.array([0.0, 0.05, 0.3, 1.0, 2.5])
    r = transient.step_response(vehicle, design, V, times)
    for t, value in zip(times, r.outputs["yaw_rate"]):
        aug = np.zeros((5, 5))
        aug[:4, :4], aug[:4, 4] = ss.A, ss.B.ravel()
        assert value == pytest.approx(scipy.linalg.expm(aug * t)[1, 4], rel=1e-10, abs=1e-12)
    late = transient.step_response(vehicle, design, V, [30.0])
    gain = rd.evaluate(vehicle, design, V)["yaw_rate_gain"]
    assert late.outputs["yaw_rate"][0] == pytest.approx(gain, rel=1e-9)
    assert late.outputs["lateral_acceleration"][0] == pytest.approx(V * gain, rel=1e-9)


def test_frequency_response_low_frequency_limit_bandwidth_and_phase(sedan):
    vehicle, design = sedan
    V = 27.8
    steady = rd.state_space(vehicle, design, V).steady_state()
    g0 = transient.frequency_response(vehicle, design, V, [1e-9])
    for name in ("yaw_rate", "lateral_acceleration", "roll_angle", "side_slip"):
        assert g0.outputs[name][0] == pytest.approx(steady[name], rel=1e-6, abs=1e-9)
    metrics = transient.transient_metrics(vehicle, design, V)
    bw_hz = metrics["yaw_rate_bandwidth"] / (2 * math.pi)
    at_bw = transient.frequency_response(vehicle, design, V, [bw_hz])
    assert abs(at_bw.outputs["yaw_rate"][0]) == pytest.approx(abs(steady["yaw_rate"]) / math.sqrt(2), rel=1e-9)
    grid = np.linspace(1e-3, bw_hz, 4000)[:-1]
    gains = np.abs(transient.frequency_response(vehicle, design, V, grid).outputs["yaw_rate"])
    assert np.all(gains > abs(steady["yaw_rate"]) / math.sqrt(2))  # the lowest -3 dB crossing
    at_1hz = transient.frequency_response(vehicle, design, V, [1.0]).outputs["yaw_rate"][0]
    assert metrics["yaw_rate_phase_lag_1hz"] == pytest.approx(-np.angle(at_1hz), rel=1e-9)


def test_low_speed_step_without_overshoot_is_defined():
    vehicle, design = textbook_car()
    metrics = transient.transient_metrics(vehicle, design, 4.0)
    t, x, ss = _integrate(vehicle, design, 4.0, 3.0)
    r = x[:, 1] / ss.steady_state()["yaw_rate"]
    if r.max() <= 1:
        assert metrics["yaw_rate_overshoot"] == 0.0 and metrics["yaw_rate_peak_time"] == math.inf
    else:
        assert metrics["yaw_rate_overshoot"] == pytest.approx(r.max() - 1, abs=1e-6)


def test_unstable_car_is_reported_not_a_nan():
    # strongly oversteering (rear tyres weak) above its critical speed
    vehicle, design = textbook_car(cornering_stiffness_rear=25e3)
    m = rd.evaluate(vehicle, design, 60.0)
    assert m["max_real_eigenvalue"] > 0
    assert m["directionally_stable"] == 0.0 and math.isnan(m["yaw_rate_overshoot"])
    with pytest.raises(TransientError, match="unstable"):
        transient.transient_metrics(vehicle, design, 60.0)


def test_sedan_metrics_are_flagged_converged_and_sensible(sedan):
    m = rd.evaluate(*sedan, "100 km/h")
    assert m["modes_converged"] == 1.0 and m["directionally_stable"] == 1.0
    assert m["mode_residual"] < 1e-12
    assert 0.5 < m["yaw_natural_frequency"] / (2 * math.pi) < 3 and 0 < m["yaw_damping_ratio"] < 1.2
    assert 0 < m["yaw_rate_overshoot"] < 0.5 and 0 < m["yaw_rate_peak_time"] < 1.5


def test_transient_metrics_are_smooth_in_roll_damping_and_match_finite_differences(sedan):
    vehicle, design = sedan
    model = compiled_model()
    x = ca.SX.sym("x", len(vehicle_values(vehicle)))
    out = model.function(x, design_values(design), 27.8, 0.0, ca.SX(0, 1))
    jac = ca.Function("j", [x], [ca.jacobian(out, x)])
    index = rd.Vehicle.field_names().index("roll_damping")
    values = np.array(vehicle_values(vehicle), dtype=float)
    J = np.array(jac(values))
    names = (
        "roll_damping_ratio",
        "yaw_damping_ratio",
        "yaw_rate_overshoot",
        "roll_angle_overshoot",
        "yaw_rate_bandwidth",
        "yaw_rate_phase_lag_1hz",
        "yaw_rate_peak_time",
        "yaw_rate_response_time",
    )
    h = 1.0
    up, down = values.copy(), values.copy()
    up[index] += h
    down[index] -= h
    f_up = np.array(model.function(up, design_values(design), 27.8, 0.0, [])).ravel()
    f_down = np.array(model.function(down, design_values(design), 27.8, 0.0, [])).ravel()
    for name in names:
        i = model.index(name)
        assert np.isfinite(J[i]).all()
        assert J[i, index] == pytest.approx((f_up[i] - f_down[i]) / (2 * h), rel=1e-4, abs=1e-12), name
    assert J[model.index("roll_damping_ratio"), index] > 0


def test_cli_response_writes_figures_and_json(tmp_path, capsys):
    out = tmp_path / "resp"
    assert main(["response", str(SEDAN), "--speed", "100 km/h", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "equivalent 2-DOF" in text and "yaw_rate_bandwidth" in text and "Hz" in text
    data = json.loads((out / "response.json").read_text())
    expected = transient.transient_metrics(*rd.load(SEDAN), 100 / 3.6)
    assert data["metrics"]["yaw_rate_overshoot"] == pytest.approx(expected["yaw_rate_overshoot"])
    for name in ("step.png", "bode.png", "root_locus.png", "modes_over_speed.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.glob("*.tmp"))


def test_cli_response_bad_input_exits_2():
    proc = subprocess.run(
        [sys.executable, "-m", "rolldesign.cli", "response", str(SEDAN), "--speed", "20 kg"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2 and "wrong unit" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and proc.stdout == ""


def test_an_inconsistent_roll_inertia_is_flagged_in_evaluate_never_a_number():
    vehicle, design = rd.load(SEDAN)
    # I_phi about the roll axis must exceed (m_S h_s)^2 / m; 150 kg m^2 with h_s = 0.45 m does not
    thin = vehicle.replace(roll_inertia=150.0)
    m = rd.evaluate(thin, design, 25.0)
    assert m["reduced_roll_inertia"] == pytest.approx(150.0 - (1350 * m["roll_arm"]) ** 2 / 1500, rel=1e-12)
    assert m["roll_inertia_consistent"] == 0.0 and m["modes_converged"] == 0.0
    assert all(math.isnan(m[name]) for name in ("yaw_natural_frequency", "yaw_rate_overshoot", "roll_damping_ratio"))
    assert rd.evaluate(vehicle, design, 25.0)["roll_inertia_consistent"] == 1.0
    with pytest.raises(TransientError, match="too small for this roll arm"):
        transient.transient_metrics(thin, design, 25.0)
