"""Variables that no requirement of a study depends on: left at their baseline, and said so.

A variable on which no target, constraint or objective metric depends (in this model) has a flat
objective in its direction when the study has no change penalty, so a solver may leave it anywhere --
and moves it by how its iterations happen to go. It is then fixed at its baseline (its scaled start),
and the report explains why. (With a change penalty the penalty alone holds it at its baseline; the
check, which needs the Jacobian of every read, is then skipped.)

The test is numeric: the exact Jacobian of every read with respect to the scaled variables is zero
(to `TOLERANCE`) at the start and at two interior points of the box; a read that is undefined at a
point (NaN) counts as depending on everything there.
"""

from __future__ import annotations

import numpy as np

from ..model.compiled import tyre_kind
from ..units import convert
from .problem import Problem
from .study import Study, baseline_value, variable_units

#: |d scaled read / d scaled variable| at or below this is no dependence (reads are scaled to ~1).
TOLERANCE = 1e-10

#: Why a variable does not act in a model kind, for the note (theory section numbers).
REASONS = {
    ("roll_stiffness_split", "linear"): (
        "with linear tyres the split moves only how the lateral load transfer is shared between the axles, "
        "which a tyre whose cornering stiffness does not depend on load cannot see (theory section 9); "
        "add a [tyre] table or a requirement on the load transfer or the wheel loads"
    ),
}


def no_effect_variables(problem: Problem, p: list[float], start: np.ndarray) -> tuple[int, ...]:
    """Indices of the variables no read depends on (see the module notes)."""
    n = len(start)
    if n == 0 or problem.read_jacobian.size1_out(0) == 0:
        return ()
    flat = np.ones(n, dtype=bool)
    seen = np.zeros(n, dtype=bool)
    for z in (np.asarray(start, dtype=float), np.full(n, 0.3), np.full(n, 0.7)):
        jac = np.asarray(problem.read_jacobian(z, p)).reshape(-1, n)
        finite = np.all(np.isfinite(jac), axis=0)
        seen |= finite
        flat &= ~finite | np.all(np.abs(np.nan_to_num(jac)) <= TOLERANCE, axis=0)
    return tuple(int(i) for i in np.flatnonzero(flat & seen))


def no_effect_notes(study: Study, fixed: tuple[int, ...]) -> list[str]:
    """One note per fixed variable: it has no effect here, why, and the baseline it keeps."""
    kind = tyre_kind(study.vehicle)
    notes = []
    for i in fixed:
        variable = study.variables[i]
        unit, display, _ = variable_units(variable.name)
        value = convert(
            baseline_value(variable.name, study.vehicle, study.design),
            unit or "dimensionless",
            display or "dimensionless",
        )
        why = REASONS.get((variable.name, kind), "no target, constraint or objective of this study depends on it")
        notes.append(
            f"{variable.name} has no effect on this study in this model ({why}): left at its baseline "
            f"{value:.4g} {display}".rstrip()
        )
    return notes
