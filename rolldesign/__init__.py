"""rolldesign: design a car's roll behaviour (roll stiffness split, roll centres, camber and roll steer).

Theory: ``shared/theory/roll-handling.md`` (M. Abe, Vehicle Handling Dynamics, ch. 6), summarised in
the README. Everything is SI; unit strings ("65 kN*m/rad") are accepted at the edges.
"""

from .diagram import HandlingDiagram, handling_diagram
from .errors import ConvergenceError, InputError, LimitExceededError, RolldesignError, RollInstabilityError
from .files import load
from .model import METRICS, TYRE_METRICS, StateSpace, evaluate, state_space
from .params import Design, Tyre, TyreModel, Vehicle

__version__ = "0.1.0"

__all__ = [
    "METRICS",
    "TYRE_METRICS",
    "ConvergenceError",
    "Design",
    "HandlingDiagram",
    "InputError",
    "LimitExceededError",
    "RollInstabilityError",
    "RolldesignError",
    "StateSpace",
    "Tyre",
    "TyreModel",
    "Vehicle",
    "evaluate",
    "handling_diagram",
    "load",
    "state_space",
]
