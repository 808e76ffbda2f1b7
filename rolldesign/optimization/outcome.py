"""From a solve to a `Result`: the answer re-checked (feasibility, the elastic problem where the
constraints conflict), the message that says what the design shown is, the notes and sensitivities."""

from __future__ import annotations

import numpy as np

from . import feasibility, hardware_variables
from .case_reads import case_of
from .elastic import elastic_design
from .encoding import Numbers, decode, reads
from .feasibility import CONSTRAINT_TOLERANCE, constraint_rows
from .influence import no_effect_notes
from .limits import beyond_limit
from .messages import conflict_message, target_notes
from .postoptimal import requirement_sensitivities, target_gradients
from .problem import Problem
from .proxy_watch import proxy_watch
from .reevaluation import DEFAULT_SPEED, LazyMetrics, baseline_read, read_metrics
from .result import Result, TargetResult
from .solvers import Solve
from .study import STUDY_CAR, OperatingPoint, Study


def result_of(
    study: Study,
    problem: Problem,
    numbers: Numbers,
    run: Solve,
    feasible: bool,
    starts: int,
    reached: int,
    iterations: int,
    solve_time: float,
) -> Result:
    z, lam_g = run.z, run.lam_g if run.converged else np.zeros_like(run.lam_g)  # no multipliers without an optimum
    # the least-violation design only where the constraints fail at IPOPT's answer (not merely where
    # IPOPT stopped early at a design that meets them: that is reported as the last iterate)
    iterate_feasible = feasible or feasibility.feasible(study, problem, numbers, z)
    elastic = elastic_design(problem, numbers, z) if not iterate_feasible and study.constraints else None
    if elastic is not None:
        z, lam_g = elastic, np.zeros_like(lam_g)
    vehicle, design = decode(study, problem, z, numbers)
    constraints = constraint_rows(study, vehicle, design, numbers, lam_g)
    conflicts = (
        ()
        if feasible
        else tuple(
            row
            for row, scale in zip(constraints, numbers.constraint_scales)
            if row.violation > CONSTRAINT_TOLERANCE * scale
        )
    )
    targets = tuple(
        TargetResult(
            t.metric,
            t.speed,
            t.lateral_acceleration,
            t.value,
            # NaN where the design has none
            baseline_read(
                study.vehicle_of(case_of(t) or STUDY_CAR, vehicle), design, t.metric, t.point, read_metrics(study)
            ),
            numbers.baseline_reads[i],
            t.weight,
            case_of(t),
            t.band,
        )
        for i, t in enumerate(study.targets)
    )
    success = run.converged and feasible
    beyond = [] if success else beyond_limit(study, vehicle, design)
    if success:
        message = ""
    elif beyond:
        message = "; ".join(beyond)
    elif conflicts and elastic is not None:
        message = conflict_message(study, constraints, conflicts, z)
    elif run.status == "Invalid_Number_Detected" and iterate_feasible:
        where = "at the starting point" if run.iterations == 0 else f"after {run.iterations} iterations"
        message = (
            f"IPOPT stopped {where} (Invalid_Number_Detected): a metric the study reads is undefined (NaN) "
            "there, e.g. natural_frequency or damping_ratio where P'^2 <= 0 (at or above the critical speed), "
            "or a metric at a lateral acceleration beyond the tyres' limit; "
            "the design shown is that point, NOT an optimum: start where the metrics exist (other bounds, "
            "more starts)"
        )
    elif not run.converged and iterate_feasible:
        message = (
            f"IPOPT did not converge ({run.status}): the design shown is its last iterate, which meets every "
            "constraint but is NOT an optimum"
        )
    elif elastic is not None:
        message = (
            f"IPOPT: {run.status}; the design shown meets every constraint (found by the least-violation "
            "problem) but is NOT an optimum"
        )
    elif not feasible and study.constraints:
        message = (
            f"IPOPT: {run.status}; not even the least-violation problem solves within the model's validity "
            f"guards ({'; '.join(dict.fromkeys(problem.guard_labels))}): the design shown is not feasible"
        )
    elif not run.converged:
        message = f"IPOPT did not converge ({run.status}): the design shown is its last iterate, NOT an optimum"
    else:
        message = "IPOPT converged but a constraint fails on re-evaluation: the design is not feasible"
    notes = no_effect_notes(study, numbers.fixed) + target_notes(study, problem, numbers, z, targets)
    point = _report_point(study)
    before = LazyMetrics(study.vehicle, study.design, point)
    after = LazyMetrics(vehicle, design, point)
    return Result(
        success=success,
        status=run.status,
        solver=run.solver,
        message=message,
        vehicle=vehicle,
        design=design,
        baseline=study.design,
        baseline_vehicle=study.vehicle,
        suspension=hardware_variables.decoded(study.variables, z, study.suspension),
        baseline_suspension=study.suspension,
        variables=tuple(v.name for v in study.variables),
        objective=problem.fast("objective")(z, numbers.p)[0].item(),
        targets=targets,
        constraints=tuple(constraints),
        metrics_point=point,
        metrics_before=before,
        metrics_after=after,
        iterations=iterations,
        solve_time=solve_time,
        starts=starts,
        starts_reached=reached,
        conflicts=conflicts,
        notes=tuple(notes),
        requirement_sensitivities=requirement_sensitivities(study, problem, numbers, run) if success else (),
        target_gradients=target_gradients(study, problem, numbers, z),
        proxy_watch=proxy_watch(study, vehicle, design),
        cases=tuple((case.name, study.vehicle_of(case.name, vehicle)) for case in study.cases),
    )


def _report_point(study: Study) -> OperatingPoint:
    speeds = [point.speed for _, point, _ in reads(study) if point.speed is not None]
    accelerations = [point.lateral_acceleration for _, point, _ in reads(study) if point.lateral_acceleration]
    return OperatingPoint(speeds[0] if speeds else DEFAULT_SPEED, accelerations[0] if accelerations else 0.0)
