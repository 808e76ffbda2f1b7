"""Benchmark: bulk evaluation of every steady-state metric of the linear model for 10^6 designs.

Run: python benchmarks/bulk.py [--designs N] [--repeats R]
Measured: `rolldesign.evaluate` with numpy-array design fields (the compiled SX graph replayed with
numpy, `rolldesign.vectorize`). Baselines, same process, same designs: a hand-written vectorised
numpy implementation of the same formulas (theory sections 2-7, below) and casadi ``Function.map``
with numpy in/out. The hand-written version is also the check: both must agree to 1e-12.
"""

from __future__ import annotations

from importlib.resources import files

import numpy as np
from _common import main, median_time

import rolldesign as rd
from rolldesign import vectorize
from rolldesign.model.compiled import compiled_model
from rolldesign.model.registry import STEADY_STATE_METRICS
from rolldesign.model.symbols import vehicle_values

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


def run(designs: int = 1_000_000, repeats: int = 5) -> dict:
    vehicle, design = rd.load(files("rolldesign") / "examples" / "sedan.toml")
    rng = np.random.default_rng(7)
    fields = {
        n: getattr(design, n) + rng.uniform(-0.3, 0.3, designs) * max(abs(getattr(design, n)), 0.05)
        for n in rd.Design.field_names()
    }
    fields["roll_stiffness_front"] = np.abs(fields["roll_stiffness_front"])
    fields["roll_stiffness_rear"] = np.abs(fields["roll_stiffness_rear"])
    many = design.replace(**fields)
    names = list(STEADY_STATE_METRICS)

    def ours():
        return rd.evaluate(vehicle, many, SPEED, LATERAL_ACCELERATION, metrics=names)

    ours()  # build the replay once (not timed)
    t_ours, result = median_time(ours, repeats)
    threads, vectorize.THREADS = vectorize.THREADS, 1
    try:
        t_one, _ = median_time(ours, repeats)
    finally:
        vectorize.THREADS = threads
    t_hand, reference = median_time(lambda: hand_written(vehicle, fields, SPEED, LATERAL_ACCELERATION), repeats)
    stable = result["roll_stable"] > 0
    for name in names:
        want = np.broadcast_to(reference[name], stable.shape)[stable]
        np.testing.assert_allclose(result[name][stable], want, rtol=1e-12, atol=1e-300, err_msg=name)

    sample = min(designs, 20_000)
    model = compiled_model("linear")
    mapped = model.subset(tuple(names)).map(sample)
    block = np.array([fields[n][:sample] for n in rd.Design.field_names()])
    v = np.array(vehicle_values(vehicle))
    t_map, _ = median_time(lambda: np.asarray(mapped(v, block, SPEED, LATERAL_ACCELERATION, np.zeros((0, sample)))), 3)
    t_map *= designs / sample
    return {
        "designs": designs,
        "metrics": len(names),
        "designs_per_second": designs / t_ours,
        "seconds": t_ours,
        "threads": threads,
        "one_thread_designs_per_second": designs / t_one,
        "one_thread_ratio_to_hand_written_numpy": t_one / t_hand,
        "hand_written_numpy_designs_per_second": designs / t_hand,
        "ratio_to_hand_written_numpy": t_ours / t_hand,
        "function_map_designs_per_second": designs / t_map,
        "speedup_over_function_map": t_map / t_ours,
        "roll_stable_share": float(stable.mean()),
    }


def report(r: dict) -> str:
    return "\n".join(
        [
            f"bulk evaluation: {r['designs']:,} random designs of the sedan, all {r['metrics']} steady-state metrics",
            f"  rolldesign.evaluate (numpy replay)  {r['designs_per_second'] / 1e6:7.2f} M designs/s  "
            f"({r['seconds']:.3f} s, {r['threads']} threads; goal >= 5 M/s)",
            f"  the same in one thread              {r['one_thread_designs_per_second'] / 1e6:7.2f} M designs/s  "
            f"({r['one_thread_ratio_to_hand_written_numpy']:.2f}x the hand-written time)",
            f"  hand-written numpy                  "
            f"{r['hand_written_numpy_designs_per_second'] / 1e6:7.2f} M designs/s  "
            f"(rolldesign takes {r['ratio_to_hand_written_numpy']:.2f}x its time; goal <= 2x)",
            f"  casadi Function.map, numpy in/out   {r['function_map_designs_per_second'] / 1e6:7.2f} M designs/s  "
            f"(rolldesign {r['speedup_over_function_map']:.1f}x faster)",
        ]
    )


if __name__ == "__main__":
    main(__doc__, run, report, designs=1_000_000, repeats=5)
