"""Fuzzing the readers: whatever the file holds, the API raises only `RolldesignError` (or succeeds) and
the command exits 0 or 2 with exactly one line on stderr, never a traceback."""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
from pathlib import Path

import pytest
from conftest import SEDAN
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rolldesign as rd
from rolldesign.cli import main
from rolldesign.optimization import load_study
from rolldesign.optimization.study import KNOWN_METRICS
from rolldesign.optimization.variables import variable_names

#: ROLLDESIGN_FUZZ_EXAMPLES=5000 for a long hunt; the default keeps the suite fast.
SETTINGS = settings(
    max_examples=int(os.environ.get("ROLLDESIGN_FUZZ_EXAMPLES", "150")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)

FIELDS = [*rd.Vehicle.field_names(), *rd.Design.field_names(), *rd.Tyre.field_names()]
STUDY_KEYS = ["metric", "value", "weight", "speed", "lateral_acceleration", "min", "max", "change_weight", "minimize"]
TABLES = ["vehicle", "design", "tyre", "variables", "target", "constraint", "objective", "car"]
UNITS = ["kg", "m", "mm", "N/rad", "kN*m/rad", "deg/g", "km/h", "g", "Hz", "rad", "", "furlong", "kg*m**2", "s"]


def toml_value(value) -> str:
    """A value in TOML syntax (strings through JSON, whose escapes TOML basic strings share)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(v)}" for k, v in value.items()) + "}"


def toml_document(tables: dict) -> str:
    """A TOML document: top-level scalars, then [table]s, then [[array]]s of tables."""
    lines = [f"{json.dumps(k)} = {toml_value(v)}" for k, v in tables.items() if not isinstance(v, (dict, list))]
    for name, value in tables.items():
        if isinstance(value, dict):
            lines += [f"[{json.dumps(name)}]", *(f"{json.dumps(k)} = {toml_value(v)}" for k, v in value.items())]
        elif isinstance(value, list) and all(isinstance(v, dict) for v in value) and value:
            for item in value:
                lines += [f"[[{json.dumps(name)}]]", *(f"{json.dumps(k)} = {toml_value(v)}" for k, v in item.items())]
        elif isinstance(value, list):
            lines.insert(0, f"{json.dumps(name)} = {toml_value(value)}")
    return "\n".join(lines) + "\n"


numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**30), 10**30),
    st.sampled_from([0, -1, 1e-300, 1e300, 0.5, 1500, 55e3]),
)
unit_strings = st.builds(lambda x, u: f"{x} {u}".strip(), numbers, st.sampled_from(UNITS))
scalars = st.one_of(numbers, st.booleans(), unit_strings, st.text(max_size=12), st.sampled_from(sorted(KNOWN_METRICS)))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=3), max_leaves=4)
keys = st.one_of(st.sampled_from(FIELDS + STUDY_KEYS + list(variable_names())), st.text(min_size=1, max_size=10))
tables = st.dictionaries(keys, values, max_size=6)
documents = st.dictionaries(
    st.one_of(st.sampled_from(TABLES), st.text(min_size=1, max_size=8)),
    st.one_of(tables, st.lists(tables, min_size=1, max_size=2), scalars),
    max_size=5,
)


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    """One folder for the whole module (hypothesis examples reuse it; pytest removes it)."""
    return tmp_path_factory.mktemp("fuzz")


def _write(folder: Path, name: str, content: bytes) -> Path:
    path = folder / name
    path.write_bytes(content)
    return path


def _api_raises_only_rolldesign_errors(path: Path) -> None:
    for read in (rd.load, load_study):
        try:
            read(path)
        except rd.RolldesignError as exc:
            assert "\n" not in str(exc), str(exc)


def _cli_exits_0_or_2_with_one_line(path: Path) -> None:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["evaluate", str(path), "--speed", "20"])
    assert code in (0, 2), err.getvalue()
    # implausible but admissible values (a 9 m wheelbase) give warning lines, one line each, before any error
    lines = [line for line in err.getvalue().splitlines() if not line.startswith("rolldesign evaluate: warning: ")]
    if code == 2:
        assert len(lines) == 1 and lines[0].startswith("rolldesign evaluate: error: "), err.getvalue()
        assert out.getvalue() == ""
    else:
        assert lines == [], err.getvalue()


@SETTINGS
@given(st.binary(max_size=200))
def test_random_bytes(folder, content):
    path = _write(folder, "bytes.toml", content)
    _api_raises_only_rolldesign_errors(path)
    _cli_exits_0_or_2_with_one_line(path)


@SETTINGS
@given(documents)
def test_random_toml_documents(folder, document):
    path = _write(folder, "document.toml", toml_document(document).encode("utf-8", "surrogatepass"))
    _api_raises_only_rolldesign_errors(path)
    _cli_exits_0_or_2_with_one_line(path)


CAR_LINES = SEDAN.read_text().splitlines()
CAR_KEYS = [line.split(" = ")[0] for line in CAR_LINES if " = " in line and not line.startswith("#")]


@SETTINGS
@given(st.lists(st.tuples(st.sampled_from(CAR_KEYS), values), min_size=1, max_size=3))
def test_the_sedan_with_random_values(folder, changes):
    """Deeper than random documents: a valid car with up to three values replaced reaches `evaluate`."""
    lines = list(CAR_LINES)
    for key, value in changes:
        lines = [f"{key} = {toml_value(value)}" if line.startswith(f"{key} = ") else line for line in lines]
    path = _write(folder, "sedan.toml", ("\n".join(lines) + "\n").encode("utf-8", "surrogatepass"))
    _api_raises_only_rolldesign_errors(path)
    _cli_exits_0_or_2_with_one_line(path)


def test_the_toml_writer_round_trips():
    import tomllib

    document = {"car": "x.toml", "vehicle": {"mass": 1.5, "a b": [1, "2 m"]}, "target": [{"metric": "m", "w": True}]}
    assert tomllib.loads(toml_document(document)) == document
    assert math.isnan(tomllib.loads(toml_document({"t": {"x": math.nan}}))["t"]["x"])
