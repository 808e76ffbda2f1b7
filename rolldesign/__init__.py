"""rolldesign: design a car's roll behaviour (roll stiffness split, roll centres, camber and roll steer).

Theory: ``docs/theory.md`` (M. Abe, Vehicle Handling Dynamics, ch. 6). Everything is SI; unit
strings ("65 kN*m/rad") are accepted at the edges.
"""

from .diagram import HandlingDiagram, handling_diagram
from .errors import (
    ConvergenceError,
    InputError,
    LimitExceededError,
    RolldesignError,
    RollInstabilityError,
    TransientError,
)
from .files import load
from .model import FLAGS, METRICS, TYRE_METRICS, StateSpace, evaluate, state_space
from .optimize import Constraint, Objective, Result, Study, Target, Variable, load_study, optimize, optimize_many
from .params import Design, Tyre, TyreModel, Vehicle
from .transient import frequency_response, modes, step_response, transient_metrics

__version__ = "0.1.0"

__all__ = [
    "FLAGS",
    "METRICS",
    "TYRE_METRICS",
    "Constraint",
    "ConvergenceError",
    "Design",
    "HandlingDiagram",
    "InputError",
    "LimitExceededError",
    "Objective",
    "Result",
    "RollInstabilityError",
    "RolldesignError",
    "StateSpace",
    "Study",
    "Target",
    "TransientError",
    "Tyre",
    "TyreModel",
    "Variable",
    "Vehicle",
    "evaluate",
    "frequency_response",
    "handling_diagram",
    "load",
    "load_study",
    "modes",
    "optimize",
    "optimize_many",
    "state_space",
    "step_response",
    "transient_metrics",
]
