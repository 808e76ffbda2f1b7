"""Benchmark: 64-start multi-start, serial against two worker processes, in one run.

Run: python benchmarks/multistart.py [--starts N] [--workers W]
Two pools are timed: a warm `ProcessPoolExecutor` passed as ``executor=`` (kept alive, its workers
keep their built solvers: the goal is >= 1.7x on two processes) and ``workers=W`` (a new pool per
call: pays process start-up, CasADi import and the solver build every time).
"""

from __future__ import annotations

import multiprocessing
import os
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from _common import DEFAULT_STUDY, main

from rolldesign.optimization import load_study, optimize

STUDIES = {
    "default": DEFAULT_STUDY,
    "transient": Path(__file__).resolve().parents[1] / "studies" / "transient_roll_damping.toml",
}


def run(starts: int = 64, workers: int = 2, repeats: int = 3) -> dict:
    out = {"starts": starts, "workers": workers, "cores": os.cpu_count()}
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(workers, mp_context=context) as pool:
        for label, path in STUDIES.items():
            study = load_study(path)
            optimize(study)  # build in this process (not timed)
            optimize(study, starts=2 * workers, executor=pool)  # and in the workers (not timed)
            n = repeats * (3 if label == "default" else 1)  # the default study's runs are short: more of them
            # serial and pooled runs interleaved, so that a slower stretch of the machine hits both alike
            serial_times, pool_times = [], []
            for _ in range(n):
                tic = time.perf_counter()
                serial = optimize(study, starts=starts, seed=1)
                serial_times.append(time.perf_counter() - tic)
                tic = time.perf_counter()
                pooled = optimize(study, starts=starts, seed=1, executor=pool)
                pool_times.append(time.perf_counter() - tic)
            t_serial, t_pool = statistics.median(serial_times), statistics.median(pool_times)
            tic = time.perf_counter()
            cold = optimize(study, starts=starts, seed=1, workers=workers)
            t_cold = time.perf_counter() - tic
            same = all(r.objective == serial.objective and r.design == serial.design for r in (pooled, cold))
            out[label] = {
                "serial_seconds": t_serial,
                "warm_pool_seconds": t_pool,
                "warm_pool_speedup": t_serial / t_pool,
                "new_pool_seconds": t_cold,
                "new_pool_speedup": t_serial / t_cold,
                "same_answer": same,
                "starts_reached_best": serial.starts_reached,
                "milliseconds_per_start_serial": t_serial / starts * 1e3,
            }
    return out


def report(r: dict) -> str:
    lines = [f"multi-start: {r['starts']} starts, {r['workers']} worker processes on {r['cores']} cores"]
    for label in STUDIES:
        x = r[label]
        lines.append(
            f"  {label:9s} study: serial {x['serial_seconds']:6.3f} s "
            f"({x['milliseconds_per_start_serial']:.1f} ms/start), warm pool {x['warm_pool_seconds']:6.3f} s "
            f"({x['warm_pool_speedup']:.2f}x; goal >= 1.7x), "
            f"new pool {x['new_pool_seconds']:6.3f} s ({x['new_pool_speedup']:.2f}x); same answer: {x['same_answer']}"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    main(__doc__, run, report, starts=64, workers=2)
