"""Exceptions that rolldesign raises for bad input and for physically meaningless designs.

Every message is one line that names the field, the value and what was expected, so the
CLI can print it as it is (exit status 2) and a script can show it to a user unchanged.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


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


class RolldesignWarning(UserWarning):
    """Base class of every warning rolldesign issues: the input is accepted, but probably not what was meant.

    The CLI prints each as one line on stderr (``--quiet`` silences them); a script can silence or
    escalate them with the `warnings` module (``warnings.simplefilter("error", RolldesignWarning)``).
    """


class InputWarning(RolldesignWarning):
    """An input that rolldesign corrected (e.g. a cornering stiffness that disagrees with its tyre file)."""


class PlausibilityWarning(RolldesignWarning):
    """A value outside the usual range of a road car, most often a unit slip (`rolldesign.car.plausibility`)."""


class StudyWarning(RolldesignWarning):
    """A study that is valid but probably not what was meant (a speed that is ignored, a baseline outside
    its bounds)."""


def suggest(name: object, valid: Iterable[str]) -> str:
    """' (did you mean 'x'?)' for the valid name nearest to ``name``, or a list of the valid names.

    Parameters
    ----------
    name
        What the user wrote (any value; compared as its string form).
    valid
        The names that would have been accepted.
    """
    valid = sorted(valid)
    close = difflib.get_close_matches(str(name), valid, n=1, cutoff=0.6)
    if close:
        return f" (did you mean {close[0]!r}?)"
    return f" (valid: {', '.join(valid)})"


def one_line(text: object) -> str:
    """``text`` with every run of whitespace (newlines included) collapsed to one space."""
    return " ".join(str(text).split())


def show_warnings_on_one_line(prefix: str, quiet: bool = False) -> None:
    """Inside `warnings.catch_warnings`: print each `RolldesignWarning` as ``"<prefix>: warning: <text>"`` on
    one line of stderr (none if ``quiet``); other warnings as Python shows them."""
    import sys
    import warnings

    warnings.simplefilter("ignore" if quiet else "default", RolldesignWarning)
    default = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, RolldesignWarning):
            print(f"{prefix}: warning: {one_line(message)}", file=sys.stderr)
        else:
            default(message, category, filename, lineno, file, line)

    warnings.showwarning = show
