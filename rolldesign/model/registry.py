"""The metric registry: every quantity users read, target or constrain, with its equation and units.

Each `Metric` (`metric`) names one equation of the model modules and its SI and display units. The
entries come in families, one module each: `steady_state_metrics` (theory sections 2-7),
`transient_metrics` (the 3-DOF model, section 8) and `tyre_metrics` (the load-sensitive tyre).
`rolldesign.model.compiled` compiles them into one CasADi Function per tyre model kind.

A new metric is one entry in its family's module (its equation in a model module); this module
only gathers them.
"""

from __future__ import annotations

from . import steady_state_metrics, transient_metrics, tyre_metrics
from .metric import Metric
from .transient_metrics import MODE_METRICS, RESPONSE_METRICS, TRANSIENT_METRICS

#: Every metric of the linear tyre by name, in display order.
METRICS: dict[str, Metric] = {
    metric.name: metric for metric in (*steady_state_metrics.ENTRIES, *transient_metrics.ENTRIES)
}

#: Metrics that are defined only on one side of a sign change; `evaluate` leaves them out there.
CONDITIONAL = {"characteristic_speed", "critical_speed"}

#: The closed-form steady-state metrics of the linear model (theory sections 2-7): every metric of
#: `METRICS` except the 3-DOF ones. Cheap: bulk evaluation runs at about 10^7 designs/s.
STEADY_STATE_METRICS: tuple[str, ...] = tuple(
    name for name in METRICS if name not in TRANSIENT_METRICS and name != "reduced_roll_inertia"
)

#: Metrics of the load-sensitive tyre that replace (same name) or add to `METRICS`.
TYRE_METRICS: dict[str, Metric] = {metric.name: metric for metric in tyre_metrics.ENTRIES}


def metric_info(name: str) -> Metric:
    """The `Metric` (units, description) of any metric name of any kind."""
    return TYRE_METRICS.get(name) or METRICS[name]


__all__ = [
    "CONDITIONAL",
    "METRICS",
    "MODE_METRICS",
    "RESPONSE_METRICS",
    "STEADY_STATE_METRICS",
    "TRANSIENT_METRICS",
    "TYRE_METRICS",
    "Metric",
    "metric_info",
]
