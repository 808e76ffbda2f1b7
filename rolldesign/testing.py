"""pytest helpers for a vehicle programme's own requirement tests (README "Requirement checks").

from rolldesign.testing import assert_requirements

def test_the_sedan_meets_its_targets():
    assert_requirements("studies/sedan_requirements.toml")
"""

from __future__ import annotations

from pathlib import Path

from .optimization.requirements import Check, check
from .optimization.study import Study


def assert_requirements(study: Study | str | Path, design=None) -> Check:
    """Check a study's requirements (`rolldesign.check`) and fail with the readable table if any fails.

    Parameters
    ----------
    study, design
        As for `rolldesign.check`: a `Study` or study file, and None (the baseline), a `Design`, a
        `Result` or a car file.

    Returns
    -------
    Check
        When every requirement holds in every case.

    Raises
    ------
    AssertionError
        Naming each failing requirement and case, with the whole pass/fail table.
    """
    result = check(study, design)
    if not result.passed:
        failing = "; ".join(f"{row.metric}{f' ({row.case})' if row.case else ''}" for row in result.failures)
        raise AssertionError(f"requirements fail: {failing}\n{result.table()}")
    return result
