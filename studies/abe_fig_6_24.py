"""Abe's Fig. 6.24: steady yaw-rate gain r/delta against speed, with and without rear roll steer.

Run: python studies/abe_fig_6_24.py [--out DIR]      (default DIR: studies/out/abe_fig_6_24)

Two cars with l = 2.6 m: l_f = 1.1 m (understeer) and l_f = 1.5 m (oversteer), equal tyres. Without
roll steer (and without camber change) B = 0 and the curve is the chapter-3 2-DOF one, r/delta =
(V/l)/(1 + A V^2). With the rear roll-steer rate that Problem 6.5 finds for the oversteering car,
plus a margin (1.3 x), both cars understeer and their curves move close together. The curves come
from `rolldesign.evaluate` (equivalent 2-DOF, 6.45); the markers are the exact 3-DOF steady state of
`rolldesign.state_space`, which coincides.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from _abe import neutral_steer_study  # noqa: E402

import rolldesign as rd  # noqa: E402
from rolldesign.optimization import optimize  # noqa: E402
from rolldesign.output import output_folder, save_figure  # noqa: E402

HERE = Path(__file__).resolve().parent


def car(front: float) -> tuple[rd.Vehicle, rd.Design]:
    vehicle = rd.Vehicle(
        mass=1500,
        sprung_mass=1350,
        yaw_inertia=2500,
        roll_inertia=600,
        cg_to_front_axle=front,
        cg_to_rear_axle=2.6 - front,
        cg_height=0.55,
        track_front=1.5,
        track_rear=1.5,
        cornering_stiffness_front=60e3,
        cornering_stiffness_rear=60e3,
        camber_stiffness_front=6e3,
        camber_stiffness_rear=6e3,
        roll_damping=5000,
    )
    design = rd.Design(
        roll_stiffness_front=65e3, roll_stiffness_rear=35e3, roll_centre_height_front=0.05, roll_centre_height_rear=0.10
    )
    return vehicle, design


def neutral_rear_roll_steer(vehicle: rd.Vehicle, design: rd.Design) -> float:
    """The rear roll-steer rate that makes A' = 0 (Problem 6.5), from the optimiser."""
    result = optimize(neutral_steer_study(vehicle, design))
    if not result.success:
        raise SystemExit(f"could not find the neutral roll steer: {result.message}")
    return result.design.roll_steer_rear


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(HERE / "out" / "abe_fig_6_24"))
    folder = output_folder(parser.parse_args().out)

    rate = 1.3 * neutral_rear_roll_steer(*car(1.5))
    speeds_kmh = np.linspace(2, 200, 100)
    fig, ax = plt.subplots(figsize=(7, 4.8))
    for front, colour in ((1.1, "C0"), (1.5, "C3")):
        vehicle, design = car(front)
        for steer, style, label in ((0.0, "--", "2-DOF, no roll steer"), (rate, "-", f"rear roll steer {rate:.3f}")):
            d = design.replace(roll_steer_rear=steer)
            gains = [rd.evaluate(vehicle, d, v / 3.6)["yaw_rate_gain"] for v in speeds_kmh]
            finite = np.where(np.abs(gains) < 60, gains, np.nan)  # above the critical speed the gain diverges
            ax.plot(speeds_kmh, finite, style, color=colour, label=f"l_f = {front} m, {label}")
            marks = speeds_kmh[::12]
            exact = [rd.state_space(vehicle, d, v / 3.6).steady_state()["yaw_rate"] for v in marks]
            ax.plot(marks, np.where(np.abs(exact) < 60, exact, np.nan), "o", color=colour, ms=4, mfc="none")
        plain = rd.evaluate(vehicle, design, 20)["stability_factor"]
        steered = rd.evaluate(vehicle, design.replace(roll_steer_rear=rate), 20)["equivalent_stability_factor"]
        print(f"l_f = {front} m: A = {plain:.2e} s^2/m^2, A' with roll steer = {steered:.2e} s^2/m^2")
    ax.plot([], [], "o", color="k", mfc="none", ms=4, label="exact 3-DOF steady state")
    ax.set_xlabel("speed V [km/h]")
    ax.set_ylabel("steady yaw-rate gain r/delta [1/s]")
    ax.set_ylim(0, 40)
    ax.set_xlim(0, 200)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Abe Fig. 6.24: rear roll steer in steady-state cornering, l = 2.6 m", fontsize=11)
    path = save_figure(fig, folder / "fig_6_24.png", close=False, dpi=130)
    save_figure(fig, folder / "fig_6_24.svg")
    print(f"rear roll-steer rate used: {rate:.3f} rad/rad (1.3 x the neutral-steer rate of the l_f = 1.5 m car)")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
