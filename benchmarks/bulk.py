"""Benchmark: bulk evaluation, steady-state metrics for 10^6 designs and all metrics for 10^5.

Run: python benchmarks/bulk.py [--designs N] [--transient_designs N] [--repeats R]
Measured, same process, same designs: `rolldesign.evaluate` with numpy-array design fields, compiled
(`rolldesign.compute.native`: the library built first into a fresh temporary cache folder, which times the
first-use compile) and replayed with numpy (`ROLLDESIGN_COMPILE=0`); the bulk Function alone (no flags),
into new and into reused (`Workspace`) arrays; the memory floor (writing the outputs, new and reused);
medium arrays (10^5) in one thread and two. Peers: a hand-written vectorised numpy implementation of the
same formulas (theory sections 2-7, below; also the check: agreement to 1e-12), casadi ``Function.map``
with numpy in/out, and for the transient metrics LAPACK ``numpy.linalg.eigvals`` of the 3-DOF state
matrices alone (the least any eigen-analysis of them costs).
"""

from __future__ import annotations

import os
import tempfile
import time
from contextlib import contextmanager
from importlib.resources import files

import numpy as np
from _common import main, median_time

import rolldesign as rd
from rolldesign.compute import native, vectorize
from rolldesign.model import evaluation as metrics
from rolldesign.model.compiled import compiled_model
from rolldesign.model.registry import STEADY_STATE_METRICS
from rolldesign.model.symbols import vehicle_values
from rolldesign.model.three_dof import state_space_function

SPEED, LATERAL_ACCELERATION = 27.8, 3.0


def hand_written(v: rd.Vehicle, d: dict[str, np.ndarray], speed: float, a_y: float) -> dict[str, np.ndarray]:
    """The steady-state metrics written out by hand in numpy, equation by equation (docs/theory.md)."""
    m, ms, g, lf, lr = v.mass, v.sprung_mass, v.gravity, v.cg_to_front_axle, v.cg_to_rear_axle
    l = lf + lr
    kpf, kpr, hf, hr = (
        d[n]
        for n in ("roll_stiffness_front", "roll_stiffness_rear", "roll_centre_height_front", "roll_centre_height_rear")
    )
    gf, gr, sf, sr = (d[n] for n in ("camber_rate_front", "camber_rate_rear", "roll_steer_front", "roll_steer_rear"))
    ef = 1 / (1 + v.compliance_steer_front * v.cornering_stiffness_front)
    er = 1 / (1 + v.compliance_steer_rear * v.cornering_stiffness_rear)
    kf, kr = ef * v.cornering_stiffness_front, er * v.cornering_stiffness_rear
    kcf, kcr = ef * v.camber_stiffness_front, er * v.camber_stiffness_rear
    out = {}
    out["roll_axis_height"] = hra = (hf * lr + hr * lf) / l
    out["roll_arm"] = hs = v.cg_height - hra
    out["roll_stiffness_total"] = kphi = kpf + kpr
    out["roll_stiffness_split"] = kpf / kphi
    out["effective_roll_stiffness"] = keff = kphi - ms * g * hs
    out["roll_gradient"] = grad = ms * hs / keff
    out["load_transfer_front"] = wf = ms / v.track_front * (kpf * hs / keff + lr * hf / l)
    out["load_transfer_rear"] = wr = ms / v.track_rear * (kpr * hs / keff + lf * hr / l)
    out["load_transfer_distribution_front"] = wf / (wf + wr)
    static_f, static_r = m * g * lr / (2 * l), m * g * lf / (2 * l)
    out["wheel_lift_lateral_acceleration_front"] = static_f / wf
    out["wheel_lift_lateral_acceleration_rear"] = static_r / wr
    out["stability_factor"] = a = -m / (2 * l**2) * (lf * kf - lr * kr) / (kf * kr)
    bf = ms * hs * (kcf / kf * gf - sf) / (lf * keff)
    br = ms * hs * (sr - kcr / kr * gr) / (lr * keff)
    out["roll_stability_factor"] = b = (lf * bf + lr * br) / l
    out["equivalent_stability_factor"] = ae = a + b
    out["understeer_gradient"] = ae * l
    with np.errstate(invalid="ignore"):
        out["characteristic_speed"] = np.sqrt(1 / ae)
        out["critical_speed"] = np.sqrt(-1 / ae)
    out["yaw_rate_gain"] = speed / l / (1 + ae * speed**2)
    lfe, lre = lf * (1 + bf * speed**2), lr * (1 + br * speed**2)
    p2 = 4 * kf * kr * l * (lfe + lre) / (m * v.yaw_inertia * speed**2) - 2 * (lf * kf - lr * kr) / v.yaw_inertia
    out["natural_frequency_squared"] = p2
    damping = 2 * (kf + kr) / (m * speed) + 2 * (lf * lfe * kf + lr * lre * kr) / (v.yaw_inertia * speed)
    with np.errstate(invalid="ignore"):
        out["natural_frequency"] = wn = np.sqrt(p2)
    out["damping_ratio"] = damping / (2 * wn)
    out["roll_angle"] = phi = grad * a_y
    force_f, force_r = m * a_y * lr / (2 * l), m * a_y * lf / (2 * l)
    out["front_slip_angle"] = beta_f = (force_f + v.camber_stiffness_front * gf * phi) / v.cornering_stiffness_front
    out["rear_slip_angle"] = beta_r = (force_r + v.camber_stiffness_rear * gr * phi) / v.cornering_stiffness_rear
    compliance = v.compliance_steer_front * force_f - v.compliance_steer_rear * force_r
    out["steer_angle"] = l * a_y / speed**2 + beta_f - beta_r + (sr - sf) * phi + compliance
    out["side_slip_angle"] = sr * phi + lr * a_y / speed**2 - v.compliance_steer_rear * force_r - beta_r
    out["inner_wheel_load_front"] = inner_f = static_f - wf * a_y
    out["inner_wheel_load_rear"] = inner_r = static_r - wr * a_y
    out["wheel_lift_margin_front"] = inner_f / static_f
    out["wheel_lift_margin_rear"] = inner_r / static_r
    return out


@contextmanager
def _setting(name: str, value: str | None):
    saved = os.environ.get(name)
    if value is None:
        os.environ.pop(name, None)
    else:
        os.environ[name] = value
    try:
        yield
    finally:
        if saved is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = saved


def _random_designs(design: rd.Design, n: int, seed: int = 7) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    fields = {
        name: getattr(design, name) + rng.uniform(-0.3, 0.3, n) * max(abs(getattr(design, name)), 0.05)
        for name in rd.Design.field_names()
    }
    fields["roll_stiffness_front"] = np.abs(fields["roll_stiffness_front"])
    fields["roll_stiffness_rear"] = np.abs(fields["roll_stiffness_rear"])
    return fields


def first_build(names: tuple[str, ...]) -> tuple[float, native.BulkFunction]:
    """Seconds to build the bulk library of ``names`` into a fresh cache folder (the first use on a
    machine), and the `BulkFunction` that then uses it (the folder stays until the process ends)."""
    folder = tempfile.mkdtemp(prefix="rolldesign-bench-")
    with _setting("XDG_CACHE_HOME", folder):
        function = metrics._evaluation("linear", metrics._needed("linear", names))
        bulk = native.BulkFunction(function)
        tic = time.perf_counter()
        path = native.build(function)
        seconds = time.perf_counter() - tic
        assert path is not None, "no C compiler: nothing compiled to measure"
        bulk._compiled = native.CompiledFunction(function, path)
    return seconds, bulk


def run(designs: int = 1_000_000, repeats: int = 5, transient_designs: int = 100_000) -> dict:
    vehicle, design = rd.load(files("rolldesign") / "examples" / "sedan.toml")
    fields = _random_designs(design, designs)
    many = design.replace(**fields)
    names = list(STEADY_STATE_METRICS)
    needed = metrics._needed("linear", tuple(names))
    out: dict = {"designs": designs, "metrics": len(names), "threads": vectorize.THREADS}

    build_seconds, bulk = first_build(tuple(names))
    out["steady_build_seconds"] = build_seconds
    metrics._bulk.cache_clear()

    def evaluate():
        return rd.evaluate(vehicle, many, SPEED, LATERAL_ACCELERATION, metrics=names)

    # evaluate(): compiled (the library just built) and replayed, interleaved so that a slower stretch of
    # the shared machine hits both alike
    with _setting("XDG_CACHE_HOME", str(bulk._compiled.path.parents[1])), _setting("ROLLDESIGN_COMPILE", None):
        evaluate()
        assert isinstance(metrics._bulk("linear", needed).engine(designs), native.CompiledFunction)
        t_compiled, result = median_time(evaluate, repeats)
        with _setting("ROLLDESIGN_COMPILE", "0"):
            t_ours, replayed = median_time(evaluate, repeats)
            threads, vectorize.THREADS = vectorize.THREADS, 1
            try:
                t_one, _ = median_time(evaluate, repeats)
            finally:
                vectorize.THREADS = threads
        workspace = vectorize.Workspace()
        t_workspace, _ = median_time(
            lambda: rd.evaluate(vehicle, many, SPEED, 3.0, metrics=names, out=workspace), repeats
        )
    for name in result:
        np.testing.assert_array_equal(
            result[name], replayed[name], err_msg=name
        )  # bit-identical (rolldesign.compute.native)

    # the bulk Function alone (the evaluate() figures include its flags and blanking)
    rows = [vehicle_values(vehicle), [fields[n] for n in rd.Design.field_names()], [SPEED], [LATERAL_ACCELERATION], []]
    engine = bulk._compiled
    t_raw_new, _ = median_time(lambda: engine.rows(*rows), repeats)
    reused = vectorize.Workspace()
    t_raw_reused, _ = median_time(lambda: engine.rows(*rows, out=reused), repeats)
    t_raw_replay, _ = median_time(lambda: bulk.replay.rows(*rows), repeats)
    n_out = len(needed)
    t_floor_new, _ = median_time(lambda: np.empty((n_out, designs)).fill(0.0), repeats)
    block = np.empty((n_out, designs))
    t_floor_reused, _ = median_time(lambda: block.fill(0.0), repeats)

    t_hand, reference = median_time(lambda: hand_written(vehicle, fields, SPEED, LATERAL_ACCELERATION), repeats)
    stable = result["roll_stable"] > 0
    for name in names:
        want = np.broadcast_to(reference[name], stable.shape)[stable]
        np.testing.assert_allclose(result[name][stable], want, rtol=1e-12, atol=1e-300, err_msg=name)

    # medium arrays: 10^5 designs, one thread against two (issue 17: they ran on one core)
    medium = design.replace(**{n: v[:100_000] for n, v in fields.items()})
    with _setting("ROLLDESIGN_COMPILE", "0"):
        medium_eval = lambda: rd.evaluate(vehicle, medium, SPEED, LATERAL_ACCELERATION, metrics=names)  # noqa: E731
        t_medium_two, _ = median_time(medium_eval, repeats)
        vectorize.THREADS = 1
        try:
            t_medium_one, _ = median_time(medium_eval, repeats)
        finally:
            vectorize.THREADS = threads

    sample = min(designs, 20_000)
    model = compiled_model("linear")
    mapped = model.subset(tuple(names)).map(sample)
    block_in = np.array([fields[n][:sample] for n in rd.Design.field_names()])
    v = np.array(vehicle_values(vehicle))
    t_map, _ = median_time(
        lambda: np.asarray(mapped(v, block_in, SPEED, LATERAL_ACCELERATION, np.zeros((0, sample)))), 3
    )
    t_map *= designs / sample
    out |= {
        "designs_per_second": designs / t_compiled,
        "seconds": t_compiled,
        "compiled_designs_per_second": designs / t_compiled,
        "compiled_workspace_designs_per_second": designs / t_workspace,
        "replay_designs_per_second": designs / t_ours,
        "compiled_speedup_over_replay": t_ours / t_compiled,
        "one_thread_designs_per_second": designs / t_one,
        "one_thread_ratio_to_hand_written_numpy": t_one / t_hand,
        "hand_written_numpy_designs_per_second": designs / t_hand,
        "ratio_to_hand_written_numpy": t_compiled / t_hand,
        "replay_ratio_to_hand_written_numpy": t_ours / t_hand,
        "raw_compiled_new_designs_per_second": designs / t_raw_new,
        "raw_compiled_reused_designs_per_second": designs / t_raw_reused,
        "raw_replay_designs_per_second": designs / t_raw_replay,
        "memory_floor_new_designs_per_second": designs / t_floor_new,
        "memory_floor_reused_designs_per_second": designs / t_floor_reused,
        "medium_designs": 100_000,
        "medium_two_threads_designs_per_second": 100_000 / t_medium_two,
        "medium_one_thread_designs_per_second": 100_000 / t_medium_one,
        "medium_thread_speedup": t_medium_one / t_medium_two,
        "function_map_designs_per_second": designs / t_map,
        "speedup_over_function_map": t_map / t_compiled,
        "roll_stable_share": float(stable.mean()),
    }
    if transient_designs:
        out |= transient(vehicle, design, transient_designs, max(1, repeats // 2))
    return out


def transient(vehicle: rd.Vehicle, design: rd.Design, designs: int, repeats: int) -> dict:
    """All metrics (the transient ones included) for ``designs`` designs: compiled against replayed,
    and LAPACK eigvals of the state matrices alone."""
    fields = _random_designs(design, designs, seed=11)
    names = tuple(rd.METRICS)
    build_seconds, bulk = first_build(names)
    rows = [vehicle_values(vehicle), [fields[n] for n in rd.Design.field_names()], [SPEED], [0.0], []]
    t_compiled, fast = median_time(lambda: bulk._compiled.rows(*rows), repeats)
    t_replay, slow = median_time(lambda: bulk.replay.rows(*rows), 1)
    fast, slow = fast[0], slow[0]
    same_nan = bool((np.isnan(fast) == np.isnan(slow)).all())
    finite = np.isfinite(slow) & np.isfinite(fast)
    difference = float(np.max(np.abs(fast - slow)[finite] / np.maximum(np.abs(slow[finite]), 1e-300)))
    function = state_space_function()
    a = vectorize.NumpyFunction(function).rows(
        vehicle_values(vehicle), [fields[n] for n in rd.Design.field_names()], [SPEED]
    )[0]
    rows_of, columns_of = function.sparsity_out(0).get_triplet()  # A's structural nonzeros
    stack = np.zeros((designs, 4, 4))
    stack[:, rows_of, columns_of] = a.T
    t_eig, _ = median_time(lambda: np.linalg.eigvals(stack), repeats)
    return {
        "transient_designs": designs,
        "transient_build_seconds": build_seconds,
        "transient_compiled_designs_per_second": designs / t_compiled,
        "transient_replay_designs_per_second": designs / t_replay,
        "transient_speedup_over_replay": t_replay / t_compiled,
        "transient_eigvals_designs_per_second": designs / t_eig,
        "transient_nan_pattern_equal": same_nan,
        "transient_max_relative_difference": difference,
    }


def report(r: dict) -> str:
    lines = [
        f"bulk evaluation: {r['designs']:,} random designs of the sedan, all {r['metrics']} steady-state metrics",
        f"  evaluate(), compiled                {r['compiled_designs_per_second'] / 1e6:7.2f} M designs/s  "
        f"({r['compiled_speedup_over_replay']:.1f}x the replay; goal >= 30 M/s)",
        f"  evaluate(), compiled, reused out=   {r['compiled_workspace_designs_per_second'] / 1e6:7.2f} M designs/s",
        f"  evaluate(), numpy replay            {r['replay_designs_per_second'] / 1e6:7.2f} M designs/s  "
        f"({r['threads']} threads; one thread {r['one_thread_designs_per_second'] / 1e6:.2f} M/s)",
        f"  the bulk Function alone, compiled   {r['raw_compiled_new_designs_per_second'] / 1e6:7.2f} M designs/s new "
        f"arrays, {r['raw_compiled_reused_designs_per_second'] / 1e6:.2f} M/s reused "
        f"(memory floor {r['memory_floor_new_designs_per_second'] / 1e6:.0f} / "
        f"{r['memory_floor_reused_designs_per_second'] / 1e6:.0f} M/s); replay "
        f"{r['raw_replay_designs_per_second'] / 1e6:.2f} M/s",
        f"  hand-written numpy                  "
        f"{r['hand_written_numpy_designs_per_second'] / 1e6:7.2f} M designs/s  "
        f"(compiled evaluate() takes {r['ratio_to_hand_written_numpy']:.2f}x its time)",
        f"  medium arrays, {r['medium_designs']:,} designs (replay)  "
        f"{r['medium_two_threads_designs_per_second'] / 1e6:.2f} M/s in 2 threads, "
        f"{r['medium_one_thread_designs_per_second'] / 1e6:.2f} M/s in one ({r['medium_thread_speedup']:.2f}x)",
        f"  casadi Function.map, numpy in/out   {r['function_map_designs_per_second'] / 1e6:7.2f} M designs/s  "
        f"(compiled {r['speedup_over_function_map']:.0f}x faster)",
        f"  first-use build of the steady-state library: {r['steady_build_seconds']:.1f} s",
    ]
    if "transient_designs" in r:
        lines += [
            f"transient: {r['transient_designs']:,} designs, all metrics",
            f"  compiled                 {r['transient_compiled_designs_per_second'] / 1e3:7.1f} k designs/s  "
            f"({r['transient_speedup_over_replay']:.1f}x the replay; goal >= 500 k/s)",
            f"  numpy replay             {r['transient_replay_designs_per_second'] / 1e3:7.1f} k designs/s",
            f"  LAPACK eigvals of A alone{r['transient_eigvals_designs_per_second'] / 1e3:7.1f} k designs/s",
            f"  first-use build {r['transient_build_seconds']:.0f} s; compiled vs replay: NaN pattern equal "
            f"{r['transient_nan_pattern_equal']}, largest relative difference "
            f"{r['transient_max_relative_difference']:.1e}",
        ]
    return "\n".join(lines)


if __name__ == "__main__":
    main(__doc__, run, report, designs=1_000_000, repeats=5, transient_designs=100_000)
