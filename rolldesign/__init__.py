"""rolldesign: design a car's roll behaviour (roll stiffness split, roll centres, camber and roll steer).

Theory: ``docs/theory.md`` (M. Abe, Vehicle Handling Dynamics, ch. 6). Everything is SI; unit
strings ("65 kN*m/rad") are accepted at the edges.
"""

from importlib import import_module
from typing import TYPE_CHECKING

from .errors import (
    ConvergenceError,
    InputError,
    LimitExceededError,
    PlausibilityWarning,
    RolldesignError,
    RolldesignWarning,
    RollInstabilityError,
    StudyWarning,
    TransientError,
)

#: Public name -> the module that defines it. No submodule of rolldesign is named like a public name
#: (``rolldesign.optimization`` holds `optimize`, ``rolldesign.analysis`` the analyses), so importing a
#: submodule never rebinds one of these (tests/test_architecture.py). They are imported on first use (PEP 562), so that
#: ``import rolldesign`` and the ``rolldesign`` command start without CasADi, and a Ctrl-C while it
#: loads is handled by the command line like any other.
_LAZY = {
    **dict.fromkeys(("HandlingDiagram", "handling_diagram"), ".analysis.diagram"),
    "load": ".files",
    "read_test": ".test_files",
    **dict.fromkeys(("Calibration", "calibrate"), ".calibration"),
    "save": ".carfile",
    **dict.fromkeys(("Check", "check"), ".optimization.requirements"),
    "PointMass": ".payload",
    **dict.fromkeys(("FLAGS", "METRICS", "TYRE_METRICS", "StateSpace", "evaluate", "state_space"), ".model"),
    **dict.fromkeys(
        ("Constraint", "Objective", "Result", "Study", "Target", "Variable", "load_study", "optimize", "optimize_many"),
        ".optimization",
    ),
    **dict.fromkeys(("ParetoFront", "pareto"), ".optimization.pareto_front"),
    **dict.fromkeys(("Sensitivity", "sensitivity"), ".analysis.local_sensitivity"),
    **dict.fromkeys(("Sweep", "sweep"), ".analysis.parameter_sweep"),
    **dict.fromkeys(("Design", "Tyre", "TyreModel", "Vehicle"), ".params"),
    **dict.fromkeys(("frequency_response", "modes", "step_response", "transient_metrics"), ".analysis.transient"),
}

if TYPE_CHECKING:
    from .analysis.diagram import HandlingDiagram, handling_diagram
    from .analysis.local_sensitivity import Sensitivity, sensitivity
    from .analysis.parameter_sweep import Sweep, sweep
    from .analysis.transient import frequency_response, modes, step_response, transient_metrics
    from .calibration import Calibration, calibrate
    from .carfile import save
    from .files import load
    from .model import FLAGS, METRICS, TYRE_METRICS, StateSpace, evaluate, state_space
    from .optimization import (
        Constraint,
        Objective,
        Result,
        Study,
        Target,
        Variable,
        load_study,
        optimize,
        optimize_many,
    )
    from .optimization.pareto_front import ParetoFront, pareto
    from .optimization.requirements import Check, check
    from .params import Design, Tyre, TyreModel, Vehicle
    from .payload import PointMass
    from .test_files import read_test


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rolldesign' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})


__version__ = "0.1.0"

__all__ = [
    "FLAGS",
    "METRICS",
    "Calibration",
    "TYRE_METRICS",
    "Check",
    "Constraint",
    "ConvergenceError",
    "Design",
    "HandlingDiagram",
    "InputError",
    "LimitExceededError",
    "Objective",
    "PointMass",
    "ParetoFront",
    "PlausibilityWarning",
    "Result",
    "Sensitivity",
    "RollInstabilityError",
    "RolldesignError",
    "RolldesignWarning",
    "StateSpace",
    "Study",
    "StudyWarning",
    "Sweep",
    "Target",
    "TransientError",
    "Tyre",
    "TyreModel",
    "Variable",
    "Vehicle",
    "calibrate",
    "check",
    "evaluate",
    "frequency_response",
    "handling_diagram",
    "load",
    "load_study",
    "modes",
    "optimize",
    "optimize_many",
    "save",
    "pareto",
    "read_test",
    "sensitivity",
    "state_space",
    "step_response",
    "sweep",
    "transient_metrics",
]
