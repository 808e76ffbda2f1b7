"""The symbolic roll-handling model: equations (geometry, handling, cornering, three_dof) and metrics."""

from .metrics import METRICS, CompiledModel, Metric, compiled_model, evaluate, expressions, model_for
from .three_dof import StateSpace, state_space

__all__ = [
    "METRICS",
    "CompiledModel",
    "Metric",
    "StateSpace",
    "compiled_model",
    "evaluate",
    "expressions",
    "model_for",
    "state_space",
]
