"""rolldesign: design a car's roll behaviour (roll stiffness split, roll centres, camber and roll steer).

Theory: ``docs/theory.md`` (M. Abe, Vehicle Handling Dynamics, ch. 6). Everything is SI; unit
strings ("65 kN*m/rad") are accepted at the edges.
"""

from .errors import InputError, RolldesignError, RollInstabilityError, TransientError
from .files import load
from .model import METRICS, StateSpace, evaluate, state_space
from .optimize import Constraint, Objective, Result, Study, Target, Variable, load_study, optimize
from .params import Design, Vehicle
from .transient import frequency_response, modes, step_response, transient_metrics

__version__ = "0.1.0"

__all__ = [
    "METRICS",
    "Constraint",
    "Design",
    "InputError",
    "Objective",
    "Result",
    "RollInstabilityError",
    "RolldesignError",
    "StateSpace",
    "Study",
    "Target",
    "Variable",
    "TransientError",
    "Vehicle",
    "evaluate",
    "frequency_response",
    "load",
    "load_study",
    "optimize",
    "modes",
    "state_space",
    "step_response",
    "transient_metrics",
]
