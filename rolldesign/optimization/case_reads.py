"""A study's requirements read case by case: every target and constraint once per load case it
applies to (`expanded`), so that the NLP, the re-evaluation and the reports have one row per
(requirement, case)."""

from __future__ import annotations

import copy

from .study import Constraint, Study, Target


def _with_case(item: Target | Constraint | Study, **fields) -> Target | Constraint | Study:
    """A copy of a validated frozen object with some fields set, not validated again (its checks, and
    the warnings they may give, ran when it was built)."""
    twin = copy.copy(item)
    for name, value in fields.items():
        object.__setattr__(twin, name, value)
    return twin


def _per_case(study: Study, item: Target | Constraint) -> list[Target | Constraint]:
    if not study.cases:  # the study's car is the only case: rows name no case
        return [item]
    return [item if item.cases == (name,) else _with_case(item, cases=(name,)) for name in study.case_names(item)]


def expanded(study: Study) -> Study:
    """``study`` with each target and constraint repeated for each case it applies to, in the order
    requirement by requirement, case by case (each copy names its one case). Idempotent."""
    if not study.cases:
        return study
    targets = tuple(t for item in study.targets for t in _per_case(study, item))
    constraints = tuple(c for item in study.constraints for c in _per_case(study, item))
    if targets == study.targets and constraints == study.constraints:
        return study
    return _with_case(study, targets=targets, constraints=constraints)


def case_index(study: Study, item: Target | Constraint) -> int:
    """The index in ``study.load_cases`` of the one case of an expanded requirement."""
    if not item.cases:
        return 0
    names = [case.name for case in study.load_cases]
    return names.index(item.cases[0])


def case_of(item: Target | Constraint) -> str | None:
    """The case name of an expanded requirement (None in a study without ``[[case]]`` tables)."""
    return item.cases[0] if item.cases else None


def objective_cases(study: Study) -> tuple[int, ...]:
    """Indices of the cases whose objective metric is summed."""
    names = [case.name for case in study.load_cases]
    return tuple(names.index(name) for name in study.case_names(study.objective))
