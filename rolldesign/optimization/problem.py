"""The NLP of a study, built once per structure from the model's CasADi expressions.

Decision variables are the study's variables scaled to [0, 1] by their bounds. Everything numeric
that a user changes between solves -- the car, the baseline design, variable bounds, target values,
weights, operating points, constraint bounds -- enters as the NLP parameter vector ``p``, so a study
with the same *structure* (which metrics, which variables) reuses the built IPOPT solver.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from types import SimpleNamespace
from typing import ClassVar

import casadi as ca

from ..car.suspension import AXLES, Suspension, is_hardware_variable, split_variable_name
from ..compute.fast_call import FastFunction
from ..interrupts import deferred_interrupt
from ..model.compiled import compiled_model
from ..model.modes import CROSSING_BAND
from ..model.registry import MODE_METRICS, RESPONSE_METRICS
from ..params import Design, Vehicle
from .parameter_blocks import ParameterBlocks as _Parameters
from .solver_builds import build_jit_solver, build_solver
from .variables import DERIVED_VARIABLES, VEHICLE_VARIABLES

#: Guard: K_phi' >= ROLL_STABILITY_MARGIN * K_phi keeps the optimiser away from roll instability.
ROLL_STABILITY_MARGIN = 0.05
#: Guard: P'^2 >= this [1/s^2] wherever natural frequency or damping ratio is used (oscillatory yaw mode).
MIN_NATURAL_FREQUENCY_SQUARED = 1e-2
#: Metrics that exist only while the equivalent 2-DOF model has an oscillatory yaw mode.
NEEDS_OSCILLATORY_YAW = {"natural_frequency", "damping_ratio"}
#: Guard: max real eigenvalue <= -this [1/s] wherever a step or frequency response is read.
MIN_DECAY_RATE = 1e-2
#: Mode metrics blended near a yaw/roll crossing (docs/transient.md M1): wherever one is read, the yaw
#: participation share is kept >= 1/2 + modes.CROSSING_BAND, so the value read is the mode's own.
LABELLED_MODE_METRICS = {"yaw_natural_frequency", "yaw_damping_ratio", "roll_natural_frequency", "roll_damping_ratio"}
#: Guard (load-sensitive tyres): lateral_acceleration_limit >= this * |a_y| at every read.
LIMIT_MARGIN = 1.01
#: Guard (hardpoint variables): N of (12.10) >= this * its value on the built car (theory section 12).
LINKAGE_MARGIN = 0.05


@dataclass(frozen=True)
class Structure:
    """What the built solver depends on (everything else is a parameter).

    ``targets`` and ``constraints`` hold one entry per (requirement, load case) read: the metric and
    the index of its case among ``cases`` (the number of load cases); ``objective_cases`` the cases
    whose ``objective_metric`` is summed; ``worst_case`` minimises the largest per-case target error.
    """

    kind: str
    variables: tuple[str, ...]
    targets: tuple[str, ...]
    constraints: tuple[str, ...]
    objective_metric: str | None
    objective_sense: str
    cases: int = 1
    target_cases: tuple[int, ...] = ()
    constraint_cases: tuple[int, ...] = ()
    objective_cases: tuple[int, ...] = (0,)
    worst_case: bool = False
    #: The car's hardware when the study varies some of it (its fixed quantities are constants of the
    #: NLP, theory section 12); None otherwise, so that cars without hardware variables share solvers.
    suspension: Suspension | None = None
    #: Per read (in `reads` order), the first read at the same operating point and load case: reads that
    #: share a point read one graph (the modal factorisation at 100 km/h once, not once per metric read
    #: there); () for none shared.
    shared_points: tuple[int, ...] = ()

    @property
    def reads(self) -> tuple[tuple[str, int], ...]:
        """(metric, case) of every read: targets, then constraints, then the objective metric per case."""
        objective = [(self.objective_metric, c) for c in self.objective_cases] if self.objective_metric else []
        return (
            *zip(self.targets, self.target_cases or (0,) * len(self.targets)),
            *zip(self.constraints, self.constraint_cases or (0,) * len(self.constraints)),
            *objective,
        )

    @property
    def guards(self) -> tuple[tuple[str, int | None], ...]:
        """Implicit constraints, each (kind, index); reads are numbered as in `reads`:

        - ("roll", c): for every case c, static roll stability;
        - ("yaw", i): read i needs an oscillatory yaw mode of the equivalent 2-DOF model;
        - ("inertia", c): a 3-DOF mode or response is read: a positive-definite mass matrix, every case;
        - ("stable", i): read i is a step or frequency response, which needs a stable 3-DOF car;
        - ("modes", i): read i is a yaw/roll mode metric: the modes must not be near a crossing (M1);
        - ("limit", i): load-sensitive tyres: read i's lateral acceleration must be below the limit;
        - ("epigraph", c): worst case: the bound t >= case c's target error.
        - ("linkage", axle): hardpoints of that axle are variables: its instant centre stays clear of
          the tyre contact point (theory 12.10).
        """
        reads = [name for name, _ in self.reads]
        guards: list[tuple[str, int | None]] = [("roll", c) for c in range(self.cases)]
        guards += [("yaw", i) for i, name in enumerate(reads) if name in NEEDS_OSCILLATORY_YAW]
        if any(name in MODE_METRICS or name in RESPONSE_METRICS for name in reads):
            guards += [("inertia", c) for c in range(self.cases)]
        guards += [("stable", i) for i, name in enumerate(reads) if name in RESPONSE_METRICS]
        guards += [("modes", i) for i, name in enumerate(reads) if name in LABELLED_MODE_METRICS]
        if self.kind != "linear":
            guards += [("limit", i) for i in range(len(reads))]
        if self.worst_case:
            guards += [("epigraph", c) for c in range(self.cases)]
        if self.suspension is not None:
            moved = {split_variable_name(name) for name in self.variables if is_hardware_variable(name)}
            for axle, hardware in self.suspension.axles().items():
                points = {quantity for moved_axle, quantity in moved if moved_axle == axle} & set(hardware.quantities())
                if hasattr(hardware.geometry, "denominator") and any(q.endswith(("_y", "_z")) for q in points):
                    guards.append(("linkage", AXLES.index(axle)))
        return tuple(guards)


class Problem:
    """The built NLP of one `Structure`: IPOPT solver, its elastic twin, and helper functions."""

    builds: ClassVar[int] = 0  # how many problems were built in this process (tests check reuse)

    def __init__(self, structure: Structure):
        Problem.builds += 1
        self.structure = structure
        model = compiled_model(structure.kind)
        n, nt, nc = len(structure.variables), len(structure.targets), len(structure.constraints)
        read_cases = [case for _, case in structure.reads]
        n_vehicle, n_tyre = len(Vehicle.field_names()), model.function.size1_in(4)
        self.params = P = _Parameters(
            {
                "vehicle": structure.cases * n_vehicle,
                "tyre": structure.cases * n_tyre,
                "baseline": len(Design.field_names()),
                "lower": n,
                "upper": n,
                "start": n,
                "speed": len(read_cases),
                "lateral_acceleration": len(read_cases),
                "target_value": nt,
                "target_weight": nt,
                "target_scale": nt,
                "constraint_scale": nc,
                "change_weight": 1,
                "objective_weight": 1,
                "objective_scale": len(structure.objective_cases) if structure.objective_metric else 0,
            }
        )
        self.z = z = ca.SX.sym("z", n)
        vehicles, design = self._car(z)
        tyres = [P["tyre"][c * n_tyre : (c + 1) * n_tyre] for c in range(structure.cases)]
        self.car = ca.Function("car", [z, P.vector], [vehicles[0], design], ["z", "p"], ["vehicle", "design"])

        calls: dict[tuple, ca.SX] = {}  # (case, speed, a_y) -> every metric there: one graph a point

        def metric(name: str, i: int | None, speed=None, lateral_acceleration=None, case: int | None = None):
            """Metric ``name`` at read i's point and case (or at the given point, in ``case``): reads at one
            point and case (`Structure.shared_points`) take their metrics from one call of the model."""
            case = read_cases[i] if case is None else case
            point = structure.shared_points[i] if structure.shared_points and i is not None else i
            key = (
                case,
                point if speed is None else ("at", speed),
                point if lateral_acceleration is None else ("at", lateral_acceleration),
            )
            if key not in calls:
                speed = P["speed"][point] if speed is None else speed
                a_y = P["lateral_acceleration"][point] if lateral_acceleration is None else lateral_acceleration
                calls[key] = model.function(vehicles[case], design, speed, a_y, tyres[case])
            return calls[key][model.index(name)]

        target_values = [metric(name, i) for i, name in enumerate(structure.targets)]
        constraint_values = [metric(name, nt + i) for i, name in enumerate(structure.constraints)]
        residuals = [(value - P["target_value"][i]) / P["target_scale"][i] for i, value in enumerate(target_values)]
        errors = [P["target_weight"][i] * r**2 for i, r in enumerate(residuals)]
        case_errors = [
            sum((e for e, c in zip(errors, read_cases[:nt]) if c == case), ca.SX(0)) for case in range(structure.cases)
        ]
        other = P["change_weight"] * ca.sumsqr(z - P["start"])
        if structure.objective_metric:
            sign = 1 if structure.objective_sense == "minimize" else -1
            for k in range(len(structure.objective_cases)):
                value = metric(structure.objective_metric, nt + nc + k)
                other += sign * P["objective_weight"] * value / P["objective_scale"][k]
        # worst case (epigraph): min t + other, t >= E_c for every case; the design-only objective is max_c E_c
        if structure.worst_case:
            bound = ca.SX.sym("t")
            self.x, f = ca.vertcat(z, bound), bound + other
            self.objective = ca.Function("objective", [z, P.vector], [ca.mmax(ca.vertcat(*case_errors)) + other])
        else:
            bound = None
            self.x, f = z, sum(errors, ca.SX(0)) + other
            self.objective = ca.Function("objective", [z, P.vector], [f])
        self.case_errors = ca.Function("case_errors", [z, P.vector], [ca.vertcat(*case_errors)])
        g = [value / P["constraint_scale"][i] for i, value in enumerate(constraint_values)]
        self.guard_labels, self.guard_lower = [], []
        roll_inertia = Vehicle.field_names().index("roll_inertia")
        for kind, i in structure.guards:
            if kind == "roll":
                g.append(
                    metric("effective_roll_stiffness", None, 1.0, 0.0, case=i)
                    / metric("roll_stiffness_total", None, 1.0, 0.0, case=i)
                )
                label, lower = f"roll stability: K_phi' >= {ROLL_STABILITY_MARGIN:.0%} of K_phi", ROLL_STABILITY_MARGIN
            elif kind == "yaw":
                g.append(metric("natural_frequency_squared", i, lateral_acceleration=0.0))
                label, lower = "oscillatory yaw mode: P'^2 > 0", MIN_NATURAL_FREQUENCY_SQUARED
            elif kind == "inertia":
                g.append(
                    metric("reduced_roll_inertia", None, 1.0, 0.0, case=i) / P["vehicle"][i * n_vehicle + roll_inertia]
                )
                label, lower = "positive-definite 3-DOF mass matrix: reduced roll inertia >= 1 % of I_phi", 0.01
            elif kind == "stable":
                g.append(-metric("max_real_eigenvalue", i))  # at the read's a_y (linearised there, L1-L5)
                label, lower = "stable 3-DOF car: max real eigenvalue < 0", MIN_DECAY_RATE
            elif kind == "modes":
                g.append(metric("yaw_mode_participation", i))
                lower = 0.5 + CROSSING_BAND
                label = f"yaw and roll modes told apart: yaw participation share >= {lower:g} (no crossing)"
            elif kind == "linkage":
                axle = AXLES[i]
                changes = {q: v for (a, q), v in self._hardware.items() if a == axle}
                g.append(self.structure.suspension.axles()[axle].linkage_margin(self._tracks[axle], changes))
                label, lower = f"{axle} instant centre clear of the contact point (12.10)", LINKAGE_MARGIN
            elif kind == "limit":
                a_y = ca.fabs(P["lateral_acceleration"][i])
                g.append(metric("lateral_acceleration_limit", i) - LIMIT_MARGIN * a_y)
                label, lower = "steady state exists: a_y below the lateral-acceleration limit", 0.0
            else:
                g.append(bound - case_errors[i])
                label, lower = "worst case: bound above every case's target error", 0.0
            self.guard_labels.append(label)
            self.guard_lower.append(lower)
        self.f, self.g = f, ca.vertcat(*g)
        self.n_constraints = nc
        self.target_jacobian = ca.Function(
            "target_jacobian", [z, P.vector], [ca.jacobian(ca.vertcat(*residuals), z) if residuals else ca.SX(0, n)]
        )
        objective_read = [f - P["change_weight"] * ca.sumsqr(z - P["start"])] if structure.objective_metric else []
        self._reads = ca.vertcat(*residuals, *g[:nc], *objective_read)  # every requirement, scaled

    def _car(self, z: ca.SX) -> tuple[list[ca.SX], ca.SX]:
        """Each case's vehicle vector and the design vector, as expressions of the scaled variables z."""
        P, names = self.params, self.structure.variables
        value = {name: P["lower"][i] + (P["upper"][i] - P["lower"][i]) * z[i] for i, name in enumerate(names)}
        design_names = Design.field_names()
        design = {name: P["baseline"][i] for i, name in enumerate(design_names)}
        design.update({name: value[name] for name in names if name in design})
        hardware = {name: value[name] for name in names if is_hardware_variable(name)}
        vehicle_names = Vehicle.field_names()
        self._tracks = {axle: P["vehicle"][vehicle_names.index(f"track_{axle}")] for axle in AXLES}
        self._hardware = {split_variable_name(name): x for name, x in hardware.items()}
        suspension = self.structure.suspension
        if hardware or (suspension is not None and suspension.compliant()):
            # the roll parameters the hardware implies (12.1-12.21), in SX; on compliant tyres they follow
            # the whole car (12.19-12.21): its first case's vehicle and the rest of the design
            first = [P["vehicle"][i] for i in range(len(vehicle_names))]
            for name in set(names) & set(VEHICLE_VARIABLES):
                first[vehicle_names.index(name)] = value[name]
            car = SimpleNamespace(**dict(zip(vehicle_names, first)))
            design.update(suspension.design_fields(car, hardware, design))
        if set(names) & set(DERIVED_VARIABLES):
            front, rear = design["roll_stiffness_front"], design["roll_stiffness_rear"]
            total = value.get("roll_stiffness_total", front + rear)
            split = value.get("roll_stiffness_split", front / (front + rear))
            design["roll_stiffness_front"], design["roll_stiffness_rear"] = total * split, total * (1 - split)
        vehicle_names = Vehicle.field_names()
        vehicles = []
        for case in range(self.structure.cases):
            vehicle = [P["vehicle"][case * len(vehicle_names) + i] for i in range(len(vehicle_names))]
            for name in set(names) & set(VEHICLE_VARIABLES):
                vehicle[vehicle_names.index(name)] = value[name]
            vehicles.append(ca.vertcat(*vehicle))
        return vehicles, ca.vertcat(*(design[name] for name in design_names))

    def fast(self, name: str) -> FastFunction:
        """The Function attribute ``name`` (``car``, ``objective``, ``target_jacobian``, a solver) called
        through its buffer (`rolldesign.compute.fast_call`: numpy arrays, no casadi.DM conversion; a solver's
        statistics are the buffer's, ``fast(name).stats()``)."""
        calls = self.__dict__.setdefault("_fast_calls", {})
        if name not in calls:
            calls[name] = FastFunction(getattr(self, name))
        return calls[name]

    def guard_bounds(self) -> tuple[list[float], list[float]]:
        return list(self.guard_lower), [ca.inf] * len(self.guard_lower)

    def options(self, verbose: bool) -> dict:
        return {
            "ipopt.print_level": 5 if verbose else 0,
            "ipopt.sb": "yes",
            "print_time": int(verbose),
            "ipopt.max_iter": 500,
            "ipopt.tol": 1e-10,
            "show_eval_warnings": False,
        }

    @cached_property
    def read_jacobian(self) -> ca.Function:
        """(z, p) -> d(every scaled target residual, constraint and objective metric)/dz (built on first use:
        `influence` needs it only for studies without a change penalty)."""
        with deferred_interrupt():
            return ca.Function("read_jacobian", [self.z, self.params.vector], [ca.jacobian(self._reads, self.z)])

    @cached_property
    def solver(self) -> ca.Function:
        return build_solver("rolldesign_study", "ipopt", self._nlp, self.options(False))

    @cached_property
    def verbose_solver(self) -> ca.Function:
        return build_solver("rolldesign_study", "ipopt", self._nlp, self.options(True))

    @cached_property
    def _nlp(self) -> dict:
        return {"x": self.x, "p": self.params.vector, "f": self.f, "g": self.g}

    def sqp_options(self) -> dict:
        return {
            # DAQP (a dual active-set QP solver for small dense QPs) cold-starts every QP, so a solve does not
            # depend on what the solver solved before (qpOASES hot-starts from its last QP: answers that
            # differ in the last bits between a serial run and a process pool); DAQP needs a convex QP, so
            # the exact Hessian's negative eigenvalues are reflected (the iterates' KKT point is unchanged)
            "qpsol": "daqp",
            "qpsol_options": {"error_on_fail": False},
            "convexify_strategy": "eigen-reflect",
            "max_iter": SQP_MAX_ITER,
            "tol_pr": 1e-10,
            "tol_du": 1e-10,
            "print_header": False,
            "print_iteration": False,
            "print_status": False,
            "print_time": 0,
            "error_on_fail": False,
        }

    @cached_property
    def sqp_solver(self) -> ca.Function:
        """SQP (CasADi ``sqpmethod``, exact Hessian, qpOASES QPs) on the same NLP: the default's first try.

        qpOASES prints a licence banner when built and messages on failed QPs, straight to the file
        descriptors, so it is built (and run, `solvers.run_sqp`) quietly.
        """
        return build_solver("rolldesign_study_sqp", "sqpmethod", self._nlp, self.sqp_options(), quiet=True)

    @cached_property
    def jit_sqp_solver(self) -> ca.Function | None:
        """`sqp_solver` with the NLP's functions compiled (`jit_options`); None where that cannot be or would
        take more than `solver_builds.JIT_LIMIT` to build."""
        return build_jit_solver("rolldesign_study_sqp_jit", "sqpmethod", self._nlp, self.sqp_options(), self.sqp_solver)

    @cached_property
    def jit_solver(self) -> ca.Function | None:
        """`solver` (IPOPT) with the NLP's functions compiled (`jit_options`); None where that cannot be or
        would take more than `solver_builds.JIT_LIMIT` to build."""
        return build_jit_solver("rolldesign_study_jit", "ipopt", self._nlp, self.options(False), self.solver)

    @cached_property
    def elastic_solver(self) -> ca.Function:
        """min sum(slack) s.t. lower <= g_i + s_lo_i - s_hi_i <= upper (guards stay hard)."""
        nc = self.n_constraints
        s_lo, s_hi = ca.SX.sym("s_lo", nc), ca.SX.sym("s_hi", nc)
        g = ca.vertcat(self.g[:nc] + s_lo - s_hi, self.g[nc:])
        f = ca.sum1(s_lo + s_hi) + 1e-6 * ca.sumsqr(self.z - self.params["start"])
        nlp = {"x": ca.vertcat(self.x, s_lo, s_hi), "p": self.params.vector, "f": f, "g": g}
        return build_solver("rolldesign_elastic", "ipopt", nlp, self.options(False))


#: Iterations of the SQP fast path before it gives up and IPOPT solves (a failing SQP is slow).
SQP_MAX_ITER = 50

_PROBLEMS: dict[Structure, Problem] = {}


def problem_for(structure: Structure) -> Problem:
    """The built `Problem` of a structure (built on first use, then reused)."""
    if structure not in _PROBLEMS:
        with deferred_interrupt():  # building runs in CasADi's C++, which may drop a Ctrl-C
            _PROBLEMS[structure] = Problem(structure)
    return _PROBLEMS[structure]
