"""The saloon's requirement tests, as a vehicle programme keeps them next to its requirement sheet:
``pytest studies/test_sedan_requirements.py`` (the rolldesign test suite runs them too).

Each test fails with the pass/fail table of every requirement in every load case."""

from __future__ import annotations

from pathlib import Path

import pytest

from rolldesign.testing import assert_requirements

HERE = Path(__file__).resolve().parent
SHEET = HERE / "sedan_requirements.toml"


def test_the_signed_off_design_meets_every_requirement_driver_only_and_laden():
    check = assert_requirements(SHEET, HERE / "sedan_signed_off.toml")
    assert {row.case for row in check.rows} == {"driver", "laden"}


def test_the_original_design_rolls_too_much_laden():
    with pytest.raises(AssertionError, match=r"requirements fail: roll_gradient \(laden\)"):
        assert_requirements(SHEET)  # the baseline design of sedan.toml
