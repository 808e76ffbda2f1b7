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
from .symbols import symbols, tyre_symbols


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
def steady_state() -> nonlinear.SteadyState:
    """The symbolic load-sensitive steady state in the model symbols: one graph, shared by every
    tyre metric that reads it and by the convergence residuals `evaluate` checks (built once)."""
    s = symbols()
    tyre, _ = tyre_symbols()
    return nonlinear.SteadyState(s.vehicle, s.design, tyre, s.lateral_acceleration)


@cache
def expression_of(metric: Metric) -> ca.SX:
    """SX expression of one metric in the model symbols (built once per process)."""
    s = symbols()
    args = (s.vehicle, s.design, s.speed, s.lateral_acceleration)
    return ca.SX(metric.expression(*args, steady_state()) if metric.tyre else metric.expression(*args))
