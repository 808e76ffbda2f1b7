"""rolldesign: design a car's roll behaviour (roll stiffness split, roll centres, camber and roll steer).

Theory: ``shared/theory/roll-handling.md`` (M. Abe, Vehicle Handling Dynamics, ch. 6), summarised in
the README. Everything is SI; unit strings ("65 kN*m/rad") are accepted at the edges.
"""

from .errors import InputError, RolldesignError, RollInstabilityError, TransientError
from .files import load
from .model import METRICS, StateSpace, evaluate, state_space
from .params import Design, Vehicle
from .transient import frequency_response, modes, step_response, transient_metrics

__version__ = "0.1.0"

__all__ = [
    "METRICS",
    "Design",
    "InputError",
    "RollInstabilityError",
    "RolldesignError",
    "StateSpace",
    "TransientError",
    "Vehicle",
    "evaluate",
    "frequency_response",
    "load",
    "modes",
    "state_space",
    "step_response",
    "transient_metrics",
]
