"""The symbolic roll-handling model: equations (geometry, handling, cornering, three_dof) and metrics."""

from .metrics import METRICS, Metric, evaluate, expressions, metrics_function
from .three_dof import StateSpace, state_space

__all__ = ["METRICS", "Metric", "StateSpace", "evaluate", "expressions", "metrics_function", "state_space"]
