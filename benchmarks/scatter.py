"""Benchmark: a bulk sweep of 10^8 designs split over a dask.distributed LocalCluster (2 processes).

Run: python benchmarks/scatter.py [--designs N] [--workers W]
`rolldesign.analysis.distributed_sweep.scatter_sweep` on ``Client.get_executor()``: each chunk of 2^20 designs is made,
evaluated (compiled where the library is cached or pays back) and reduced to a `SweepSummary` in a
worker. Against it, in the same process: the first 10^6 designs of the same grid in one `evaluate`
here, scaled to the whole sweep (the rate one process reaches). The cluster's start-up is not timed.
"""

from __future__ import annotations

import math
import time
from importlib.resources import files

import numpy as np
from _common import main

import rolldesign as rd
from rolldesign.analysis.distributed_sweep import scatter_sweep


def grid_of(designs: int) -> dict[str, np.ndarray]:
    """Three swept design fields whose outer product has about ``designs`` points."""
    side = round(designs ** (1 / 3))
    return {
        "roll_stiffness_front": np.linspace(2e4, 9e4, side),
        "roll_steer_rear": np.linspace(-0.1, 0.15, side),
        "camber_rate_front": np.linspace(0.0, 1.0, max(1, round(designs / side**2))),
    }


def run(designs: int = 100_000_000, workers: int = 2) -> dict:
    from distributed import Client, LocalCluster

    vehicle, design = rd.load(files("rolldesign") / "examples" / "sedan.toml")
    grid = grid_of(designs)
    total = math.prod(len(v) for v in grid.values())
    names = ["understeer_gradient", "roll_gradient", "yaw_rate_gain"]
    small = dict(
        grid, camber_rate_front=grid["camber_rate_front"][: max(1, 10**6 // len(grid["roll_steer_rear"]) ** 2)]
    )
    scatter_sweep(None, vehicle, design, "100 km/h", small, names)  # build here once (not timed)
    tic = time.perf_counter()
    here = scatter_sweep(None, vehicle, design, "100 km/h", small, names)
    t_here = (time.perf_counter() - tic) * total / here.designs
    with LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None, silence_logs=50) as cluster:
        with Client(cluster) as client:
            executor = client.get_executor()
            client.run(scatter_sweep, None, vehicle, design, "100 km/h", small, names)  # warm every worker
            tic = time.perf_counter()
            summary = scatter_sweep(executor, vehicle, design, "100 km/h", grid, names)
            t_cluster = time.perf_counter() - tic
    assert summary.designs == total
    return {
        "designs": total,
        "workers": workers,
        "seconds": t_cluster,
        "designs_per_second": total / t_cluster,
        "one_process_designs_per_second": total / t_here,
        "speedup_over_one_process": t_here / t_cluster,
        "largest_understeer_gradient": summary.maximum["understeer_gradient"],
    }


def report(r: dict) -> str:
    return (
        f"scatter_sweep: {r['designs']:.2e} designs on a LocalCluster of {r['workers']} processes: "
        f"{r['seconds']:.1f} s, {r['designs_per_second'] / 1e6:.1f} M designs/s "
        f"({r['speedup_over_one_process']:.2f}x one process here, {r['one_process_designs_per_second'] / 1e6:.1f} M/s)"
    )


if __name__ == "__main__":
    main(__doc__, run, report, designs=100_000_000, workers=2)
