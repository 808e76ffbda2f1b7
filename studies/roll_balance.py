"""Roll-balance study: understeer gradient at 0.3 g and 0.6 g against the roll-stiffness split,
for a linear tyre, a load-sensitive tyre and a Magic Formula tyre (Abe 6.3.1; theory sections 4 and 9).

Run: python studies/roll_balance.py [--out DIR]      (default DIR: studies/out/roll_balance)

The same car (`sedan.toml` and `sedan_tyres.toml` differ only by the [tyre] table) with the total
roll stiffness fixed. With the linear tyre the split does not appear in the model at all (A' sees
K_phi only as a total), so the curves are flat; with the load-sensitive tyre a larger front share
moves more load transfer to the front axle, whose tyres then lose more grip: understeer grows, and
more so at 0.6 g than at 0.3 g. `sedan_mf.toml` is the same car on the Magic Formula tyre of
`passenger_205_55R16.tir` (docs/tyres.md): its linear stiffnesses are the file's at the static loads,
and its curves show the same mechanism with supplier-style tyre data. The sweep is one vectorised
evaluation per tyre and a_y.
"""

from __future__ import annotations

import argparse
from importlib.resources import files
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rolldesign as rd  # noqa: E402
from rolldesign.output import output_folder, save_figure, write_json  # noqa: E402
from rolldesign.units import convert  # noqa: E402

HERE = Path(__file__).resolve().parent
G = 9.80665


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(HERE / "out" / "roll_balance"))
    folder = output_folder(parser.parse_args().out)

    examples = files("rolldesign") / "examples"
    cars = {
        "linear tyre": rd.load(examples / "sedan.toml"),
        "load-sensitive tyre": rd.load(examples / "sedan_tyres.toml"),
        "Magic Formula tyre (.tir)": rd.load(examples / "sedan_mf.toml"),
    }
    splits = np.linspace(0.40, 0.75, 36)
    total = cars["linear tyre"][1].roll_stiffness_total
    data: dict[str, dict[str, list[float]]] = {}
    fig, ax = plt.subplots(figsize=(7, 4.8))
    for (label, (vehicle, design)), colour in zip(cars.items(), ("0.4", "C0", "C3")):
        for a_g, style in ((0.3, "--"), (0.6, "-")):
            # front stiffness swept with the rear following, so the total stays fixed: one bulk evaluation
            front = total * splits
            swept = design.replace(roll_stiffness_front=front, roll_stiffness_rear=total - front)
            m = rd.evaluate(vehicle, swept, 27.8, a_g * G, metrics=["understeer_gradient"])
            if vehicle.tyre is not None and not m["steady_state_exists"].all():
                raise SystemExit(f"{label}: {a_g} g is beyond the limit for part of the sweep")
            deg_per_g = convert(m["understeer_gradient"], "rad/(m/s**2)", "deg/g").tolist()
            data[f"{label} at {a_g} g"] = deg_per_g
            ax.plot(100 * splits, deg_per_g, style, color=colour, label=f"{label}, {a_g} g")
    vehicle, design = cars["load-sensitive tyre"]
    ax.axvline(100 * design.roll_stiffness_split, color="k", lw=0.6, ls=":")
    ax.text(100 * design.roll_stiffness_split, ax.get_ylim()[1], " baseline", va="top", fontsize=8)
    ax.set_xlabel(f"roll-stiffness split, front share of K_phi [%] (K_phi fixed at {total / 1e3:.0f} kN*m/rad)")
    ax.set_ylabel("local understeer gradient d(delta - l/R)/d a_y [deg/g]")
    ax.set_title("Roll balance: the split acts through load transfer and tyre load sensitivity", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, folder / "roll_balance.png", close=False, dpi=130)
    save_figure(fig, folder / "roll_balance.svg")
    write_json(folder / "roll_balance.json", {"split": splits.tolist(), "understeer_gradient_deg_per_g": data})
    for key, values in data.items():
        print(
            f"{key:38s} understeer {values[0]:6.3f} deg/g at {100 * splits[0]:.0f} % front -> "
            f"{values[-1]:6.3f} deg/g at {100 * splits[-1]:.0f} %"
        )
    print(f"wrote {folder / 'roll_balance.png'} and {folder / 'roll_balance.json'}")


if __name__ == "__main__":
    main()
