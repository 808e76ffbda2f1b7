"""Design optimisation: studies (variables, targets, constraints), the IPOPT problem, results."""

from .result import ConstraintResult, Result, TargetResult
from .solve import optimize, optimize_many
from .study import Constraint, Objective, Study, Target, Variable, load_study

__all__ = [
    "Constraint",
    "ConstraintResult",
    "Objective",
    "Result",
    "Study",
    "Target",
    "TargetResult",
    "Variable",
    "load_study",
    "optimize",
    "optimize_many",
]
