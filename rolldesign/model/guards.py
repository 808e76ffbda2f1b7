"""Guards of the model's inputs and validity: the operating point (speed, lateral acceleration) read
from numbers or unit strings, and the static roll stability every model needs (theory section 2)."""

from __future__ import annotations

from typing import Any

from ..errors import RollInstabilityError
from ..params import checked

_POSITIVE_SPEED = (lambda x: x > 0, "expected a forward speed > 0")


def operating_point(speed: object, lateral_acceleration: object = 0.0) -> tuple[Any, Any]:
    """Speed [m/s] (> 0) and lateral acceleration [m/s^2] from numbers, unit strings or numpy arrays."""
    return (
        checked(speed, "m/s", _POSITIVE_SPEED, "speed", show_unit=True),
        checked(lateral_acceleration, "m/s**2", (lambda x: True, ""), "lateral_acceleration"),
    )


def check_roll_stability(effective_roll_stiffness: float) -> None:
    """Raise `RollInstabilityError` when K_phi - m_S g h_s <= 0 (section 2)."""
    if not effective_roll_stiffness > 0:
        raise RollInstabilityError(
            f"design is statically unstable in roll: K_phi - m_S g h_s = {effective_roll_stiffness:.6g} N*m/rad, "
            "expected > 0 (raise roll stiffness or roll centres)"
        )
