"""Benchmark: evaluating every metric for many designs, four ways, side by side in one process.

Run: python benchmarks/sweep_speed.py [--points N]
Baselines: one casadi.Function call per design, and casadi Function.map over all designs with
numpy in/out. Measured: rolldesign.sweep (numpy replay of the same SX graph, chunked).
"""

from __future__ import annotations

import argparse
import time
from importlib.resources import files

import casadi as ca
import numpy as np

import rolldesign as rd
from rolldesign.model.metrics import model_for
from rolldesign.model.symbols import design_values, symbols, vehicle_values
from rolldesign.sweep import sweep


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    args = parser.parse_args()
    vehicle, design = rd.load(files("rolldesign") / "examples" / "sedan.toml")
    model = model_for(vehicle)
    n_side = int(np.sqrt(args.points))
    grid = {"roll_steer_rear": np.linspace(-0.1, 0.15, n_side), "camber_rate_front": np.linspace(0, 1, n_side)}
    total = n_side * n_side

    s = symbols()
    expressions = model.function(
        s.vehicle_vector, s.design_vector, s.speed, s.lateral_acceleration, ca.SX(model.function.size1_in(4), 1)
    )
    damping = s.vehicle.roll_damping
    steady = [n for i, n in enumerate(model.names) if not ca.depends_on(expressions[i], damping)]

    results = {}
    for label, names in (("steady-state", steady), ("all", list(model.names))):
        tic = time.perf_counter()
        result = sweep(vehicle, design, 27.8, grid, metrics=names, progress=False)
        results[label] = (result, (time.perf_counter() - tic) / total, len(names))

    v = np.array(vehicle_values(vehicle))
    base = np.array(design_values(design))
    sample = 2000
    designs = np.repeat(base[:, None], sample, axis=1)
    names = rd.Design.field_names()
    steer, camber = np.meshgrid(grid["roll_steer_rear"], grid["camber_rate_front"], indexing="ij")
    designs[names.index("roll_steer_rear")] = steer.ravel()[:sample]
    designs[names.index("camber_rate_front")] = camber.ravel()[:sample]
    tic = time.perf_counter()
    for k in range(sample):
        model.function(v, designs[:, k], 27.8, 0.0, [])
    t_call = (time.perf_counter() - tic) / sample

    mapped = model.function.map(sample)
    tic = time.perf_counter()
    out = np.asarray(mapped(v, designs, 27.8, 0.0, np.zeros((0, sample))))
    t_map = (time.perf_counter() - tic) / sample

    check = results["all"][0].metrics["understeer_gradient"].ravel()[:sample]
    assert np.allclose(check, out[model.index("understeer_gradient")], rtol=1e-13), "replay and casadi disagree"

    print(
        f"{total:,} designs ({n_side} x {n_side} grid) of the sedan; baselines evaluate all {len(model.names)} metrics"
    )
    print(f"  casadi Function call per design   {t_call * 1e6:8.2f} us/design   (baseline)")
    print(f"  casadi Function.map, numpy in/out {t_map * 1e6:8.2f} us/design   {t_call / t_map:6.1f}x")
    for label, (_, t, n) in results.items():
        print(
            f"  rolldesign.sweep, {label:12s} ({n:2d} metrics) {t * 1e6:8.2f} us/design   {t_call / t:6.1f}x; "
            f"{total:,} designs in {t * total:.2f} s"
        )
    print("  (the transient metrics -- modes, step and frequency response -- are most of the graph)")


if __name__ == "__main__":
    main()
