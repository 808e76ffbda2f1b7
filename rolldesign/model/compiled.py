"""The compiled model: all metrics of one tyre model kind as one CasADi `Function`.

Two tyre models ("kinds") exist. ``"linear"``: the per-tyre K, K_c of the `Vehicle` (`METRICS`).
``"load_sensitive"``: a car with a ``[tyre]`` table (docs/tyres.md); its metrics are those of the linear
kind, with the per-a_y ones (slip and steer angles, the understeer gradient) from the nonlinear steady
state of `nonlinear`, plus the tyre-only metrics of `TYRE_METRICS` (limit, limit balance, ...).

The tyre-kind helpers live here together (`KINDS`, `tyre_kind`, `tyre_values`, `_tyre_inputs`,
`registry`, `model_for`, `compiled_model`): a new tyre kind is its model module (`tyre`,
`nonlinear`), its symbols, and one branch of each of these. `evaluate` (`evaluation`) calls the
Function with numbers, the optimiser calls it symbolically, so the numbers and the gradients come
from the same graph.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, partial

import casadi as ca

from ..car.mf_coefficients import MagicFormulaTyres
from ..compute.store import stored_function
from ..errors import InputError
from ..interrupts import deferred_interrupt
from ..params import Vehicle
from . import metric as metric_module
from . import nonlinear
from .metric import built_expression_of, expression_of, steady_state
from .registry import METRICS, TYRE_METRICS, Metric
from .symbols import MAGIC_FORMULA_KINDS, magic_formula_kind, symbols, tyre_inputs

#: The tyre model kinds and their metric registries, in display order. The Magic Formula kinds
#: (``.tir`` files, docs/tyres.md) are named for the front and rear files' equation families.
KINDS = ("linear", "load_sensitive", *MAGIC_FORMULA_KINDS)


def registry(kind: str = "linear") -> dict[str, Metric]:
    """Name -> `Metric` of one tyre model kind (the load-sensitive kind: linear names first, then new ones)."""
    if kind == "linear":
        return dict(METRICS)
    if kind in KINDS:  # a nonlinear tyre: the same metrics whatever the curve
        return {name: TYRE_METRICS.get(name, metric) for name, metric in METRICS.items()} | TYRE_METRICS
    raise InputError(f"tyre model kind {kind!r}: expected one of {', '.join(KINDS)}")


def _tyre_inputs(kind: str) -> tuple[object, ca.SX]:
    """Tyre namespace and tyre vector symbol of a kind (an empty 0x1 vector for the linear kind)."""
    return tyre_inputs(kind)


@cache
def expressions(kind: str = "linear") -> dict[str, ca.SX]:
    """SX expression of every metric of a tyre model kind in the model symbols (once per process). For a
    `STORED_KINDS` kind they are the compiled model's graph called on the model symbols, so that a
    process that built the graph and one that loaded it (`stored_function`) compute alike."""
    if kind in STORED_KINDS:
        model = compiled_model(kind)
        values = model.function.call(model_inputs(kind))[0]
        return {name: values[i] for i, name in enumerate(model.names)}
    return {name: expression_of(metric, kind) for name, metric in registry(kind).items()}


#: The names of the inputs of the model's Functions (`model_inputs`).
MODEL_INPUT_NAMES = ["vehicle", "design", "speed", "lateral_acceleration", "tyre"]


def model_inputs(kind: str) -> list[ca.SX]:
    """The inputs of the model's Functions of a kind, as model symbols: vehicle, design, V, a_y, tyre."""
    s = symbols()
    _, tyre = _tyre_inputs(kind)
    return [s.vehicle_vector, s.design_vector, s.speed, s.lateral_acceleration, tyre]


#: Tyre kinds whose compiled model is stored in the user cache folder between processes
#: (`stored_function`): the linear one, whose graph takes ~1.4 s of Python operator calls to build and
#: 0.1 s to load. (The tyre kinds' metrics share their steady-state graph with the residuals `evaluate`
#: checks, which would be built anyway.)
STORED_KINDS = frozenset({"linear"})
metric_module.EXPRESSION_SOURCES.update({kind: partial(expressions, kind) for kind in STORED_KINDS})


@cache
def _steady_state(kind: str) -> nonlinear.SteadyState | None:
    """The symbolic load-sensitive steady state (None for linear tyres): one graph, shared by every
    metric that reads it and by the convergence residuals `evaluate` checks."""
    tyre, _ = _tyre_inputs(kind)
    return None if tyre is None else steady_state(kind)


@dataclass(frozen=True)
class CompiledModel:
    """All metrics of one tyre model as one casadi.Function.

    ``function(vehicle, design, speed, lateral_acceleration, tyre) -> metrics`` where ``metrics`` is
    the vector of `names` (SI). The optimiser calls it with symbolic arguments, `evaluate` with numbers.
    """

    kind: str
    names: tuple[str, ...]
    function: ca.Function

    def index(self, name: str) -> int:
        return self.names.index(name)

    def subset(self, names: tuple[str, ...]) -> ca.Function:
        """The same Function restricted to ``names`` (its SX graph pruned to what they need).

        Symbolic callers (the optimiser) and bulk evaluation (sweeps) use it so that a cheap metric
        does not drag in the graph of an expensive one (e.g. the transient metrics).
        """
        return _subset(self.kind, tuple(names))


#: Function options of the compiled metrics: common-subexpression elimination. Each metric's equation
#: rebuilds the quantities it reads (K_phi, h_s, A', ...), so the raw graph repeats them; merged, the
#: steady-state metrics need 7x fewer instructions (faster `evaluate`, sweeps and IPOPT callbacks).
CSE = {"cse": True}


@cache
def _subset(kind: str, names: tuple[str, ...]) -> ca.Function:
    with deferred_interrupt():
        return _build_subset(kind, names)


def _build_subset(kind: str, names: tuple[str, ...]) -> ca.Function:
    model = compiled_model(kind)
    f = model.function
    args = [ca.SX.sym(f.name_in(i), f.size1_in(i)) for i in range(f.n_in())]
    out = f(*args)
    return ca.Function(
        f"{f.name()}_subset",
        args,
        [ca.vertcat(*(out[model.index(n)] for n in names))],
        [f.name_in(i) for i in range(f.n_in())],
        ["metrics"],
        CSE,
    )


def tyre_kind(vehicle: Vehicle) -> str:
    """Which tyre model describes this car.

    ``"linear"``: the per-tyre K, K_c of the `Vehicle`; ``"load_sensitive"``: the car has a
    ``[tyre]`` table (``vehicle.tyre``, docs/tyres.md); ``"magic_formula_61"`` & co: ``.tir`` tyres
    (`MagicFormulaTyres`, named for the front and rear files' MF versions).
    """
    if vehicle.tyre is None:
        return "linear"
    if isinstance(vehicle.tyre, MagicFormulaTyres):
        return magic_formula_kind(*vehicle.tyre.families)
    return "load_sensitive"


def tyre_values(vehicle: Vehicle) -> list[float]:
    """Numeric tyre parameters for the ``tyre`` input of `CompiledModel.function` (none for linear).

    Load-sensitive: the front `Tyre` fields then the rear ones, in `Tyre.field_names` order.
    """
    return [] if vehicle.tyre is None else vehicle.tyre.values()


@cache
def compiled_model(kind: str = "linear") -> CompiledModel:
    """The `CompiledModel` of a tyre model kind (built once per process)."""
    with deferred_interrupt():  # building runs in CasADi's C++, which may drop a Ctrl-C
        return _compile(kind)


def _compile(kind: str) -> CompiledModel:
    names = tuple(registry(kind))
    if kind in STORED_KINDS:
        return CompiledModel(kind, names, stored_function(kind, partial(_built_function, kind)))
    return CompiledModel(kind, names, _function(kind, list(expressions(kind).values())))


def _built_function(kind: str) -> ca.Function:
    """`_function` of every metric of a kind built from its equation (what `stored_function` stores)."""
    return _function(kind, [built_expression_of(metric, kind) for metric in registry(kind).values()])


def _function(kind: str, values: list[ca.SX]) -> ca.Function:
    """The Function of the metrics ``values`` (in registry order) of a kind, common subexpressions merged."""
    return ca.Function(
        "rolldesign_metrics",
        model_inputs(kind),
        [ca.vertcat(*values)],
        MODEL_INPUT_NAMES,
        ["metrics"],
        CSE,
    )


def model_for(vehicle: Vehicle) -> CompiledModel:
    """The compiled model that describes ``vehicle`` (by its tyre model)."""
    return compiled_model(tyre_kind(vehicle))
