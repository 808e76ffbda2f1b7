"""Reading Magic Formula property files (.tir): well-formed, commented, malformed and truncated files."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rolldesign.car.tir import LATERAL_52, LATERAL_61, MagicFormulaCoefficients, parameter_names, read_tir
from rolldesign.errors import InputError

EXAMPLE = Path(__file__).resolve().parents[1] / "rolldesign" / "examples" / "passenger_205_55R16.tir"

MF52 = """\
[MDI_HEADER]
FILE_TYPE = 'tir'
[UNITS]
LENGTH = 'meter'
FORCE = 'newton'
ANGLE = 'radians'
[MODEL]
PROPERTY_FILE_FORMAT = 'PAC2002'
FITTYP = 6
[VERTICAL]
FNOMIN = 4500
[SCALING_COEFFICIENTS]
LFZO = 1.0
LMUY = 0.95
LGAY = 1.1
[LATERAL_COEFFICIENTS]
PCY1 = 1.35
PDY1 = 0.95
PDY2 = -0.08
PDY3 = 2.5
PEY1 = -0.6
PEY2 = -0.3
PEY3 = 0.1
PEY4 = -2.0
PKY1 = -16.0
PKY2 = 1.8
PKY3 = 0.4
PHY1 = 0.002
PHY2 = -0.001
PHY3 = 0.04
PVY1 = 0.03
PVY2 = -0.01
PVY3 = -0.25
PVY4 = -0.1
"""


def write(tmp_path: Path, text: str, name: str = "tyre.tir") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_bundled_example_reads_as_mf61_with_its_values():
    c = read_tir(EXAMPLE)
    assert (c.fittyp, c.version, c.family) == (61, "6.1", "6.1")
    assert c.nominal_load == 4000.0
    assert c["PKY1"] == -15.3 and c["PCY1"] == 1.40 and c["PDY2"] == -0.12
    assert c["SIDE"] == 1.0 and c["DPI"] == 0.0  # INFLPRES = NOMPRES
    assert c["LKYC"] == 1.0
    assert c.values() == [c[name] for name in parameter_names("6.1")]
    assert len(c.values()) == 3 + 8 + len(LATERAL_61)


def test_mf52_file_with_scaling_defaults(tmp_path):
    c = read_tir(write(tmp_path, MF52))
    assert (c.fittyp, c.family) == (6, "5.2")
    assert c["LMUY"] == 0.95 and c["LGAY"] == 1.1
    assert c["LCY"] == c["LKY"] == c["LEY"] == c["LHY"] == c["LVY"] == 1.0  # missing scaling factors default to 1
    assert "DPI" not in c.coefficients
    assert len(c.values()) == 2 + 8 + len(LATERAL_52)


@pytest.mark.parametrize("fittyp, version", [(6, "5.2"), (21, "5.2"), (61, "6.1"), (62, "6.2")])
def test_every_supported_fittyp(tmp_path, fittyp, version):
    text = EXAMPLE.read_text() if fittyp > 60 else MF52
    text = re.sub(r"FITTYP\s*=\s*\d+", f"FITTYP = {fittyp}", text)
    assert read_tir(write(tmp_path, text)).version == version


def test_comments_quotes_case_and_fortran_exponents(tmp_path):
    text = "$ a comment line\n! another comment style\n\n" + MF52.replace(
        "FNOMIN = 4500", "fnomin = 4.5D+03   $ nominal load, 'quoted' $ text"
    ).replace("[MODEL]", "[model]  $ lower-case section").replace(
        "FILE_TYPE = 'tir'", "FILE_TYPE = 'tir'  $ it's a comment with a quote"
    ).replace("PKY1 = -16.0", "PKY1=-1.6e1!inline").replace(
        "[UNITS]", "[UNITS]\nPRESSURE = 'pascal'   $ the $ in quotes: '$'"
    )
    c = read_tir(write(tmp_path, text))
    assert c.nominal_load == 4500.0 and c["PKY1"] == -16.0


def test_tables_and_unknown_sections_are_ignored(tmp_path):
    text = MF52 + "[SHAPE]\n{radial width}\n 1.0 0.0\n 0.9 1.0\n[LONGITUDINAL_COEFFICIENTS]\nPCX1 = 1.6\n"
    assert read_tir(write(tmp_path, text)).fittyp == 6


def test_tyre_side_and_pressure(tmp_path):
    text = EXAMPLE.read_text().replace("TYRESIDE                 = 'LEFT'", "TYRESIDE = 'RIGHT'")
    text = text.replace("INFLPRES                 = 230000", "INFLPRES = 253000")
    c = read_tir(write(tmp_path, text))
    assert c["SIDE"] == -1.0
    assert c["DPI"] == pytest.approx(0.1, rel=1e-14)


def line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), start=1) if needle in line)


@pytest.mark.parametrize(
    "change, pattern",
    [
        (("PKY2 = 1.8\n", ""), r"tyre\.tir:{LAT}: \[LATERAL_COEFFICIENTS\] is missing PKY2 \(required by FITTYP 6"),
        (("FNOMIN = 4500\n", ""), r"tyre\.tir:{VERT}: \[VERTICAL\] is missing FNOMIN"),
        (("FITTYP = 6", "FITTYP = 7"), r"tyre\.tir:{FIT}: \[MODEL\] FITTYP = 7: unsupported Magic Formula version"),
        (("FITTYP = 6", "FITTYP = 6.5"), r"FITTYP = 6\.5: unsupported"),
        (
            ("PROPERTY_FILE_FORMAT = 'PAC2002'\nFITTYP = 6\n", ""),
            r"tyre\.tir:{MODEL}: \[MODEL\] is missing FITTYP \(and PROPERTY_FILE_FORMAT\)",
        ),
        (("FITTYP = 6\n", ""), None),  # PROPERTY_FILE_FORMAT = 'PAC2002' tells the version
        (("PDY2 = -0.08", "PDY2 = -0.08 0.1"), r"tyre\.tir:{PDY2}: PDY2 = -0\.08 0\.1: expected one number"),
        (("PDY2 = -0.08", "PDY2 = "), r"tyre\.tir:{PDY2}: PDY2: missing value"),
        (("PDY2 = -0.08", "PDY2 = 'x'"), r"tyre\.tir:{PDY2}: \[LATERAL_COEFFICIENTS\] PDY2 = 'x': expected a number"),
        (("PDY2 = -0.08", "PDY2 = 'x"), r"tyre\.tir:{PDY2}: PDY2 = 'x: unterminated string"),
        (("PDY2 = -0.08", "PDY2 = nan"), r"PDY2 = 'nan': expected a number"),
        (("PDY3 = 2.5", "PDY3 = 2.5\nPDY3 = 2.6"), r"tyre\.tir:{PDY3+1}: PDY3 repeated in \[LATERAL_COEFFICIENTS\]"),
        (("LENGTH = 'meter'", "LENGTH = 'meterz'"), r"tyre\.tir:{LEN}: \[UNITS\] LENGTH = 'meterz': not a unit"),
        (("FORCE = 'newton'", "FORCE = 'meter'"), r"\[UNITS\] FORCE = 'meter': not a unit of force .*'N'"),
        (("FILE_TYPE = 'tir'", "FILE_TYPE = 'tde'"), r"tyre\.tir:2: \[MDI_HEADER\] FILE_TYPE = 'tde': expected 'tir'"),
        (("PKY1 = -16.0", "PKY1 = 16.0"), r"tyre\.tir:{PKY1}: PKY1 \* LKY = 16: expected < 0 \(TYDEX/ISO signs"),
        (("PCY1 = 1.35", "PCY1 = 2.2"), r"tyre\.tir:{PCY1}: PCY1 \* LCY = 2\.2: expected 0 < C_y < 2"),
        (("PDY1 = 0.95", "PDY1 = -0.95"), r"tyre\.tir:{PDY1}: PDY1 \* LMUY = -0\.9025: expected a friction coeff"),
        (("LMUY = 0.95", "LMUY = -0.95"), r"tyre\.tir:{LMUY}: LMUY = -0\.95: expected a scaling factor > 0"),
        (("FNOMIN = 4500", "FNOMIN = 0"), r"tyre\.tir:{VERT+1}: FNOMIN = 0: expected a nominal load > 0"),
        (("PDY1 = 0.95\n", ""), r"tyre\.tir:{LAT}: \[LATERAL_COEFFICIENTS\] is missing PDY1 \(required by FITTYP 6"),
        (("FNOMIN = 4500\n", ""), r"tyre\.tir:{VERT}: \[VERTICAL\] is missing FNOMIN"),
        (("FNOMIN = 4500", "FNOMIN = -1"), r"tyre\.tir:{VERT+1}: FNOMIN = -1: expected a nominal load > 0"),
        (("LMUY = 0.95", "LMUY = 0.95\nLMUV = 0.1"), r"\[SCALING_COEFFICIENTS\] LMUV = 0\.1: expected 0"),
        (("[MODEL]", "[MODEL]\nTYRESIDE = 'UP'"), r"TYRESIDE = 'UP': expected 'LEFT' or 'RIGHT'"),
        (("[VERTICAL]", "[VERTICAL]\nthis is not a key"), r"\[VERTICAL\] 'this is not a key': expected KEY = value"),
        (
            ("[UNITS]", "[VERTICAL]\nFNOMIN = 4000\n[UNITS]"),
            r"tyre\.tir:{FNOMIN2}: FNOMIN repeated in \[VERTICAL\] with",
        ),
        (("[UNITS]", "[VERTICAL]\nFNOMIN = 4.5e3\n[UNITS]"), None),  # the same value twice is one value
        (("[UNITS]", "[MODEL]"), None),  # a repeated section is one section
    ],
)
def test_malformed_files_are_one_line_errors_naming_file_line_and_key(tmp_path, change, pattern):
    text = MF52.replace(*change)
    assert text != MF52
    lines = {
        "LAT": line_of(text, "[LATERAL_COEFFICIENTS]"),
        "VERT": line_of(text, "[VERTICAL]"),
        "VERT+1": line_of(text, "[VERTICAL]") + 1,
        "MODEL": line_of(text, "[MODEL]"),
        "LEN": line_of(text, "LENGTH"),
        "PKY1": line_of(text, "PKY1"),
        "PCY1": line_of(text, "PCY1"),
        "PDY3+1": line_of(text, "PDY3") + 1,
        "FNOMIN2": max((i for i, line in enumerate(text.splitlines(), start=1) if "FNOMIN" in line), default=0),
    }
    for key in ("PDY2", "PDY1", "LMUY"):
        if key in text:
            lines[key] = line_of(text, key)
    if "FITTYP" in text:
        lines["FIT"] = line_of(text, "FITTYP")
    if pattern is None:  # the change is one the reader takes: the same coefficients as the original
        original = read_tir(write(tmp_path, MF52, "original.tir"))
        assert dict(read_tir(write(tmp_path, text)).coefficients) == dict(original.coefficients)
        return
    with pytest.raises(InputError) as error:
        read_tir(write(tmp_path, text))
    message = str(error.value)
    assert "\n" not in message
    expected = re.sub(r"\{([A-Z0-9+]+)\}", lambda m: str(lines[m.group(1)]), pattern)
    assert re.search(expected, message), message


@pytest.mark.parametrize("cut", [0.3, 0.55, 0.8, 0.97])
def test_truncated_files_name_what_is_missing(tmp_path, cut):
    """A cut before a required coefficient is refused naming it; a cut after the required ones reads, with
    exactly the coefficients it lost listed as defaulted (the MF convention: omitted = 0)."""
    text = EXAMPLE.read_text()
    end = text.index("[LONGITUDINAL_COEFFICIENTS]")
    truncated = text[: int(end * cut)]
    truncated = truncated[: truncated.rfind("\n") + 1]  # cut at a line end (a cut inside a line: below)
    kept = set(re.findall(r"^\s*([A-Z0-9_]+)\s*=", truncated, re.M))
    if not {"FNOMIN", "PCY1", "PDY1", "PKY1", "PKY2", "PKY4"} <= kept:
        with pytest.raises(InputError, match=r"passenger\.tir(:\d+)?: .*(missing|is missing)") as error:
            read_tir(write(tmp_path, truncated, "passenger.tir"))
        assert "\n" not in str(error.value)
        return
    c = read_tir(write(tmp_path, truncated, "passenger.tir"))
    lost = {name for name in parameter_names("6.1")[3:] if name not in kept}
    assert lost and set(c.defaulted) == lost
    assert all(c[name] == (1.0 if name.startswith("L") else 0.0) for name in lost)


def test_a_file_cut_inside_a_value(tmp_path):
    text = EXAMPLE.read_text()
    cut = text[: text.index("PPY5") + len("PPY5                     =")]
    with pytest.raises(InputError, match=r"cut\.tir:\d+: PPY5: missing value"):
        read_tir(write(tmp_path, cut, "cut.tir"))


@pytest.mark.parametrize(
    "content, pattern",
    [
        ("[vehicle]\nmass = 1500\n", r"\[MODEL\]"),  # a TOML car file: no [MODEL] FITTYP
        ("mass = 1500\n[vehicle]\n", r"x\.tir:1: mass = \.\.\. before any \[SECTION\] header: not a tyre property"),
        ("just some words\n", r"x\.tir:1: 'just some words' before any \[SECTION\] header"),
        ("$ only a comment\n", r"x\.tir: no \[SECTION\] headers: not a tyre property file"),
        ("", r"x\.tir: no \[SECTION\] headers"),
    ],
)
def test_not_a_property_file(tmp_path, content, pattern):
    with pytest.raises(InputError, match=pattern):
        read_tir(write(tmp_path, content, "x.tir"))


def test_binary_missing_and_wrong_paths(tmp_path):
    binary = tmp_path / "b.tir"
    binary.write_bytes(b"[MODEL]\n\x00\x01\x02")
    with pytest.raises(InputError, match=r"b\.tir:2: binary data"):
        read_tir(binary)
    with pytest.raises(InputError, match=r"nope\.tir: no such file"):
        read_tir(tmp_path / "nope.tir")
    with pytest.raises(InputError, match="is a directory"):
        read_tir(tmp_path)
    with pytest.raises(InputError, match="expected the path"):
        read_tir(3)


def test_the_dataclass_is_frozen_and_validated():
    c = read_tir(EXAMPLE)
    with pytest.raises(AttributeError):
        c.fittyp = 6
    with pytest.raises(TypeError):
        c.coefficients["PKY1"] = 1.0  # a read-only mapping
    values = dict(c.coefficients)
    del values["PKY4"]
    with pytest.raises(InputError, match="missing coefficient PKY4"):
        MagicFormulaCoefficients("x", 61, values)
    with pytest.raises(InputError, match="FITTYP = 7: unsupported"):
        MagicFormulaCoefficients("x", 7, dict(c.coefficients))
    with pytest.raises(InputError, match=r"SIDE = 0\.5"):
        MagicFormulaCoefficients("x", 61, {**c.coefficients, "SIDE": 0.5})


def test_coefficients_pickle_and_hash():
    import pickle

    c = read_tir(EXAMPLE)
    again = pickle.loads(pickle.dumps(c))
    assert again == c and hash(again) == hash(c) and again.values() == c.values()
    assert c != MagicFormulaCoefficients("other", 61, dict(c.coefficients))
