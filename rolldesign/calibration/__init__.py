"""Calibration of the model from measured tests (docs/calibration.md, issue 28): `calibrate` fits the car
to steady-state, step-steer and frequency-response tests (weighted least squares on the exact model,
CasADi's exact Jacobian) and reads K&C roll tests by regression; `Calibration` holds the result."""

from .fit import calibrate
from .result import Calibration, TestResult

__all__ = ["Calibration", "TestResult", "calibrate"]
