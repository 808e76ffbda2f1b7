"""The symbolic roll-handling model: equations (geometry, handling, cornering, three_dof) and metrics."""

from .metrics import (
    FLAGS,
    METRICS,
    TYRE_METRICS,
    CompiledModel,
    Metric,
    compiled_model,
    evaluate,
    expressions,
    model_for,
    tyre_kind,
    tyre_values,
)
from .three_dof import StateSpace, state_space

__all__ = [
    "FLAGS",
    "METRICS",
    "TYRE_METRICS",
    "CompiledModel",
    "Metric",
    "StateSpace",
    "compiled_model",
    "evaluate",
    "expressions",
    "model_for",
    "state_space",
    "tyre_kind",
    "tyre_values",
]
