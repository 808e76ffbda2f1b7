"""Benchmark: how exactly IPOPT and SQP put an optimum on its active constraint bounds.

Run: python benchmarks/precision.py [--studies N]
The default study with its understeer target moved across 1-6 deg/g and its roll-gradient limit across
3.5-5 deg/g, so that in many of the studies the target cannot be met and the optimum sits on a
constraint bound. Per study and method, the largest distance of an active constraint's value from its
bound (relative to the bound), from the re-evaluation `optimize` does: an interior-point solver stops
within its tolerance of the bound, an active-set SQP lands on it.
"""

from __future__ import annotations

import numpy as np
from _common import EQUIVALENT_STUDY, main

from rolldesign.optimization import Constraint, Target, load_study, optimize

STUDY = EQUIVALENT_STUDY


def _off_bound(result) -> float:
    """Largest relative distance of an active constraint from its bound (0 with none active)."""
    worst = 0.0
    for c in result.constraints:
        if c.active:
            bound = c.max if c.max is not None and abs(c.value - c.max) <= abs(c.value - (c.min or 0.0)) else c.min
            worst = max(worst, abs(c.value - bound) / max(abs(bound), 1e-12))
    return worst


def run(studies: int = 50) -> dict:
    base = load_study(STUDY)
    cases = []
    for u, roll in zip(np.linspace(1.0, 6.0, studies), np.tile(np.linspace(3.5, 5.0, 5), studies)):
        constraints = tuple(
            Constraint("roll_gradient", max=f"{roll} deg/g") if c.metric == "roll_gradient" else c
            for c in base.constraints
        )
        cases.append(
            base.replace(
                targets=(Target("understeer_gradient", f"{u} deg/g"), *base.targets[1:]), constraints=constraints
            )
        )
    out = {"studies": studies}
    for method in ("ipopt", "sqp"):
        errors, failed, active = [], 0, 0
        for study in cases:
            result = optimize(study, method=method)
            if not result.success:
                failed += 1
                continue
            active += any(c.active for c in result.constraints)
            errors.append(_off_bound(result))
        errors = np.array(errors)
        out[method] = {
            "with_active_constraint": active,
            "off_bound_above_1e-9": int((errors > 1e-9).sum()),
            "largest_off_bound": float(errors.max()) if errors.size else 0.0,
            "failed": failed,
        }
    return out


def report(r: dict) -> str:
    lines = [f"precision: {r['studies']} studies, distance of active constraints from their bounds"]
    for method in ("ipopt", "sqp"):
        x = r[method]
        lines.append(
            f"  {method:6s} {x['off_bound_above_1e-9']:3d} studies off a bound by > 1e-9 (largest "
            f"{x['largest_off_bound']:.1e}); {x['with_active_constraint']} with an active constraint, "
            f"{x['failed']} failed"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    main(__doc__, run, report, studies=50)
