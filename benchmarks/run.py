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
        "processor": _cpu_model(),
    }


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def markdown(summary: dict) -> str:
    """The README's speed table from a summary."""
    r, b, m = summary["resolve"], summary["bulk"], summary["multistart"]
    d, t = m["default"], m["transient"]
    rows = [
        ("default study (8 variables): build", f"{r['build_seconds'] * 1e3:.0f} ms", "once per study structure"),
        ("re-solve, median IPOPT time", f"{r['median_resolve_ms']:.2f} ms", "goal ≤ 5 ms"),
        (
            "re-solve vs scipy SLSQP, finite differences",
            f"{r['speedup_over_slsqp_fd']:.1f}× faster",
            f"goal ≥ 10×; SLSQP {r['slsqp_fd_median_ms']:.0f} ms",
        ),
        (
            're-solve with `method="sqp"` (opt-in), median',
            f"{r['sqp_median_resolve_ms']:.2f} ms",
            f"{r['sqp_speedup_over_ipopt']:.1f}× faster than IPOPT, same optimum",
        ),
        (
            f"bulk: {b['metrics']} steady-state metrics, 10⁶ designs",
            f"{b['designs_per_second'] / 1e6:.1f} M designs/s",
            f"goal ≥ 5 M/s; {b['threads']} threads",
        ),
        (
            "bulk vs hand-written vectorised numpy",
            f"{b['ratio_to_hand_written_numpy']:.2f}× its time",
            f"goal ≤ 2×; numpy {b['hand_written_numpy_designs_per_second'] / 1e6:.1f} M/s",
        ),
        (
            "bulk in one thread",
            f"{b['one_thread_designs_per_second'] / 1e6:.1f} M designs/s",
            f"{b['one_thread_ratio_to_hand_written_numpy']:.2f}× the numpy time",
        ),
        ("bulk vs casadi `Function.map`, numpy in/out", f"{b['speedup_over_function_map']:.0f}× faster", ""),
        (
            f"multi-start, {m['starts']} starts, 2 processes (warm pool)",
            f"{d['warm_pool_speedup']:.2f}×",
            f"goal ≥ 1.7×; serial {d['serial_seconds']:.2f} s",
        ),
        (
            f"multi-start, {m['starts']} starts, transient study (warm pool)",
            f"{t['warm_pool_speedup']:.2f}×",
            f"serial {t['serial_seconds']:.2f} s",
        ),
        (
            f"multi-start, {m['starts']} starts, new pool per call",
            f"{d['new_pool_speedup']:.2f}×",
            "process start-up dominates",
        ),
    ]
    machine = summary["machine"]
    head = (
        f"Measured on {machine['cores']} cores ({machine['processor']}), Python {machine['python']}, "
        f"CasADi {machine['casadi']}, numpy {machine['numpy']}:\n\n| measure | figure | note |\n|---|---|---|\n"
    )
    return head + "\n".join(f"| {a} | {b_} | {c} |" for a, b_, c in rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer solves and designs (a smoke run)")
    parser.add_argument("--json", metavar="FILE", help="also write the JSON summary to FILE")
    parser.add_argument("--markdown", action="store_true", help="also print the README's table")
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
    if args.markdown:
        print(markdown(summary))
    if args.json:
        from rolldesign.output import write_atomic

        write_atomic(args.json, text + "\n")


if __name__ == "__main__":
    main()
