"""Exact sensitivities of every metric to every vehicle and design parameter (CasADi AD).

``derivatives[i, j]`` = d metric_i / d parameter_j (SI); ``elasticities[i, j]`` = that derivative
times parameter_j / metric_i: the % change of the metric per % change of the parameter;
``effects[i, j]`` = that derivative times the width of parameter_j's range (docs/theory.md S1): how
far the metric moves, to first order, over what a designer can change. Parameters are ranked by
the effect (an elasticity misleads where the baseline is near 0: a roll-steer rate of 0.02 rad/rad).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from ..car.plausibility import RANGES
from ..errors import InputError, suggest
from ..interrupts import deferred_interrupt
from ..model.compiled import compiled_model, tyre_kind, tyre_values
from ..model.evaluation import wanted_metrics
from ..model.guards import check_roll_stability, operating_point
from ..model.metric_values import point_label
from ..model.registry import metric_info
from ..model.symbols import design_values, vehicle_values
from ..params import Design, Vehicle, car_field_info
from ..report import display_factor, format_number, format_table
from ..rich_display import html_sections, html_table, optional
from ..units import to_si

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
    #: (lower, upper) of each parameter's range, SI, one row per parameter (NaN: no range known).
    ranges: np.ndarray | None = None

    @property
    def effects(self) -> np.ndarray:
        """d m / d p times the width of p's range (SI of the metric; eq. S1); NaN where p has no range."""
        ranges = self.ranges if self.ranges is not None else np.full((len(self.parameters), 2), np.nan)
        return self.derivatives * (ranges[:, 1] - ranges[:, 0])[None, :]

    @property
    def elasticities(self) -> np.ndarray:
        """(d m / d p) (p / m); 0 where p = 0 (no relative change exists), NaN where m = 0."""
        with np.errstate(divide="ignore", invalid="ignore"):
            e = self.derivatives * self.parameter_values[None, :] / self.metric_values[:, None]
        e[:, self.parameter_values == 0] = 0.0
        return e

    def ranked(
        self, metric: str, top: int | None = None, parameters: str = "design", by: str = "effect"
    ) -> list[tuple[str, float, float]]:
        """(parameter, derivative, elasticity) by decreasing |effect over the range| (``by="effect"``,
        eq. S1; parameters without a range after, by elasticity) or by decreasing |elasticity|
        (``by="elasticity"``), then |derivative|.

        ``parameters``: "design" (default: the roll design, what a study varies), "vehicle" (the fixed
        car, e.g. mass, cornering stiffness, gravity) or "all". Parameters that do not move the metric
        (derivative 0) are left out.
        """
        if parameters not in PARAMETER_GROUPS:
            raise InputError(f"parameters = {parameters!r}: expected one of {', '.join(map(repr, PARAMETER_GROUPS))}")
        if by not in ("effect", "elasticity"):
            raise InputError(f"by = {by!r}: expected 'effect' or 'elasticity'")
        prefixes = PARAMETER_GROUPS[parameters]
        i = self.metrics.index(metric)
        rows = list(zip(self.parameters, self.derivatives[i], self.elasticities[i], self.effects[i]))
        rows = [r for r in rows if r[1] != 0.0 and r[0].startswith(prefixes)]
        size = lambda x: -abs(x) if np.isfinite(x) else 0.0  # noqa: E731
        if by == "effect":
            rows.sort(key=lambda r: (not np.isfinite(r[3]), size(r[3]), size(r[2]), -abs(r[1])))
        else:
            rows.sort(key=lambda r: (size(r[2]), -abs(r[1])))
        return [r[:3] for r in rows[:top]]

    def effect(self, metric: str, parameter: str) -> float:
        """The metric's first-order change over the parameter's range, in the metric's display unit."""
        info = metric_info(metric)
        value = self.effects[self.metrics.index(metric), self.parameters.index(parameter)]
        return float(value * display_factor(info.unit, info.display))

    def display_derivative(self, metric: str, parameter: str) -> str:
        """d metric / d parameter in engineering units: ``"0.1234 deg/g per kN*m/rad"``."""
        info = metric_info(metric)
        p = car_field_info(parameter.split(".", 1)[1])
        derivative = self.derivatives[self.metrics.index(metric), self.parameters.index(parameter)]
        shown = derivative * display_factor(info.unit, info.display) / display_factor(p["unit"], p["display"])
        return f"{format_number(shown)} {info.display + ' ' if info.display else ''}per {p['display'] or '-'}"

    def table(self, metric: str, top: int | None = 12, parameters: str = "design") -> str:
        """Ranked text table (`ranked`): effect over the range, elasticity and derivative in display units."""
        info = metric_info(metric)
        rows = []
        for name, _, elasticity in self.ranked(metric, top, parameters):
            shown, unit = self.display_derivative(metric, name).split(" ", 1)
            unit = f"- {unit}" if unit.startswith("per ") else unit
            rows.append((name, format_number(self.effect(metric, name)), self.range_label(name),
                         format_number(elasticity), shown, unit))  # fmt: skip
        value = self.metric_values[self.metrics.index(metric)] * display_factor(info.unit, info.display)
        head = f"{metric} = {format_number(value)} {info.display}: {info.description}"
        if not rows:
            return head + f"\n(no {parameters} parameter moves it)"
        header = ("parameter", f"effect over range [{info.display or '-'}]", "range", "elasticity", "derivative")
        return head + "\n" + format_table(rows, (*header, "unit"))

    def range_label(self, parameter: str) -> str:
        """The parameter's range in its display unit: ``"2 to 500 kN*m/rad"`` ("-" where none is known)."""
        if self.ranges is None:
            return "-"
        low, high = self.ranges[self.parameters.index(parameter)]
        if not np.isfinite(low):
            return "-"
        p = car_field_info(parameter.split(".", 1)[1])
        k = display_factor(p["unit"], p["display"])
        return f"{format_number(low * k)} to {format_number(high * k)} {p['display']}".rstrip()

    def figure(self, metrics: Sequence[str] | None = None, top: int = 10, parameters: str = "design"):
        """Bars of the largest elasticities of each metric, with derivatives (`rolldesign.plots.sensitivity_figure`)."""
        from ..plots.elasticities import sensitivity_figure  # figures sit above the analyses

        return sensitivity_figure(self, metrics, top, parameters)

    def __repr__(self) -> str:
        at = point_label(self.speed, self.lateral_acceleration)
        tops = [f"{m}: {self.ranked(m, 1)[0][0]}" for m in self.metrics[:3] if self.ranked(m, 1)]
        more = ", ..." if len(self.metrics) > 3 else ""
        return f"<Sensitivity at {at} of {len(self.metrics)} metrics; largest effect: {', '.join(tops)}{more}>"

    def _repr_html_(self, top: int = 8) -> str:
        """Per metric the `table` rows (ranked by the effect over the range) as HTML."""
        tables = []
        for metric in self.metrics:
            head = self.table(metric, 0).splitlines()[0]
            cells = [self._row_cells(metric, name) for name, _, _ in self.ranked(metric, top)]
            header = ("parameter", f"effect over range [{metric_info(metric).display or '-'}]", "range",
                      "elasticity", "derivative")  # fmt: skip
            tables.append(html_table(header, cells, head))
        at = point_label(self.speed, self.lateral_acceleration)
        return html_sections(f"<b>Sensitivity at {at}</b>", *tables)

    def _row_cells(self, metric: str, name: str) -> tuple[str, ...]:
        elasticity = self.elasticities[self.metrics.index(metric), self.parameters.index(name)]
        return (name, format_number(self.effect(metric, name)), self.range_label(name), format_number(elasticity),
                self.display_derivative(metric, name))  # fmt: skip

    def to_pandas(self):
        """A DataFrame with one row per (metric, parameter): derivative, elasticity, effect over the
        range and the range, SI (``attrs["units"]``). Needs pandas (the ``notebook`` extra)."""
        pd = optional("pandas", "Sensitivity.to_pandas")
        ranges = self.ranges if self.ranges is not None else np.full((len(self.parameters), 2), np.nan)
        e, f = self.elasticities, self.effects
        rows = [
            (m, p, self.derivatives[i, j], e[i, j], f[i, j], ranges[j, 0], ranges[j, 1])
            for i, m in enumerate(self.metrics)
            for j, p in enumerate(self.parameters)
        ]
        frame = pd.DataFrame(rows, columns=["metric", "parameter", "derivative", "elasticity", "effect", "low", "high"])
        frame.attrs["units"] = {"derivative": "metric SI unit per parameter SI unit", "effect": "metric SI unit"}
        return frame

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
    ranges: Mapping[str, tuple[object, object]] | None = None,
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
    ranges
        Field name (``"roll_steer_rear"``) -> (lower, upper), SI numbers or unit strings: the ranges
        the effects are taken over (eq. S1), e.g. a study's variable bounds. Default for every other
        field: its usual road-car range (`rolldesign.car.plausibility.RANGES`).
    """
    speed, a_y = operating_point(speed, lateral_acceleration)
    kind = tyre_kind(vehicle)
    names = wanted_metrics(kind, metrics)
    v, d = vehicle_values(vehicle), design_values(design)
    values, jac = _jacobian_function(kind, (*names, "effective_roll_stiffness"))(v, d, speed, a_y, tyre_values(vehicle))
    values, jac = np.asarray(values).ravel(), np.asarray(jac)
    check_roll_stability(values[-1])
    return Sensitivity(
        names, PARAMETERS, values[:-1], np.array(v + d, dtype=float), jac[:-1], speed, a_y, _ranges(ranges or {})
    )


def _ranges(given: Mapping[str, tuple[object, object]]) -> np.ndarray:
    """(lower, upper) per entry of `PARAMETERS`, SI: ``given`` first, else `RANGES`, else NaN."""
    fields = {p.split(".", 1)[1]: k for k, p in enumerate(PARAMETERS)}
    out = np.full((len(PARAMETERS), 2), np.nan)
    for name, k in fields.items():
        if name in RANGES:
            out[k] = RANGES[name]
    for name, bounds in given.items():
        field = name.split(".", 1)[-1]
        if field not in fields:
            raise InputError(f"ranges: {name!r} is not a Vehicle or Design field{suggest(field, fields)}")
        unit = car_field_info(field)["unit"]
        low, high = (to_si(x, unit, f"ranges.{field}") for x in bounds)
        if not high > low:
            raise InputError(f"ranges.{field} = {list(bounds)!r}: expected lower < upper")
        out[fields[field]] = (low, high)
    return out
