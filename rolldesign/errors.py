"""Exceptions that rolldesign raises for bad input and for physically meaningless designs.

Every message is one line that names the field, the value and what was expected, so the
CLI can print it as it is (exit status 2) and a script can show it to a user unchanged.
"""

from __future__ import annotations


class RolldesignError(Exception):
    """Base class of every error rolldesign raises on purpose."""


class InputError(RolldesignError, ValueError):
    """A value, key or file that cannot describe a car, a design or a study."""


class RollInstabilityError(RolldesignError, ValueError):
    """The body is statically unstable in roll: K_phi - m_S g h_s <= 0 (theory section 2)."""


class TransientError(RolldesignError, ValueError):
    """A transient-response quantity that does not exist or could not be computed reliably.

    Raised for a car without a stable steady state (largest real eigenvalue >= 0), a roll-yaw mass
    matrix that is not positive definite, or a modal factorisation that did not converge.
    """


class LimitExceededError(RolldesignError, ValueError):
    """The lateral acceleration is beyond the car's steady-state limit: no steady state exists."""


class ConvergenceError(RolldesignError, RuntimeError):
    """A numerical solve of the nonlinear steady state did not converge (reported, never a silent NaN)."""
