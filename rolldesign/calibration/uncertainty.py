"""What a calibration's uncertainty means for the model's answers (docs/calibration.md C11, C13): the sigma
of a metric of the calibrated car, and of a change of design (a study's predicted effect), propagated
through the exact Jacobian of the compiled model with respect to the fitted parameters."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from ..model.compiled import compiled_model, tyre_kind, tyre_values
from ..model.symbols import design_values, vehicle_values
from ..params import Design
from .least_squares import COMPONENT_TOLERANCE
from .predictions import car_vectors

if TYPE_CHECKING:  # (result.py calls this module: no import back at run time)
    from .result import Calibration


@cache
def _metric_function(kind: str, metric: str, names: tuple[str, ...]) -> ca.Function:
    """(theta, scale, vehicle, design, speed, a_y, tyre) -> (metric, d metric / d theta)."""
    function = compiled_model(kind).function
    theta, scale = ca.SX.sym("theta", len(names)), ca.SX.sym("scale", len(names))
    vehicle, design = ca.SX.sym("vehicle", function.size1_in(0)), ca.SX.sym("design", function.size1_in(1))
    speed, a_y, tyre = ca.SX.sym("speed"), ca.SX.sym("a_y"), ca.SX.sym("tyre", function.size1_in(4))
    v, d = car_vectors(theta, names, scale, vehicle, design)
    value = compiled_model(kind).subset((metric,))(v, d, speed, a_y, tyre)
    return ca.Function(
        f"{metric}_of_theta", [theta, scale, vehicle, design, speed, a_y, tyre], [value, ca.jacobian(value, theta)]
    )


def _value_and_gradient(calibration: Calibration, metric: str, design: Design, speed: float, a_y: float):
    """The metric and its gradient over the fitted (scaled) parameters for ``design`` on the calibrated car.

    A fitted design field that ``design`` sets to another value is the design's there, not the fit's:
    its value is passed through and its gradient is 0 (the design fixes it).
    """
    vehicle = calibration.start_vehicle
    function = _metric_function(tyre_kind(vehicle), metric, calibration.names)
    theta, scale = np.array(calibration.fit.theta, dtype=float), calibration.scale
    fixed = np.zeros(len(theta), bool)
    for k, name in enumerate(calibration.names):
        if name in Design.field_names() and getattr(design, name) != getattr(calibration.design, name):
            fixed[k], theta[k] = True, getattr(design, name) / scale[k]
    vectors = vehicle_values(vehicle), design_values(design)
    value, gradient = function(theta, scale, *vectors, speed, a_y, tyre_values(vehicle))
    return float(value), np.where(fixed, 0.0, np.asarray(gradient).ravel())


def _sigma(calibration: Calibration, gradient: np.ndarray) -> float | None:
    """sqrt(g' Cov g) (C11), or None when g has a component along a direction the tests do not identify."""
    null = calibration.fit.null_directions
    if null.size and np.linalg.norm(null.T @ gradient) > COMPONENT_TOLERANCE * max(np.linalg.norm(gradient), 1e-300):
        return None
    return float(np.sqrt(max(gradient @ calibration.fit.covariance @ gradient, 0.0)))


@dataclass(frozen=True)
class PredictedChange:
    """One metric before and after a design change on a calibrated car, the change and its 1 sigma (SI)."""

    metric: str
    speed: float
    lateral_acceleration: float
    before: float
    after: float
    change: float
    std: float | None  # None: the change depends on what the tests do not identify

    @property
    def significant(self) -> bool | None:
        """True when the change is larger than 2 sigma (None without a sigma)."""
        return None if self.std is None else abs(self.change) > 2 * self.std


def metric_std(calibration: Calibration, metric: str, speed: float, lateral_acceleration: float = 0.0):
    """(value, 1 sigma) of a metric of the calibrated car (C11); sigma None where not identified."""
    if calibration.fit is None:
        return float("nan"), None
    value, gradient = _value_and_gradient(calibration, metric, calibration.design, speed, lateral_acceleration)
    return value, _sigma(calibration, gradient)


def predicted_change(
    calibration: Calibration, design: Design, metric: str, speed: float, lateral_acceleration: float = 0.0
) -> PredictedChange:
    """The change of ``metric`` from the calibrated design to ``design`` and its 1 sigma (C13).

    Both designs are read on the calibrated vehicle with the fitted parameters; the sigma is that of the
    difference, sqrt(grad(q_after - q_before)' Cov grad(...)), so what both share cancels.
    """
    before, g0 = _value_and_gradient(calibration, metric, calibration.design, speed, lateral_acceleration)
    after, g1 = _value_and_gradient(calibration, metric, design, speed, lateral_acceleration)
    return PredictedChange(
        metric, speed, lateral_acceleration, before, after, after - before, _sigma(calibration, g1 - g0)
    )


def study_changes(calibration: Calibration, result) -> list[PredictedChange]:
    """Each target and constraint of an optimised study on the calibrated car: its predicted change with sigma.

    Parameters
    ----------
    calibration
        The calibration whose car the study optimised (``study.vehicle``, ``study.design`` =
        ``calibration.vehicle``, ``calibration.design``).
    result
        The `rolldesign.Result` of `rolldesign.optimize`.
    """
    from ..optimization.reevaluation import read_point

    if calibration.fit is None:
        return []
    rows = []
    for requirement in (*result.targets, *result.constraints):
        speed, a_y = read_point(requirement)
        rows.append(predicted_change(calibration, result.design, requirement.metric, speed, a_y))
    return rows
