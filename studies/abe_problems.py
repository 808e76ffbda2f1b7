"""Abe, Vehicle Handling Dynamics, chapter 6, Problems 6.1-6.5 solved with rolldesign.

Run: python studies/abe_problems.py [--out DIR]      (default DIR: studies/out/abe_problems)
6.1-6.3 are read from the model's metrics; 6.4 and 6.5 are answered by the optimiser from the
model (no hand algebra): 6.4 finds the camber change rate that has the same effect on the steer
characteristic as a given roll-steer rate, 6.5 the rear roll-steer rate that makes the oversteering
car of Fig. 6.24 neutral (A' = 0).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from _abe import neutral_steer_study, problem_car  # noqa: E402

import rolldesign as rd  # noqa: E402
from rolldesign.model import handling  # noqa: E402
from rolldesign.optimization import Study, Target, Variable, optimize  # noqa: E402
from rolldesign.output import output_folder, save_figure  # noqa: E402
from rolldesign.units import convert  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent / "out" / "abe_problems"))
    folder = output_folder(parser.parse_args().out)
    vehicle, design = problem_car()
    half_g = 0.5 * vehicle.gravity  # the book's 0.5 g with its g = 9.81
    m = rd.evaluate(vehicle, design, 20.0, lateral_acceleration=half_g)
    gradient = convert(m["roll_gradient"], "rad/(m/s**2)", "deg/g")
    print(
        f"6.1  roll angle at 0.5 g (the book's 'roll rate'): {math.degrees(m['roll_angle']):.2f} deg "
        f"(roll gradient {gradient:.2f} deg/g)"
    )
    print(
        f"6.2  lateral load transfer at 0.5 g: front {m['load_transfer_front'] * half_g:.0f} N, "
        f"rear {m['load_transfer_rear'] * half_g:.0f} N per tyre"
    )

    compliant, _ = problem_car(compliance_steer_front="0.00185 rad/kN")
    e = handling.compliance_factor_front(compliant)
    print(
        f"6.3  compliance steer 0.00185 rad/kN on a 60 kN/rad tyre: e = {e:.3f}, "
        f"the cornering stiffness is reduced by {100 * (1 - e):.1f} %"
    )

    # 6.4: which camber change rate acts on A' like a roll-steer rate of -0.05 (front toe-out per roll)?
    steer_rate = -0.05
    reference = rd.evaluate(vehicle, design.replace(roll_steer_front=steer_rate), 20.0)["equivalent_stability_factor"]
    study = Study(
        vehicle,
        design,
        variables=(Variable("camber_rate_front", 0.0, 2.0),),
        targets=(Target("equivalent_stability_factor", reference),),
    )
    result = optimize(study)
    camber = result.design.camber_rate_front
    ratio = vehicle.cornering_stiffness_front / vehicle.camber_stiffness_front
    print(
        f"6.4  front camber change {camber:.3f} rad/rad has the effect of front roll steer {steer_rate} rad/rad: "
        f"{abs(camber / steer_rate):.2f} x the roll-steer rate (K_f/K_cf = {ratio:.1f}); "
        f"IPOPT {result.status}, {result.iterations} iterations"
    )

    # 6.5: the oversteering car of Fig. 6.24 (l = 2.6 m, l_f = 1.5 m) made neutral by rear roll steer
    os_vehicle, os_design = problem_car(cg_to_front_axle=1.5, cg_to_rear_axle=1.1)
    before = rd.evaluate(os_vehicle, os_design, 20.0)
    result = optimize(neutral_steer_study(os_vehicle, os_design))
    after = rd.evaluate(result.vehicle, result.design, 20.0)
    print(
        f"6.5  oversteering car (A = {before['stability_factor']:.2e} s^2/m^2, critical speed "
        f"{convert(before['critical_speed'], 'm/s', 'km/h'):.0f} km/h) becomes neutral (A' = "
        f"{after['equivalent_stability_factor']:.1e}) with rear roll steer {result.design.roll_steer_rear:.3f} rad/rad "
        f"({result.design.roll_steer_rear:.3f} deg of rear steer per deg of roll); IPOPT {result.status}"
    )
    fig = figure(vehicle, design, os_vehicle, os_design, result.design.roll_steer_rear)
    paths = [
        save_figure(fig, folder / "abe_problems.png", close=False, dpi=120),
        save_figure(fig, folder / "abe_problems.svg"),
    ]
    print("wrote " + " and ".join(str(p) for p in paths))


def figure(vehicle, design, os_vehicle, os_design, neutral_rate):
    """Four panels, one per problem 6.1, 6.2, 6.4, 6.5, all read from the model."""
    g_axis = np.linspace(0.0, 0.8, 41)
    fig, ((roll, transfer), (camber, neutral)) = plt.subplots(2, 2, figsize=(11, 8))
    rows = [rd.evaluate(vehicle, design, 20.0, lateral_acceleration=a * vehicle.gravity) for a in g_axis]
    roll.plot(g_axis, [math.degrees(m["roll_angle"]) for m in rows])
    roll.plot(0.5, math.degrees(rows[25]["roll_angle"]), "o", color="C3")
    roll.annotate(
        f"{math.degrees(rows[25]['roll_angle']):.2f} deg at 0.5 g",
        (0.5, math.degrees(rows[25]["roll_angle"])),
        textcoords="offset points",
        xytext=(-110, 10),
    )
    roll.set(xlabel="lateral acceleration [g]", ylabel="roll angle [deg]", title="6.1 roll angle")
    front = [m["load_transfer_front"] * a * vehicle.gravity for m, a in zip(rows, g_axis)]
    rear = [m["load_transfer_rear"] * a * vehicle.gravity for m, a in zip(rows, g_axis)]
    transfer.plot(g_axis, front, label="front (per tyre)")
    transfer.plot(g_axis, rear, label="rear (per tyre)")
    transfer.set(xlabel="lateral acceleration [g]", ylabel="lateral load transfer [N]", title="6.2 load transfer")
    transfer.legend()
    rates = np.linspace(0.0, 0.1, 21)
    steer = [
        rd.evaluate(vehicle, design.replace(roll_steer_front=-r), 20.0)["equivalent_stability_factor"] for r in rates
    ]
    gamma = [
        rd.evaluate(vehicle, design.replace(camber_rate_front=10 * r), 20.0)["equivalent_stability_factor"]
        for r in rates
    ]
    camber.plot(rates, steer, label="front roll steer -r (toe-out)")
    camber.plot(rates, gamma, "--", label="front camber change 10 r")
    camber.set(
        xlabel="rate r [rad/rad]", ylabel="A' [s^2/m^2]", title="6.4 camber change = 10 x roll steer (K_c = K/10)"
    )
    camber.legend()
    rear_rates = np.linspace(0.0, 0.4, 41)
    a_prime = [
        rd.evaluate(os_vehicle, os_design.replace(roll_steer_rear=r), 20.0)["equivalent_stability_factor"]
        for r in rear_rates
    ]
    neutral.plot(rear_rates, a_prime)
    neutral.axhline(0.0, color="k", lw=0.6)
    neutral.plot(neutral_rate, 0.0, "o", color="C3")
    neutral.annotate(
        f"neutral at {neutral_rate:.3f} rad/rad", (neutral_rate, 0.0), textcoords="offset points", xytext=(-140, 8)
    )
    neutral.set(
        xlabel="rear roll steer [rad/rad]",
        ylabel="A' [s^2/m^2]",
        title="6.5 oversteering car (l_f = 1.5 m) made neutral",
    )
    for ax in (roll, transfer, camber, neutral):
        ax.grid(alpha=0.3)
    fig.suptitle("Abe, chapter 6 problems, from the rolldesign model")
    fig.tight_layout()
    return fig


if __name__ == "__main__":
    main()
