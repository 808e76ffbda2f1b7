"""`calibrate`: the car's parameters fitted to measured tests (docs/calibration.md C6-C12)."""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Mapping

import numpy as np

from ..car.test_files import Measurement, read_test
from ..errors import CalibrationWarning, InputError, suggest
from ..model.symbols import design_values, vehicle_values
from ..params import NON_NEGATIVE, POSITIVE, Design, Vehicle, car_field_info
from ..units import to_si
from . import least_squares
from .kc import kc_roll
from .pieces import Piece, default_parameters, piece
from .result import Calibration, TestResult

#: Scale of a fitted field that starts at 0, by its SI unit (a typical magnitude).
TYPICAL = {"rad/rad": 0.1, "m": 0.1, "rad/N": 1e-6, "N/rad": 1e4, "N*m*s/rad": 5e3, "kg*m**2": 100.0}
#: Bounds of a positive field, as multiples of its start.
POSITIVE_BOUNDS = (0.1, 10.0)
#: Bounds of a field of any sign, in multiples of its scale.
FREE_BOUNDS = (-1e3, 1e3)


def _tests(tests) -> list[Measurement]:
    if isinstance(tests, (Measurement, str, os.PathLike)):
        tests = [tests]
    out = [t if isinstance(t, Measurement) else read_test(t) for t in tests]
    if not out:
        raise InputError("tests = []: expected at least one measured test (rolldesign.read_test)")
    return out


def _parameters(parameters, dynamic: list[Measurement]) -> tuple[str, ...]:
    valid = (*Vehicle.field_names(), *Design.field_names())
    if parameters is None:
        return default_parameters(dynamic)
    if isinstance(parameters, str):
        parameters = [p.strip() for p in parameters.split(",") if p.strip()]
    names = tuple(parameters)
    for name in names:
        if name not in valid:
            raise InputError(f"parameters: {name!r} is not a Vehicle or Design field{suggest(name, valid)}")
    if len(set(names)) != len(names):
        raise InputError(f"parameters = {list(names)}: a field appears twice")
    return names


def _scale_and_bounds(names, vehicle, design) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Scale, scaled start (1, or 0 for a field at 0) and scaled bounds of the fitted fields."""
    scale, start, lower, upper = [], [], [], []
    for name in names:
        value = getattr(vehicle if name in Vehicle.field_names() else design, name)
        info = car_field_info(name)
        s = abs(value) or TYPICAL.get(info["unit"], 1.0)
        scale.append(s)
        start.append(value / s)
        if info["check"] in (POSITIVE, NON_NEGATIVE):
            lower.append(POSITIVE_BOUNDS[0] * value / s if value > 0 else 0.0)
            upper.append(POSITIVE_BOUNDS[1] * value / s if value > 0 else FREE_BOUNDS[1])
        else:
            lower.append(FREE_BOUNDS[0])
            upper.append(FREE_BOUNDS[1])
    return np.array(scale), np.array(start), np.array(lower), np.array(upper)


def _prior(priors, names, scale, start) -> tuple[np.ndarray, np.ndarray] | None:
    if not priors:
        return None
    if not isinstance(priors, Mapping):
        raise InputError(f"priors = {priors!r}: expected a dict of field name -> stated sigma")
    sigma = np.full(len(names), np.inf)
    for name, value in priors.items():
        if name not in names:
            raise InputError(f"priors: {name!r} is not a fitted parameter{suggest(name, names)}")
        unit = car_field_info(name)["unit"]
        s = to_si(value, unit, f"priors.{name}")
        if s <= 0:
            raise InputError(f"priors.{name} = {value!r}: expected a sigma > 0")
        sigma[names.index(name)] = s / scale[names.index(name)]
    return start, sigma


def calibrate(
    vehicle: Vehicle,
    design: Design,
    tests: Measurement | str | os.PathLike | Iterable[Measurement | str | os.PathLike],
    parameters: Iterable[str] | str | None = None,
    priors: Mapping[str, object] | None = None,
) -> Calibration:
    """Fit the car's parameters to measured tests by weighted nonlinear least squares (docs/calibration.md).

    Parameters
    ----------
    vehicle, design
        The car before calibration: the start of the fit and every parameter that is not fitted.
    tests
        Measured tests (`rolldesign.read_test` objects or paths of test CSV files).
    parameters
        `Vehicle` / `Design` field names to fit to the steady-state, step-steer and frequency-response
        tests (a list or "a,b,c"); default: the ones the given tests identify. K&C roll tests give their
        own fields (roll stiffness, roll centres, camber and roll-steer rates) by regression.
    priors
        Field name -> stated 1 sigma (SI number or unit string) of the car's value, a prior of the fit.

    Returns
    -------
    Calibration
        The calibrated car with values, sigma (None where the tests do not identify a field), the
        correlation, residuals and metrics before and after.

    Raises
    ------
    InputError
        No tests, an unknown field name, a prior on a field that is not fitted.
    """
    tests = _tests(tests)
    kc_tests = [t for t in tests if t.kind == "kc_roll"]
    dynamic = [t for t in tests if t.kind != "kc_roll"]
    kc, kc_lines = kc_roll(kc_tests, design) if kc_tests else ({}, [])
    start_design = design
    if kc:
        design = design.replace(**{k: v for k, (v, _) in kc.items()})
    names = _parameters(parameters, dynamic)
    if names and not dynamic:
        raise InputError(
            f"parameters = {list(names)}: no steady-state, step-steer or frequency-response test to fit them to"
        )
    overlap = sorted(set(names) & set(kc))
    if overlap:
        raise InputError(
            f"parameters: {overlap} are measured by the K&C test; fit them to the vehicle tests or the rig"
        )
    scale, start, lower, upper = _scale_and_bounds(names, vehicle, design)
    vv, dv = vehicle_values(vehicle), design_values(design)
    pieces = [piece(t, vehicle, design, names, scale) for t in dynamic]
    fit = None
    if names:
        fit = least_squares.fit(
            _stacked(pieces, scale, vv, dv),
            start,
            np.concatenate([p.measured for p in pieces]),
            np.concatenate([np.full(len(p.x), k) for k, p in enumerate(_channel_blocks(pieces))]),
            lower,
            upper,
            _prior(priors, names, scale, start),
        )
    return _result(vehicle, start_design, design, names, scale, start, pieces, fit, kc, kc_lines)


def _channel_blocks(pieces: list[Piece]) -> list[Piece]:
    """Each piece once per channel it fits (the noise of every channel of every test is its own, C8)."""
    return [p for p in pieces for _ in p.channels]


def _stacked(pieces: list[Piece], scale, vv, dv):
    def model(theta):
        values = [p(theta, scale, vv, dv) for p in pieces]
        return np.concatenate([v for v, _ in values]), np.vstack([J for _, J in values])

    return model


def _result(vehicle, start_design, design, names, scale, start, pieces, fit, kc, kc_lines) -> Calibration:
    values = {k: v for k, (v, _) in kc.items()}
    std: dict[str, float | None] = {k: s for k, (_, s) in kc.items()}
    theta = start if fit is None else fit.theta
    fitted = dict(zip(names, (theta * scale).tolist()))
    values |= fitted
    calibrated_vehicle = vehicle.replace(**{k: v for k, v in fitted.items() if k in Vehicle.field_names()})
    calibrated_design = design.replace(**{k: v for k, v in fitted.items() if k in Design.field_names()})
    if fit is not None:
        sigma = np.sqrt(np.diag(fit.covariance)) * scale
        std |= {n: (float(sigma[k]) if fit.identified[k] else None) for k, n in enumerate(names)}
        if not fit.converged:
            warnings.warn(
                f"calibration of {', '.join(names)}: the fit did not converge", CalibrationWarning, stacklevel=3
            )
        for k in np.flatnonzero(fit.at_bound):
            value = fitted[names[k]]
            warnings.warn(
                f"calibration: {names[k]} ended on its bound ({value:.4g} SI)", CalibrationWarning, stacklevel=3
            )
    before = (start, scale, vehicle_values(vehicle), design_values(start_design))  # as given (no K&C)
    after = (theta, scale, vehicle_values(vehicle), design_values(design))
    noise = iter(() if fit is None else fit.noise)
    results = [TestResult(p, {c: float(next(noise)) for c in p.channels} if fit else {}, before, after) for p in pieces]
    return Calibration(
        vehicle=calibrated_vehicle,
        design=calibrated_design,
        start_vehicle=vehicle,
        start_design=start_design,
        names=names,
        values=values,
        std=std,
        scale=scale,
        fit=fit,
        tests=tuple(results),
        kc_warnings=tuple(kc_lines),
        kc_fields=tuple(kc),
    )
