"""One metric: a named equation of the model modules with its SI and display units.

`Metric` is the record every registry family (`steady_state_metrics`, `transient_metrics`,
`tyre_metrics`) is made of; `expression_of` builds a metric's SX expression in the model symbols
(once per process), so that its dependence on the speed and the lateral acceleration is read from
the graph itself, and the compiled model (`compiled`) is built from the same expressions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import casadi as ca

from . import nonlinear
from .symbols import MAGIC_FORMULA_KINDS, symbols, tyre_inputs


@dataclass(frozen=True)
class Metric:
    """One evaluable quantity: its equation and its units (SI as computed, display for people)."""

    name: str
    unit: str
    display: str
    description: str
    expression: Callable[..., object]  # (v, d, speed, lateral_acceleration) -> SX
    #: True for a load-sensitive-tyre metric: ``expression(v, d, speed, a_y, steady)`` with
    #: ``steady`` a `nonlinear.SteadyState`.
    tyre: bool = False

    @property
    def needs_speed(self) -> bool:
        """True when the value depends on the speed V."""
        return bool(ca.depends_on(expression_of(self), symbols().speed))

    @property
    def needs_lateral_acceleration(self) -> bool:
        """True when the value depends on the lateral acceleration a_y."""
        return bool(ca.depends_on(expression_of(self), symbols().lateral_acceleration))


def _m(name, unit, display, description, expression) -> Metric:
    return Metric(name, unit, display, description, expression)


def _t(name, unit, display, description, expression) -> Metric:
    return Metric(name, unit, display, description, expression, tyre=True)


PER_G = "N/(m/s**2)"
GRADIENT = "rad/(m/s**2)"


@cache
def vehicle_symbols(kind: str = "linear"):
    """The vehicle every metric of a kind is written in: the model symbols, except that on Magic Formula
    tyres the cornering and camber stiffnesses are the tyres' at the static loads (`nonlinear.linear_car`),
    so every car (and every element of a bulk evaluation) has the linear car of its own tyre loads."""
    s = symbols()
    if kind not in MAGIC_FORMULA_KINDS:
        return s.vehicle
    return nonlinear.linear_car(s.vehicle, tyre_inputs(kind)[0])


@cache
def steady_state(kind: str = "load_sensitive") -> nonlinear.SteadyState:
    """The symbolic steady state of a nonlinear tyre kind in the model symbols: one graph, shared by
    every tyre metric that reads it and by the convergence residuals `evaluate` checks (built once)."""
    s = symbols()
    tyre, _ = tyre_inputs(kind)
    return nonlinear.SteadyState(vehicle_symbols(kind), s.design, tyre, s.lateral_acceleration)


#: Tyre kind -> a function giving every metric's expression of that kind, where a layer above keeps them
#: (`compiled.expressions`: the kinds whose compiled model is stored between processes). A metric's
#: expression (and its dependence on V or a_y) is then read from there, not built a second time.
EXPRESSION_SOURCES: dict[str, Callable[[], dict[str, ca.SX]]] = {}


@cache
def expression_of(metric: Metric, kind: str | None = None) -> ca.SX:
    """SX expression of one metric in the model symbols (once per process), for tyre kind ``kind``
    (default: load-sensitive for a tyre metric, else linear): from `EXPRESSION_SOURCES` where the kind
    has one, else `built_expression_of`."""
    kind = kind or ("load_sensitive" if metric.tyre else "linear")
    source = EXPRESSION_SOURCES.get(kind)
    return source()[metric.name] if source is not None else built_expression_of(metric, kind)


def built_expression_of(metric: Metric, kind: str) -> ca.SX:
    """SX expression of one metric in the model symbols, built from its equation."""
    s = symbols()
    args = (vehicle_symbols(kind), s.design, s.speed, s.lateral_acceleration)
    return ca.SX(metric.expression(*args, steady_state(kind)) if metric.tyre else metric.expression(*args))
