"""Pareto study: understeer gradient against the yaw-mode damping ratio at 100 km/h (exact 3-DOF model).

Run: python studies/pareto_understeer_damping.py [--out DIR] [--points N]
     (default DIR: studies/out/pareto_understeer_damping)

Over the variables and constraints of the bundled default study (roll-stiffness split and total,
roll-centre heights, camber and roll-steer rates; yaw-rate overshoot <= 12 %, roll <= 5 deg/g, yaw
natural frequency >= 1.1 Hz, no inner-wheel lift at 0.8 g) without its floor on the yaw damping (the
front's second axis), how much understeer can a design have for a given yaw damping? On this car
the understeer that roll steer adds costs yaw damping. The front is traced by the epsilon-constraint
method, each point warm-started from the previous one.
"""

from __future__ import annotations

import argparse
from importlib.resources import files
from pathlib import Path

from rolldesign.optimization import Objective, load_study
from rolldesign.optimization.pareto_front import pareto
from rolldesign.output import output_folder, save_figure, write_json
from rolldesign.plots import pareto_figure
from rolldesign.report import format_table
from rolldesign.units import convert

HERE = Path(__file__).resolve().parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(HERE / "out" / "pareto_understeer_damping"))
    parser.add_argument("--points", type=int, default=15)
    args = parser.parse_args()
    folder = output_folder(args.out)

    default = load_study(files("rolldesign") / "examples" / "default_study.toml")
    study = default.replace(constraints=tuple(c for c in default.constraints if c.metric != "yaw_damping_ratio"))
    front = pareto(
        study,
        Objective(metric="understeer_gradient", sense="maximize"),
        Objective(metric="yaw_damping_ratio", sense="maximize", speed="100 km/h"),
        points=args.points,
    )
    rows = []
    for result, understeer, damping in zip(front.results, front.first, front.second):
        d = result.design
        rows.append(
            (
                f"{convert(understeer, 'rad/(m/s**2)', 'deg/g'):.3f}",
                f"{damping:.3f}",
                f"{100 * d.roll_stiffness_split:.1f}",
                f"{d.roll_stiffness_total / 1e3:.1f}",
                f"{d.camber_rate_front:.3f}",
                f"{d.roll_steer_front:.3f}",
                f"{d.roll_steer_rear:.3f}",
                "yes" if result.success else "NO",
            )
        )
    print(
        format_table(
            rows,
            (
                "understeer [deg/g]",
                "yaw damping",
                "split [%]",
                "K_phi [kN*m/rad]",
                "camber_f",
                "steer_f",
                "steer_r",
                "solved",
            ),
        )
    )
    print(f"{len(front.results)} points, {front.iterations} IPOPT iterations in all (warm-started)")
    fig = pareto_figure(front)
    save_figure(fig, folder / "pareto.png", close=False, dpi=130)
    save_figure(fig, folder / "pareto.svg")
    write_json(
        folder / "pareto.json",
        {
            "understeer_gradient": front.first.tolist(),
            "yaw_damping_ratio": front.second.tolist(),
            "success": front.success.tolist(),
            "designs": [r.design.to_dict() for r in front.results],
        },
    )
    print(f"wrote {folder / 'pareto.png'} and {folder / 'pareto.json'}")


if __name__ == "__main__":
    main()
