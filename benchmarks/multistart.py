"""Benchmark: multi-start of the transient study, serial against worker processes, in one run.

Run: python benchmarks/multistart.py [--starts N ...] [--workers W]
Each worker process imports CasADi and builds the solver once (about a second), so processes pay
off only for many starts of an expensive study; the printed break-even says where.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from rolldesign.optimize import load_study, optimize

STUDY = Path(__file__).resolve().parents[1] / "studies" / "transient_roll_damping.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--starts", type=int, nargs="+", default=[20, 80, 160])
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    args = parser.parse_args()
    study = load_study(STUDY)
    optimize(study)  # build in this process first (not timed)
    print(
        f"{STUDY.name}: {len(study.variables)} variables, {len(study.constraints)} constraints "
        f"(3-DOF step-response metrics); {args.workers} worker processes, {os.cpu_count()} cores"
    )
    for starts in args.starts:
        tic = time.perf_counter()
        serial = optimize(study, starts=starts, seed=1)
        t_serial = time.perf_counter() - tic
        tic = time.perf_counter()
        parallel = optimize(study, starts=starts, seed=1, workers=args.workers)
        t_parallel = time.perf_counter() - tic
        same = serial.objective == parallel.objective and serial.starts_reached == parallel.starts_reached
        print(
            f"  {starts:4d} starts: serial {t_serial:6.2f} s, {args.workers} processes {t_parallel:6.2f} s "
            f"({t_serial / t_parallel:4.2f}x), same answer: {same}, {serial.starts_reached}/{starts} reached the best"
        )


if __name__ == "__main__":
    main()
