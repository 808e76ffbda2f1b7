"""The symbolic roll-handling model, in layers (docs/architecture.md).

- symbols and equations: `symbols`, `geometry`, `handling`, `cornering`, `three_dof`, `modes`,
  `step`, `frequency`, `tyre`, `nonlinear` (each imports only symbols and lower equations) and
  `guards` (operating point, roll stability);
- the metric registry: `metric` (the record), `steady_state_metrics`, `transient_metrics`,
  `tyre_metrics` (one family each), gathered in `registry`;
- the compiled evaluation: `compiled` (one CasADi Function per tyre kind, the tyre-kind helpers),
  `flags` (`FLAGS`), `evaluation` (`evaluate`, bulk replay).
"""

from .compiled import CompiledModel, compiled_model, expressions, model_for, tyre_kind, tyre_values
from .evaluation import evaluate
from .flags import FLAGS
from .registry import METRICS, TYRE_METRICS, Metric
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
