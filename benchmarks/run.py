"""The benchmark suite, one command: the default study's optimize() against a hand-written SLSQP peer,
re-solve speed, bulk evaluation (compiled, replayed, hand-written numpy, the memory floor, the transient
metrics against LAPACK), first-use compile times, multi-start on two processes. Prints each section,
then a JSON summary (and with --markdown the README's table: every row of issue 17's table).

Run: python benchmarks/run.py [--quick] [--json FILE] [--markdown]
Every ratio compares two runs in this process, on this machine; the figures are not test assertions.
On a machine shared with other work the absolute figures move a lot; the ratios much less.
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
import peer  # noqa: E402
import precision  # noqa: E402
import resolve  # noqa: E402
import scatter  # noqa: E402


def machine() -> dict:
    import casadi
    import numpy

    return {
        "python": platform.python_version(),
        "casadi": casadi.__version__,
        "numpy": numpy.__version__,
        "cores": os.cpu_count(),
        "processor": _cpu_model(),
        "load_average_1_min": os.getloadavg()[0],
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
    """The README's speed table from a summary: issue 17's rows, ours against a peer or the limit."""
    p, r, b, m = summary["peer"], summary["resolve"], summary["bulk"], summary["multistart"]
    d, t = m["default"], m["transient"]
    mps = lambda x: f"{x / 1e6:.1f} M/s"  # noqa: E731
    rows = [
        (
            "the benchmark NLP (the former default study: 8 variables, equivalent 2-DOF model), full `optimize()`",
            f"{p['optimize_median_ms']:.2f} ms ({', '.join(p['solvers_used'])}; solver call "
            f"{p['solver_call_median_ms']:.2f} ms)",
            f"the same NLP in plain Python formulas + scipy SLSQP, finite differences: "
            f"{p['slsqp_peer_median_ms']:.1f} ms, so {p['speedup_over_peer']:.1f}× (goal ≤ 0.6 ms, ≥ 10×)",
        ),
        (
            "the bundled default study (exact 3-DOF step response), `optimize()`",
            f"{p['exact_default_optimize_median_ms']:.0f} ms a re-solve; the first "
            f"{p['exact_default_first_optimize_s']:.1f} s (symbolic build)",
            f"the exact Hessian of the step-response NLP ({p['exact_default_hessian_instructions'] / 1e6:.2f} "
            "million instructions; one graph per operating point) in CasADi's SX virtual machine",
        ),
        (
            "the benchmark NLP with `jit=True` (compiled NLP functions)",
            f"{p['jit_optimize_median_ms']:.2f} ms",
            "builds once per process and study structure (~1 s here; a build expected to exceed a minute, "
            "e.g. the exact-model studies' ~200 s, is skipped with a note)",
        ),
        (
            "where the time goes in `optimize()`",
            f"{p['around_the_solver_median_ms']:.2f} ms ({p['around_the_solver_share']:.0%}) is Python around "
            f"the solver; one `evaluate()` {p['evaluate_all_metrics_ms']:.3f} ms on every metric",
            f"{p['evaluate_read_metrics_ms']:.3f} ms on the metrics the study reads",
        ),
        (
            're-solve, IPOPT / `method="sqp"` solver call',
            f"{r['median_resolve_ms']:.2f} ms / {r['sqp_median_resolve_ms']:.2f} ms",
            f"SLSQP on the CasADi functions {r['slsqp_fd_median_ms']:.0f} ms; build {r['build_seconds'] * 1e3:.0f} ms",
        ),
        (
            f"bulk steady-state metrics ({b['metrics']}), {b['designs']:.0e} designs, `evaluate()`",
            f"{mps(b['compiled_designs_per_second'])} compiled ({mps(b['compiled_workspace_designs_per_second'])}"
            f" into a reused `out=`), {b['threads']} threads",
            f"numpy replay {mps(b['replay_designs_per_second'])} "
            f"(compiled: {b['compiled_speedup_over_replay']:.1f}× its speed); "
            f"hand-written numpy {mps(b['hand_written_numpy_designs_per_second'])}; goal ≥ 30 M/s",
        ),
        (
            "the bulk Function alone (no flags)",
            f"{mps(b['raw_compiled_new_designs_per_second'])} new arrays, "
            f"{mps(b['raw_compiled_reused_designs_per_second'])} reused",
            f"memory floor {mps(b['memory_floor_new_designs_per_second'])} / "
            f"{mps(b['memory_floor_reused_designs_per_second'])} (compiled at "
            f"{b['raw_compiled_new_designs_per_second'] / b['memory_floor_new_designs_per_second']:.0%} / "
            f"{b['raw_compiled_reused_designs_per_second'] / b['memory_floor_reused_designs_per_second']:.0%} of it); "
            f"replay {mps(b['raw_replay_designs_per_second'])}",
        ),
        (
            f"medium arrays, {b['medium_designs']:,} designs (replay)",
            f"{mps(b['medium_two_threads_designs_per_second'])} in 2 threads",
            f"{mps(b['medium_one_thread_designs_per_second'])} in one ({b['medium_thread_speedup']:.2f}×)",
        ),
    ]
    if "transient_designs" in b:
        rows.append(
            (
                f"bulk with the transient metrics, {b['transient_designs']:,} designs",
                f"{b['transient_compiled_designs_per_second'] / 1e3:.0f} k designs/s compiled",
                f"numpy replay {b['transient_replay_designs_per_second'] / 1e3:.0f} k/s "
                f"(compiled: {b['transient_speedup_over_replay']:.1f}× its speed); "
                "LAPACK `eigvals` of the state matrices "
                f"alone {b['transient_eigvals_designs_per_second'] / 1e3:.0f} k/s; goal ≥ 500 k/s",
            )
        )
        build = f"{b['steady_build_seconds']:.1f} s steady-state, {b['transient_build_seconds']:.0f} s with transient"
    else:
        build = f"{b['steady_build_seconds']:.1f} s steady-state"
    rows += [
        ("first-use compile (once per machine, cached)", build, "below the pay-back size the replay runs instead"),
        (
            f"multi-start, {m['starts']} starts, 2 processes (warm pool)",
            f"{d['warm_pool_speedup']:.2f}× (transient study {t['warm_pool_speedup']:.2f}×)",
            f"goal ≥ 1.8×; serial {d['serial_seconds']:.2f} s; new pool per call {d['new_pool_speedup']:.2f}×",
        ),
        (
            "bulk vs casadi `Function.map`, numpy in/out",
            f"{b['speedup_over_function_map']:.0f}× faster",
            f"`map` {mps(b['function_map_designs_per_second'])}",
        ),
    ]
    if "precision" in summary:
        q = summary["precision"]
        rows.append(
            (
                f"precision on active bounds, {q['studies']} studies",
                f"SQP (default): {q['sqp']['off_bound_above_1e-9']} studies off a bound by > 1e-9 "
                f"(largest {q['sqp']['largest_off_bound']:.0e})",
                f"IPOPT: {q['ipopt']['off_bound_above_1e-9']} (largest {q['ipopt']['largest_off_bound']:.0e})",
            )
        )
    if "scatter" in summary:
        c = summary["scatter"]
        rows.append(
            (
                f"bulk sweep of {c['designs']:.0e} designs on a dask `LocalCluster` ({c['workers']} processes)",
                f"{c['seconds']:.0f} s, {mps(c['designs_per_second'])}",
                f"{c['speedup_over_one_process']:.2f}× one process ({mps(c['one_process_designs_per_second'])})",
            )
        )
    machine = summary["machine"]
    head = (
        f"Measured on {machine['cores']} cores ({machine['processor']}), Python {machine['python']}, "
        f"CasADi {machine['casadi']}, numpy {machine['numpy']}, 1-minute load average "
        f"{machine['load_average_1_min']:.1f} at the start:\n\n"
        "| work | rolldesign | a peer or the limit |\n|---|---|---|\n"
    )
    return head + "\n".join(f"| {a} | {b_} | {c} |" for a, b_, c in rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer solves and designs (a smoke run)")
    parser.add_argument("--json", metavar="FILE", help="also write the JSON summary to FILE")
    parser.add_argument("--markdown", action="store_true", help="also print the README's table")
    args = parser.parse_args()
    summary = {"machine": machine()}
    summary["peer"] = r = peer.run(10 if args.quick else 60)
    print(peer.report(r), flush=True)
    summary["resolve"] = r = resolve.run(20 if args.quick else 100)
    print(resolve.report(r), flush=True)
    summary["bulk"] = r = bulk.run(
        100_000 if args.quick else 1_000_000, 3 if args.quick else 5, 0 if args.quick else 100_000
    )
    print(bulk.report(r), flush=True)
    summary["multistart"] = r = multistart.run(16 if args.quick else 64, 2, 1 if args.quick else 3)
    print(multistart.report(r), flush=True)
    summary["precision"] = r = precision.run(10 if args.quick else 50)
    print(precision.report(r), flush=True)
    try:
        summary["scatter"] = r = scatter.run(3_000_000 if args.quick else 100_000_000)
        print(scatter.report(r), flush=True)
    except ImportError:
        print("scatter: dask.distributed is not installed (pip install -e '.[dev]'): skipped", flush=True)
    b = summary["bulk"]
    summary["goals"] = {
        "optimize_median_at_most_0.6_ms": summary["peer"]["optimize_median_ms"] <= 0.6,
        "optimize_at_least_10x_slsqp_peer": summary["peer"]["speedup_over_peer"] >= 10,
        "resolve_median_at_most_5_ms": summary["resolve"]["median_resolve_ms"] <= 5,
        "bulk_at_least_30e6_designs_per_s": b["designs_per_second"] >= 30e6,
        "bulk_transient_at_least_5e5_designs_per_s": b.get("transient_compiled_designs_per_second", 0) >= 5e5,
        "bulk_within_2x_hand_written_numpy": b["ratio_to_hand_written_numpy"] <= 2,
        "multistart_at_least_1.8x_on_2_processes": summary["multistart"]["default"]["warm_pool_speedup"] >= 1.8,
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
