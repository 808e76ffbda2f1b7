"""rolldesign: design a car's roll behaviour (roll stiffness split, roll centres, camber and roll steer).

Theory: ``docs/theory.md`` (M. Abe, Vehicle Handling Dynamics, ch. 6). Everything is SI; unit
strings ("65 kN*m/rad") are accepted at the edges.
"""

import sys
from importlib import import_module
from importlib.abc import Loader, MetaPathFinder
from importlib.util import spec_from_loader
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
    "load": ".car.files",
    "explore": ".explorer",
    "save": ".car.carfile",
    **dict.fromkeys(("Check", "check"), ".optimization.requirements"),
    "PointMass": ".car.payload",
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
    from .car.carfile import save
    from .car.files import load
    from .car.payload import PointMass
    from .explorer import explore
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


#: Modules that moved into a package of their room (docs/architecture.md), old dotted path -> new one. The
#: old paths the README, the notebook and earlier scripts use still import: each is the very same module
#: object as the new one (so a monkeypatch through either name is seen by both).
MOVED = {
    "rolldesign.files": "rolldesign.car.files",
    "rolldesign.carfile": "rolldesign.car.carfile",
    "rolldesign.toml_files": "rolldesign.car.toml_files",
    "rolldesign.tyre_input": "rolldesign.car.tyre_input",
    "rolldesign.tir": "rolldesign.car.tir",
    "rolldesign.mf_coefficients": "rolldesign.car.mf_coefficients",
    "rolldesign.payload": "rolldesign.car.payload",
    "rolldesign.loadcase": "rolldesign.car.loadcase",
    "rolldesign.plausibility": "rolldesign.car.plausibility",
    "rolldesign.suspension": "rolldesign.car.suspension",
    "rolldesign.native": "rolldesign.compute.native",
    "rolldesign.simd_source": "rolldesign.compute.simd_source",
    "rolldesign.vectorize": "rolldesign.compute.vectorize",
    "rolldesign.model.fast_call": "rolldesign.compute.fast_call",
    "rolldesign.cli_arguments": "rolldesign.cli.arguments",
}


class _MovedModules(MetaPathFinder, Loader):
    """Imports an old path of `MOVED` (or a module under an old package path) as its new module."""

    @staticmethod
    def _new_name(fullname: str) -> str | None:
        for old, new in MOVED.items():
            if fullname == old or fullname.startswith(old + "."):
                return new + fullname[len(old) :]
        return None

    def find_spec(self, fullname, path=None, target=None):
        new = self._new_name(fullname)
        return None if new is None else spec_from_loader(fullname, self, is_package=False)

    def create_module(self, spec):
        return import_module(self._new_name(spec.name))

    def exec_module(self, module) -> None:
        """The new module ran when it was imported."""


if not any(isinstance(finder, _MovedModules) for finder in sys.meta_path):
    sys.meta_path.insert(0, _MovedModules())  # before the path finders, which would run a second copy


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
    "check",
    "evaluate",
    "explore",
    "frequency_response",
    "handling_diagram",
    "load",
    "load_study",
    "modes",
    "optimize",
    "optimize_many",
    "save",
    "pareto",
    "sensitivity",
    "state_space",
    "step_response",
    "sweep",
    "transient_metrics",
]
