"""Design optimisation, in the order a study goes through it (docs/architecture.md):

- `study`: the study (variables, targets, constraints, objective; `hardware_variables`: suspension
  hardware as variables); `study_file`: `load_study` reads a TOML file;
- `problem`: the NLP, built symbolically once per structure from the compiled model;
  `encoding`: the study's numbers as its parameter vector and bounds, and a solution decoded;
- `solve`: `optimize` / `optimize_many` (`starts`: multi-start points, `solvers`: one IPOPT/SQP call,
  `parallel`: process pools);
- check: `reevaluation` (every metric read again by `evaluate`), `feasibility`, `elastic` (the
  least-violation problem where the constraints conflict);
- `outcome`: the `Result` (`result`) assembled, with `postoptimal` sensitivities and the words of
  `messages`; `pareto_front`: a front of two objectives by continuation.
"""

from .result import ConstraintResult, Result, TargetResult
from .solve import optimize, optimize_many
from .study import Constraint, Objective, Study, Target
from .study_file import load_study
from .variables import Variable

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
