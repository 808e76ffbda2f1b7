"""The benchmark suite, one command: re-solve speed against SLSQP-FD, bulk evaluation against
hand-written numpy, multi-start on two processes. Prints each section, then a JSON summary.

Run: python benchmarks/run.py [--quick] [--json FILE]
Every ratio compares two runs in this process, on this machine; the figures are not test assertions.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bulk  # noqa: E402
import multistart  # noqa: E402
import resolve  # noqa: E402


def machine() -> dict:
    import casadi
    import numpy

    return {
        "python": platform.python_version(),
        "casadi": casadi.__version__,
        "numpy": numpy.__version__,
        "cores": os.cpu_count(),
        "processor": platform.processor() or platform.machine(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer solves and designs (a smoke run)")
    parser.add_argument("--json", metavar="FILE", help="also write the JSON summary to FILE")
    args = parser.parse_args()
    summary = {"machine": machine()}
    summary["resolve"] = r = resolve.run(20 if args.quick else 100)
    print(resolve.report(r), flush=True)
    summary["bulk"] = r = bulk.run(100_000 if args.quick else 1_000_000, 3 if args.quick else 5)
    print(bulk.report(r), flush=True)
    summary["multistart"] = r = multistart.run(16 if args.quick else 64, 2, 1 if args.quick else 3)
    print(multistart.report(r), flush=True)
    summary["goals"] = {
        "resolve_median_at_most_5_ms": summary["resolve"]["median_resolve_ms"] <= 5,
        "resolve_at_least_10x_slsqp_fd": summary["resolve"]["speedup_over_slsqp_fd"] >= 10,
        "bulk_at_least_5e6_designs_per_s": summary["bulk"]["designs_per_second"] >= 5e6,
        "bulk_within_2x_hand_written_numpy": summary["bulk"]["ratio_to_hand_written_numpy"] <= 2,
        "multistart_at_least_1.7x_on_2_processes": summary["multistart"]["default"]["warm_pool_speedup"] >= 1.7,
    }
    text = json.dumps(summary, indent=2)
    print(text)
    if args.json:
        from rolldesign.output import write_atomic

        write_atomic(args.json, text + "\n")


if __name__ == "__main__":
    main()
