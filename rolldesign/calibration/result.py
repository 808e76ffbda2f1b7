"""`Calibration`: the calibrated car, its parameters with sigma and correlation, what the tests do not
identify, and the correlation report before and after (docs/calibration.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..car.test_files import DISPLAY_UNITS, SI_UNITS, Measurement
from ..params import Design, Vehicle, car_field_info
from ..report import format_number
from ..units import convert
from .least_squares import Fit
from .metrics import correlation_metrics
from .pieces import Piece


@dataclass(frozen=True)
class TestResult:
    """One test's channels measured and modelled before and after calibration (SI), its noise sigma-hat.

    ``before`` is the car as given (before K&C values too), ``after`` the calibrated car; both are
    evaluated on first read.
    """

    __test__ = False  # not a pytest test class

    piece: Piece
    noise: dict[str, float]
    start: tuple  # (theta, scale, vehicle vector, design vector) of the car as given
    end: tuple  # the same of the calibrated car

    @property
    def test(self) -> Measurement:
        return self.piece.test

    @property
    def channels(self) -> tuple[str, ...]:
        return self.piece.channels

    @property
    def x(self) -> np.ndarray:
        """The abscissa of each sample: a_y (steady state), time (step) or angular frequency."""
        return self.piece.x

    @cached_property
    def measured(self) -> dict[str, np.ndarray]:
        return self.piece.split(self.piece.measured)

    @cached_property
    def before(self) -> dict[str, np.ndarray]:
        return self.piece.split(self.piece(*self.start)[0])

    @cached_property
    def after(self) -> dict[str, np.ndarray]:
        return self.piece.split(self.piece(*self.end)[0])

    @cached_property
    def metrics(self) -> dict[str, dict[str, float]]:
        """``{"before": {...}, "after": {...}}``: NRMS per channel and feature errors (`metrics`)."""
        steer = self.test.channels.get("steer_angle")
        return {
            when: correlation_metrics(self.test.kind, self.x, steer, self.measured, model)
            for when, model in (("before", self.before), ("after", self.after))
        }


def _display(name: str, value: float) -> tuple[float, str]:
    info = car_field_info(name)
    return convert(value, info["unit"], info["display"] or "dimensionless"), info["display"]


@dataclass(frozen=True)
class Calibration:
    """The result of `rolldesign.calibrate`.

    Attributes
    ----------
    vehicle, design
        The calibrated car (the fitted and the K&C fields replaced).
    values, std
        Parameter name -> SI value and its 1 sigma; sigma is None where the tests do not identify the
        parameter (never a made-up number: docs/calibration.md C10).
    names
        The fields fitted to the vehicle tests (the K&C fields are `kc_fields`).
    tests
        Per test: measured, before and after (`TestResult`).
    """

    vehicle: Vehicle
    design: Design
    start_vehicle: Vehicle
    start_design: Design
    names: tuple[str, ...]
    values: dict[str, float]
    std: dict[str, float | None]
    scale: np.ndarray
    fit: Fit | None
    tests: tuple[TestResult, ...]
    kc_warnings: tuple[str, ...] = ()
    kc_fields: tuple[str, ...] = field(default=())

    @property
    def converged(self) -> bool:
        """True when the least-squares fit converged (or nothing needed fitting)."""
        return self.fit is None or self.fit.converged

    @property
    def covariance(self) -> np.ndarray:
        """Covariance of the fitted `names` in SI (C9; over the identified directions only)."""
        if self.fit is None:
            return np.zeros((0, 0))
        return self.fit.covariance * np.outer(self.scale, self.scale)

    @property
    def correlation(self) -> dict[str, dict[str, float | None]]:
        """Correlation coefficient of every pair of fitted parameters (None where one is not identified)."""
        if self.fit is None:
            return {}
        C, ok = self.fit.covariance, self.fit.identified
        sd = np.sqrt(np.diag(C))
        return {
            a: {b: (float(C[i, j] / (sd[i] * sd[j])) if ok[i] and ok[j] else None) for j, b in enumerate(self.names)}
            for i, a in enumerate(self.names)
        }

    @property
    def residuals(self) -> dict[str, dict[str, np.ndarray]]:
        """Test name -> channel -> model after calibration - measured (SI)."""
        return {name: {c: t.after[c] - t.measured[c] for c in t.channels} for name, t in self.by_name.items()}

    @cached_property
    def by_name(self) -> dict[str, TestResult]:
        """Test name -> its result (a repeated name gets " (2)", " (3)", ...)."""
        out: dict[str, TestResult] = {}
        for t in self.tests:
            name, k = t.test.name, 2
            while name in out:
                name, k = f"{t.test.name} ({k})", k + 1
            out[name] = t
        return out

    @property
    def not_identified(self) -> list[dict[str, float]]:
        """The directions the tests cannot determine (C10): parameter -> component of the unit direction
        in relative (d p / p) units, components below 1e-3 left out."""
        if self.fit is None:
            return []
        return [
            {n: float(v) for n, v in zip(self.names, column) if abs(v) > 1e-3} for column in self.fit.null_directions.T
        ]

    def std_of(self, metric: str, speed: object, lateral_acceleration: object = 0.0) -> tuple[float, float | None]:
        """(value, 1 sigma) of a metric of `rolldesign.evaluate` for the calibrated car (C11); sigma None
        where the metric depends on what the tests do not identify."""
        from ..model.guards import operating_point
        from .uncertainty import metric_std

        return metric_std(self, metric, *operating_point(speed, lateral_acceleration))

    def predicted_changes(self, result) -> list:
        """Each target's and constraint's predicted change of a study optimised on this calibrated car, with
        its 1 sigma (C13; `uncertainty.PredictedChange`: ``.change``, ``.std``, ``.significant``)."""
        from .uncertainty import study_changes

        return study_changes(self, result)

    def changes_report(self, result) -> str:
        """`predicted_changes` as a table in display units; a change within 2 sigma is marked unresolved."""
        from ..model.registry import metric_info
        from ..report import display_factor

        lines = [f"{'requirement':28} {'before':>10} {'after':>10} {'change':>10} {'1 sigma':>10}  unit"]
        for c in self.predicted_changes(result):
            info = metric_info(c.metric)
            f = display_factor(info.unit, info.display)
            sigma = "n/a" if c.std is None else format_number(c.std * f)
            note = {None: "  (sigma not identified)", True: "", False: "  (within 2 sigma: not resolved)"}
            before, after, change = (format_number(x * f) for x in (c.before, c.after, c.change))
            row = f"{c.metric:28} {before:>10} {after:>10} {change:>10} {sigma:>10}  {info.display}"
            lines.append(row + note[c.significant])
        return "\n".join(lines)

    def report(self) -> str:
        """The calibration and correlation report as text (display units)."""
        lines = ["Calibration" + ("" if self.converged else " (THE FIT DID NOT CONVERGE)")]
        lines.append(f"{'parameter':34} {'start':>12} {'calibrated':>12} {'1 sigma':>12}  unit")
        start = self.start_vehicle.to_dict() | self.start_design.to_dict()
        for name in (*self.kc_fields, *self.names):
            before, unit = _display(name, start[name])
            value, _ = _display(name, self.values[name])
            sigma = self.std[name]
            shown = "not identified" if sigma is None else format_number(_display(name, sigma)[0])
            source = " (K&C)" if name in self.kc_fields else ""
            lines.append(
                f"{name + source:34} {format_number(before):>12} {format_number(value):>12} {shown:>12}  {unit}"
            )
        for direction in self.not_identified:
            combo = " ".join(f"{v:+.3f} d{n}/{n}" for n, v in direction.items())
            lines.append(f"not identified: only the combination orthogonal to ({combo}) is determined")
        lines.extend(f"warning: {w}" for w in self.kc_warnings)
        for name, t in self.by_name.items():
            lines.append(f"\nTest {name!r} ({t.test.kind}, {t.test.source}): metric before -> after")
            for key in t.metrics["before"]:
                b, a = t.metrics["before"][key], t.metrics["after"][key]
                lines.append(f"  {key:40} {_metric_text(key, b):>12} -> {_metric_text(key, a):>12}")
            for c, s in t.noise.items():
                factor = convert(1.0, SI_UNITS.get(c, "rad"), DISPLAY_UNITS.get(c, "rad"))
                lines.append(f"  noise sigma of {c:28} {format_number(s * factor):>12} {DISPLAY_UNITS.get(c, '')}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """JSON-ready: values, sigma, correlation, what is not identified, residual metrics before/after."""
        clean = _json
        return {
            "converged": self.converged,
            "parameters": list(self.names),
            "kc_parameters": list(self.kc_fields),
            "values": clean(self.values),
            "std": clean(self.std),
            "correlation": clean(self.correlation),
            "not_identified": self.not_identified,
            "singular_values": [] if self.fit is None else clean(self.fit.singular_values.tolist()),
            "kc_warnings": list(self.kc_warnings),
            "tests": {
                name: {
                    "kind": t.test.kind,
                    "source": t.test.source,
                    "sha256": t.test.sha256,
                    "noise": clean(t.noise),
                    "metrics": clean(t.metrics),
                }
                for name, t in self.by_name.items()
            },
        }

    def figures(self) -> dict:
        """Test name -> its measured-vs-model overlay figure (before and after; matplotlib)."""
        from ..plots.calibration import overlay_figure

        return {name: overlay_figure(name, t) for name, t in self.by_name.items()}


def _metric_text(key: str, value: float) -> str:
    if not math.isfinite(value):
        return "undefined"
    if key.endswith("_nrms") or key.endswith("overshoot_error"):
        return f"{100 * value:.2f} %"
    if "time" in key:
        return f"{value * 1000:.1f} ms"
    if key.endswith("gradient_error"):
        return f"{math.degrees(value) * 9.80665:.3f} deg/g"
    if key == "peak_yaw_rate_error":
        return f"{math.degrees(value):.3f} deg/s"
    return format_number(value)


def _json(value):
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
