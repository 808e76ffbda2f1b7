"""Yaw/roll mode metrics through a crossing (docs/transient.md M1): continuous over speed, flagged, and
outside the crossing band equal to the modes labelled by an independent numpy participation analysis."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SEDAN
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import rolldesign as rd
from rolldesign.model import modes
from rolldesign.model.geometry import effective_roll_stiffness, roll_arm

MODE_NAMES = ("yaw_natural_frequency", "yaw_damping_ratio", "roll_natural_frequency", "roll_damping_ratio")
READ = (*MODE_NAMES, "yaw_mode_participation")


def _numpy_modes(vehicle, design, V):
    """(yaw share, (omega_n, zeta) of the yaw pair, of the roll pair) from numpy eigenvectors: the
    participation of (beta, r) in eigenvalue k is sum_j w_jk v_jk with left eigenvectors W = V^-1."""
    A = rd.state_space(vehicle, design, V).A
    lam, right = np.linalg.eig(A)
    left = np.linalg.inv(right)
    share = np.real(left[:, 0] * right[0, :] + left[:, 1] * right[1, :])
    order = np.argsort(lam.imag)  # conjugate pairs: one of each at the two ends for two complex pairs
    pairs = [(order[0], order[3]), (order[1], order[2])]
    if abs(lam[pairs[0][0]] - np.conj(lam[pairs[0][1]])) > 1e-9 * abs(lam[pairs[0][0]]):
        pairs = [(order[0], order[2]), (order[1], order[3])]
    stats = []
    for i, j in pairs:
        wn = np.sqrt(np.real(lam[i] * lam[j]))
        stats.append(((share[i] + share[j]) / 2, wn, -np.real(lam[i] + lam[j]) / (2 * wn)))
    stats.sort(reverse=True)
    return stats[0][0], stats[0][1:], stats[1][1:]


def test_the_sedan_crossing_is_continuous_flagged_and_equal_to_the_labelled_modes_outside_the_band():
    vehicle, design = rd.load(SEDAN)
    kmh = np.linspace(66.0, 80.0, 281)
    m = rd.evaluate(vehicle, design, kmh / 3.6, metrics=list(READ))
    inside = m["modes_distinct"] == 0.0
    assert inside.any() and not inside[0] and not inside[-1]
    assert 70.0 < kmh[inside].min() < kmh[inside].max() < 74.0  # the crossing near 72 km/h
    for name in MODE_NAMES:
        step, k = _largest_step(vehicle, design, kmh / 3.6, name)
        fine, _ = _largest_step(vehicle, design, np.linspace(kmh[k], kmh[k + 1], 21) / 3.6, name)
        assert fine < 0.3 * step, name  # continuous (the labelled factor alone jumps: next test)
    for k in (0, 40, 240, 280):
        share, yaw, roll = _numpy_modes(vehicle, design, kmh[k] / 3.6)
        assert m["yaw_mode_participation"][k] == pytest.approx(share, rel=1e-8)
        assert (m["yaw_natural_frequency"][k], m["yaw_damping_ratio"][k]) == pytest.approx(yaw, rel=1e-8)
        assert (m["roll_natural_frequency"][k], m["roll_damping_ratio"][k]) == pytest.approx(roll, rel=1e-8)
    # in the band the two metrics are the M1 blend: at share 1/2 both labels give the mean
    k = int(np.argmin(m["yaw_mode_participation"]))
    share, yaw, roll = _numpy_modes(vehicle, design, kmh[k] / 3.6)
    w = float(modes.crossing_weight(share))
    assert m["yaw_damping_ratio"][k] == pytest.approx(w * yaw[1] + (1 - w) * roll[1], rel=1e-8)
    assert m["roll_damping_ratio"][k] == pytest.approx(w * roll[1] + (1 - w) * yaw[1], rel=1e-8)


def _steps(vehicle, design, speeds):
    """|difference| of each mode metric between neighbouring speeds, 0 where a flag excludes the interval."""
    values = rd.evaluate(vehicle, design, speeds, metrics=list(READ))
    ok = (values["modes_converged"] == 1) & (values["yaw_mode_defined"] == 1) & (values["roll_mode_defined"] == 1)
    # four real eigenvalues (both modes over-damped): their pairing is ambiguous, flagged by modes_distinct
    ok &= (values["yaw_damping_ratio"] < 1) | (values["roll_damping_ratio"] < 1)
    # a root of one mode near one of the other: the factors may exchange roots there (also flagged)
    ok &= values["yaw_mode_participation"] <= modes.MAX_PARTICIPATION
    # zeta = b / (2 sqrt(c)) grows without bound as c -> 0 (a root near 0, next to the critical speed)
    ok &= (values["yaw_damping_ratio"] < 3) & (values["roll_damping_ratio"] < 3)
    both = ok[1:] & ok[:-1]
    return {name: np.where(both, np.abs(np.diff(values[name])), 0.0) for name in MODE_NAMES}


def _largest_step(vehicle, design, speeds, name):
    steps = _steps(vehicle, design, speeds)[name]
    k = int(np.argmax(steps))
    return steps[k], k


@st.composite
def physical_cars(draw):
    """Random cars with I_phi about the roll axis and a roll damping ratio 0.15-0.6 (modes that converge)."""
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
    inertia = vehicle.sprung_mass * (roll_arm(vehicle, design) ** 2 + f(0.2, 0.45))
    k_eff = effective_roll_stiffness(vehicle.replace(roll_inertia=inertia), design)
    assume(k_eff > 0.2 * design.roll_stiffness_total)
    damping = 2 * f(0.15, 0.6) * np.sqrt(k_eff * inertia)
    return vehicle.replace(roll_inertia=inertia, roll_damping=damping), design


@settings(max_examples=15, deadline=None)
@given(physical_cars())
def test_mode_metrics_are_continuous_over_speed_for_random_cars(car):
    # a jump survives refinement: the largest step between neighbouring speeds stays when the interval is
    # split 20 times; a continuous metric's step shrinks with the spacing
    vehicle, design = car
    speeds = np.linspace(5.0, 60.0, 221)
    coarse = _steps(vehicle, design, speeds)
    for name in MODE_NAMES:
        k = int(np.argmax(coarse[name]))
        step = coarse[name][k]
        if step < 1e-3 * (1 if "ratio" in name else 10):
            continue
        fine, _ = _largest_step(vehicle, design, np.linspace(speeds[k], speeds[k + 1], 21), name)
        assert fine < 0.3 * step, (name, speeds[k], step, fine)


def test_the_refinement_check_detects_the_jump_of_the_bare_labelled_factor():
    # the yaw factor's own damping ratio (no M1 blend) jumps 0.78 -> 0.68 between 72 and 73 km/h
    vehicle, design = rd.load(SEDAN)

    def bare(kmh):
        return np.array([_numpy_modes(vehicle, design, x / 3.6)[1][1] for x in kmh])

    coarse = np.linspace(71.0, 74.0, 31)
    steps = np.abs(np.diff(bare(coarse)))
    k = int(np.argmax(steps))
    fine = np.abs(np.diff(bare(np.linspace(coarse[k], coarse[k + 1], 21)))).max()
    assert steps[k] > 0.05 and fine > 0.9 * steps[k]
