"""Exact sensitivities of every metric to every vehicle and design parameter (CasADi AD).

``derivatives[i, j]`` = d metric_i / d parameter_j (SI); ``elasticities[i, j]`` = that derivative
times parameter_j / metric_i: the % change of the metric per % change of the parameter.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from ..errors import InputError
from ..interrupts import deferred_interrupt
from ..model.compiled import compiled_model, tyre_kind, tyre_values
from ..model.evaluation import wanted_metrics
from ..model.guards import check_roll_stability, operating_point
from ..model.symbols import design_values, vehicle_values
from ..params import Design, Vehicle, car_field_info
from ..report import display_factor, format_number, format_table

PARAMETERS = tuple(f"vehicle.{n}" for n in Vehicle.field_names()) + tuple(f"design.{n}" for n in Design.field_names())


@cache
def _jacobian_function(kind: str, names: tuple[str, ...]) -> ca.Function:
    """(vehicle, design, V, a_y, tyre) -> (``names``' metrics, their Jacobian in (vehicle, design)).

    Built from the model pruned to ``names`` (`CompiledModel.subset`), so asking for a cheap metric
    does not differentiate the transient ones.
    """
    f = compiled_model(kind).subset(names)
    v, d = ca.SX.sym("v", f.size1_in(0)), ca.SX.sym("d", f.size1_in(1))
    speed, a_y, tyre = ca.SX.sym("V"), ca.SX.sym("a_y"), ca.SX.sym("tyre", f.size1_in(4))
    metrics = f(v, d, speed, a_y, tyre)
    with deferred_interrupt():
        return ca.Function(
            "rolldesign_sensitivity", [v, d, speed, a_y, tyre], [metrics, ca.jacobian(metrics, ca.vertcat(v, d))]
        )


#: Which parameters `Sensitivity.ranked` ranks: name -> prefixes of `PARAMETERS`.
PARAMETER_GROUPS = {"design": ("design.",), "vehicle": ("vehicle.",), "all": ("design.", "vehicle.")}


@dataclass(frozen=True)
class Sensitivity:
    """Derivatives of metrics with respect to parameters at one operating point (SI)."""

    metrics: tuple[str, ...]
    parameters: tuple[str, ...]
    metric_values: np.ndarray
    parameter_values: np.ndarray
    derivatives: np.ndarray
    speed: float
    lateral_acceleration: float

    @property
    def elasticities(self) -> np.ndarray:
        """(d m / d p) (p / m); 0 where p = 0 (no relative change exists), NaN where m = 0."""
        with np.errstate(divide="ignore", invalid="ignore"):
            e = self.derivatives * self.parameter_values[None, :] / self.metric_values[:, None]
        e[:, self.parameter_values == 0] = 0.0
        return e

    def ranked(self, metric: str, top: int | None = None, parameters: str = "design") -> list[tuple[str, float, float]]:
        """(parameter, derivative, elasticity) by decreasing |elasticity| (then |derivative|).

        ``parameters``: "design" (default: the roll design, what a study varies), "vehicle" (the fixed
        car, e.g. mass, cornering stiffness, gravity) or "all". Parameters that do not move the metric
        (derivative 0) are left out.
        """
        if parameters not in PARAMETER_GROUPS:
            raise InputError(f"parameters = {parameters!r}: expected one of {', '.join(map(repr, PARAMETER_GROUPS))}")
        prefixes = PARAMETER_GROUPS[parameters]
        i = self.metrics.index(metric)
        rows = list(zip(self.parameters, self.derivatives[i], self.elasticities[i]))
        rows = [r for r in rows if r[1] != 0.0 and r[0].startswith(prefixes)]
        rows.sort(key=lambda r: (-abs(r[2]) if np.isfinite(r[2]) else 0.0, -abs(r[1])))
        return rows[:top]

    def display_derivative(self, metric: str, parameter: str) -> str:
        """d metric / d parameter in engineering units: ``"0.1234 deg/g per kN*m/rad"``."""
        from ..model.registry import metric_info

        info = metric_info(metric)
        p = car_field_info(parameter.split(".", 1)[1])
        derivative = self.derivatives[self.metrics.index(metric), self.parameters.index(parameter)]
        shown = derivative * display_factor(info.unit, info.display) / display_factor(p["unit"], p["display"])
        return f"{format_number(shown)} {info.display + ' ' if info.display else ''}per {p['display'] or '-'}"

    def table(self, metric: str, top: int | None = 12, parameters: str = "design") -> str:
        """Ranked text table (`ranked`): elasticity and the derivative in display units."""
        from ..model.registry import metric_info

        info = metric_info(metric)
        rows = []
        for name, _, elasticity in self.ranked(metric, top, parameters):
            shown, unit = self.display_derivative(metric, name).split(" ", 1)
            unit = f"- {unit}" if unit.startswith("per ") else unit
            rows.append((name, format_number(elasticity), shown, unit))
        value = self.metric_values[self.metrics.index(metric)] * display_factor(info.unit, info.display)
        head = f"{metric} = {format_number(value)} {info.display}: {info.description}"
        if not rows:
            return head + f"\n(no {parameters} parameter moves it)"
        return head + "\n" + format_table(rows, ("parameter", "elasticity", "derivative", "unit"))

    def figure(self, metrics: Sequence[str] | None = None, top: int = 10, parameters: str = "design"):
        """Bars of the largest elasticities of each metric, with derivatives (`rolldesign.plots.sensitivity_figure`)."""
        from ..plots.elasticities import sensitivity_figure  # figures sit above the analyses

        return sensitivity_figure(self, metrics, top, parameters)

    def to_dict(self) -> dict:
        """{metric: {parameter: {"derivative": ..., "elasticity": ...}}} (SI, JSON-safe)."""
        e = self.elasticities
        return {
            m: {
                p: {
                    "derivative": float(self.derivatives[i, j]),
                    "elasticity": float(e[i, j]) if np.isfinite(e[i, j]) else None,
                }
                for j, p in enumerate(self.parameters)
            }
            for i, m in enumerate(self.metrics)
        }


def sensitivity(
    vehicle: Vehicle,
    design: Design,
    speed: object,
    metrics: Sequence[str] | None = None,
    lateral_acceleration: object = 0.0,
) -> Sensitivity:
    """Exact derivatives (algorithmic differentiation of the model's SX graph) of metrics.

    Parameters
    ----------
    vehicle, design
        The car and its roll design.
    speed, lateral_acceleration
        Operating point, SI numbers or unit strings.
    metrics
        Names (default: every metric of the car's model).
    """
    speed, a_y = operating_point(speed, lateral_acceleration)
    kind = tyre_kind(vehicle)
    names = wanted_metrics(kind, metrics)
    v, d = vehicle_values(vehicle), design_values(design)
    values, jac = _jacobian_function(kind, (*names, "effective_roll_stiffness"))(v, d, speed, a_y, tyre_values(vehicle))
    values, jac = np.asarray(values).ravel(), np.asarray(jac)
    check_roll_stability(values[-1])
    return Sensitivity(names, PARAMETERS, values[:-1], np.array(v + d, dtype=float), jac[:-1], speed, a_y)
