"""Issue 26: the .tir dialects the field writes, read (docs/tyres.md "Dialects"): the version table, MDI
header blocks, empty unused values, omitted coefficients, [UNITS], tyre sides and axis systems, and what
`rolldesign tyre` and a car's report show. Numbers are checked against tests/mf_reference.py (numpy, from
the MF equations on the file's numbers as written)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from mf_reference import contact, numpy_fy, raw_numbers

import rolldesign as rd
from rolldesign.analysis.tyre_data import tyre_curves
from rolldesign.car.mf_coefficients import MagicFormulaTyres
from rolldesign.car.tir import describe, read_tir
from rolldesign.cli import main
from rolldesign.errors import InputError
from rolldesign.model.geometry import static_wheel_load_front
from rolldesign.model.magic_formula import stiffnesses

ROOT = Path(__file__).resolve().parents[1]
SEDAN = ROOT / "tests" / "data" / "tir" / "chrono" / "sedan_tire_Sedan_Pac02Tire.tir"
TRUCK_95PSI = ROOT / "tests" / "data" / "tir" / "chrono" / "feda_tires_335_65R22_5_G275MSA_95psi.tir"
MF61 = ROOT / "rolldesign" / "examples" / "passenger_205_55R16.tir"


def write(tmp_path: Path, text: str, name: str = "tyre.tir") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def sub(text: str, key: str, value: str) -> str:
    """``text`` with the value of the (one) ``key = ...`` line replaced."""
    new, n = re.subn(rf"(?m)^(\s*{key}\s*=\s*)\S+", lambda m: m.group(1) + value, text)
    assert n == 1, key
    return new


def test_mdi_blocks_tabs_unknown_sections_empty_values_and_omitted_coefficients(tmp_path):
    text = SEDAN.read_text()
    text = text.replace(
        "[UNITS]",
        "[MDI_HEADER]\nFILE_TYPE\t=\t'tir'\nFILE_VERSION = 3.0\nTEST_NUMBER =\n(COMMENTS)\n{comment_string}\n"
        "'fitted 2019, 245/40 R 18'\n'pressure 2.4 bar'\n[TOOL]\nFITTED BY SOMEONE\nDATE = 1 JAN 2020\n[UNITS]",
    )
    text = re.sub(r"(?m)^PHY3\s*=.*\n", "", text)
    text = text.replace("PCY1                     =", "PCY1\t=")
    text += "[DEFLECTION_LOAD_CURVE]\n{pen fz}\n0.0 0.0\n[DEFLECTION_LOAD_CURVE]\n{pen fz}\n0.0 0.0\n0.01 2000\n"
    c, original = read_tir(write(tmp_path, text)), read_tir(SEDAN)
    assert c.defaulted == ("PHY3",) and c["PHY3"] == 0.0
    assert {k: v for k, v in c.coefficients.items() if k != "PHY3"} == {
        k: v for k, v in original.coefficients.items() if k != "PHY3"
    }
    assert "defaulted (omitted in the file): PHY3 = 0" in describe(c)
    p, _ = raw_numbers(write(tmp_path, text))
    assert "PHY3" not in p
    for camber in (0.0, 0.05):  # PHY3 = 0 acts through the camber shift: the reference without it agrees
        expected, _ = numpy_fy(p, "5.2", -0.04, contact(4000.0, 4850.0), camber)
        assert tyre_curves(c, [4000.0], [0.04], camber).forces[0, 0] == pytest.approx(float(expected), rel=1e-10)


def test_an_omitted_required_coefficient_is_refused_naming_it(tmp_path):
    for key in ("PKY1", "PCY1", "PKY2", "PDY1"):
        text = re.sub(rf"(?m)^{key}\s*=.*\n", "", SEDAN.read_text())
        with pytest.raises(InputError, match=rf"\[LATERAL_COEFFICIENTS\] is missing {key} \(required by "):
            read_tir(write(tmp_path, text))
    with pytest.raises(InputError, match=r"is missing PKY4 \(required by FITTYP 61, MF 6\.1\)"):
        read_tir(write(tmp_path, re.sub(r"(?m)^PKY4\s*=.*\n", "", MF61.read_text())))


def test_non_si_units_are_converted(tmp_path):
    text = SEDAN.read_text()
    for key, unit in (("FORCE", "'kN'"), ("LENGTH", "'mm'"), ("ANGLE", "'deg'"), ("MASS", "'g'"), ("TIME", "'ms'")):
        text = sub(text, key, unit)
    text = sub(text, "FNOMIN", "4.85")
    c = read_tir(write(tmp_path, text))
    assert c.nominal_load == pytest.approx(4850.0, rel=1e-15)
    assert {k: v for k, v in c.coefficients.items() if k != "FNOMIN"} == {
        k: v for k, v in read_tir(SEDAN).coefficients.items() if k != "FNOMIN"
    }  # the MF coefficients are dimensionless: no unit changes them
    mf61 = MF61.read_text().replace("[UNITS]", "[UNITS]\nPRESSURE = 'kPa'")
    mf61 = sub(sub(mf61, "INFLPRES", "253"), "NOMPRES", "230")
    assert read_tir(write(tmp_path, mf61))["DPI"] == pytest.approx(0.1, rel=1e-13)
    psi = MF61.read_text().replace("[UNITS]", "[UNITS]\nPRESSURE = 'psi'")
    with pytest.raises(InputError, match=r"tyre\.tir:\d+: NOMPRES = -6894\.76 Pa: expected a pressure > 0"):
        read_tir(write(tmp_path, sub(psi, "NOMPRES", "-1")))
    with pytest.raises(InputError, match=r"\[UNITS\] FORCE = 'furlongs': not a unit of force"):
        read_tir(write(tmp_path, sub(SEDAN.read_text(), "FORCE", "'furlongs'")))


@pytest.mark.parametrize(
    "model, fittyp, version",
    [
        ("PROPERTY_FILE_FORMAT = 'PAC2002'", 6, "5.2"),
        ("PROPERTY_FILE_FORMAT = 'MF_05'", 5, "5.0"),
        ("PROPERTY_FILE_FORMAT = 'MF52'", 52, "5.2"),
        ("PROPERTY_FILE_FORMAT = 'MF_52'", 52, "5.2"),
        ("FITTYP = 21", 21, "5.2"),
        ("FITTYP = 52\nPROPERTY_FILE_FORMAT = 'USER'", 52, "5.2"),
        ("FITTYP = 5\nPROPERTY_FILE_FORMAT = 'PAC2002'", 5, "5.0"),
    ],
)
def test_the_version_table_for_mf5_files(tmp_path, model, fittyp, version):
    text = SEDAN.read_text().replace("PROPERTY_FILE_FORMAT     ='PAC2002'", model)
    c = read_tir(write(tmp_path, text))
    assert (c.fittyp, c.version, c.family) == (fittyp, version, "5.2")
    assert dict(c.coefficients) == dict(read_tir(SEDAN).coefficients)  # one equation set, the same numbers


@pytest.mark.parametrize(
    "model, fittyp", [("PROPERTY_FILE_FORMAT = 'MF_61'", 61), ("PROPERTY_FILE_FORMAT = 'MF_62'", 62)]
)
def test_the_version_table_for_mf6_files(tmp_path, model, fittyp):
    text = re.sub(r"(?m)^FITTYP\s*=.*$", model, MF61.read_text())
    assert read_tir(write(tmp_path, text)).fittyp == fittyp


@pytest.mark.parametrize(
    "model, pattern",
    [
        ("PROPERTY_FILE_FORMAT = 'USER'", r"PROPERTY_FILE_FORMAT = 'USER' without FITTYP: the version is unknown"),
        ("PROPERTY_FILE_FORMAT = 'PAC89'", r"PROPERTY_FILE_FORMAT = 'PAC89': another tyre model"),
        ("PROPERTY_FILE_FORMAT = 'PAC-TIME'", r"PROPERTY_FILE_FORMAT = 'PAC-TIME': another tyre model"),
        ("FITTYP = 7", r"FITTYP = 7: unsupported Magic Formula version"),
        (  # a used key given twice with two values
            "TYRESIDE = 'RIGHT'\nPROPERTY_FILE_FORMAT = 'PAC2002'",
            r"tyre\.tir:17: TYRESIDE repeated in \[MODEL\] with another value "
            r"\(\"'LEFT'\"; first \"'RIGHT'\" at line 12",
        ),
    ],
)
def test_unreadable_dialects_are_refused_by_name(tmp_path, model, pattern):
    text = SEDAN.read_text().replace("PROPERTY_FILE_FORMAT     ='PAC2002'", model)
    with pytest.raises(InputError, match=pattern) as error:
        read_tir(write(tmp_path, text))
    assert "\n" not in str(error.value) and "tyre.tir:" in str(error.value)


@pytest.mark.parametrize("side", ["'UNKNOWN'", "'SYMMETRIC'", "''"])
def test_an_unknown_side_reads_as_measured(tmp_path, side):
    c = read_tir(write(tmp_path, sub(SEDAN.read_text(), "TYRESIDE", side)))
    assert c["SIDE"] == 1.0 and any("read as LEFT" in note for note in c.notes)


#: (axis system, a, b): F_y,ISO(alpha, gamma) = a F_y,file(b alpha, gamma) (docs/tyres.md (MF.0a)).
SYSTEMS = [("ISO", 1, 1), ("adapted ISO", 1, -1), ("SAE", -1, -1), ("adapted SAE", -1, 1)]


@pytest.mark.parametrize("system, a, b", SYSTEMS)
@pytest.mark.parametrize("side", ["LEFT", "RIGHT"])
def test_a_stated_axis_system_is_mapped_to_iso(tmp_path, system, a, b, side):
    """The file's numbers as written, in its stated system: the car's left tyre is
    F_left(beta, gamma) = s F_ISO(-s beta, s gamma) (MF.0'), F_ISO = a F_file(b alpha, gamma) (MF.0a)."""
    text = SEDAN.read_text().replace("! 245/40 R 18", f"! 245/40 R 18, axis system: {system}")
    text = sub(text, "TYRESIDE", f"'{side}'")
    if a * b < 0:  # the adapted systems: a positive slip angle gives a positive force, PKY1 > 0
        text = sub(text, "PKY1", "21.92")
    path = write(tmp_path, text)
    c = read_tir(path)
    assert c.axis_system == f"{system} (stated at line 2)" and c["PKY1"] < 0
    p, _ = raw_numbers(path)
    s = 1.0 if side == "LEFT" else -1.0
    slips, load = np.linspace(-0.15, 0.15, 13), 4000.0
    for camber in (0.0, 0.04):
        forces = tyre_curves(c, [load], slips, camber).forces[0]
        file_force, _ = numpy_fy(p, "5.2", b * (-s * slips), contact(load, 4850.0), s * camber)
        np.testing.assert_allclose(forces, s * a * file_force, rtol=1e-10, atol=1e-8)


def test_a_positive_pky1_is_refused_only_where_nothing_explains_it(tmp_path):
    positive = sub(SEDAN.read_text(), "PKY1", "21.92")
    with pytest.raises(InputError, match=r"tyre\.tir:\d+: PKY1 \* LKY = 21\.92: expected < 0 .*nothing in the file"):
        read_tir(write(tmp_path, positive))
    with pytest.raises(InputError, match=r"PKY1 \* LKY = 21\.92: .*TYRESIDE does not change K's sign"):
        read_tir(write(tmp_path, sub(positive, "TYRESIDE", "'RIGHT'")))
    stated = SEDAN.read_text().replace("! 245/40 R 18", "! coordinate system: adapted SAE")
    with pytest.raises(InputError, match=r"PKY1 = -21\.92: the file states the adapted SAE axis system \(line 2\)"):
        read_tir(write(tmp_path, stated))
    both = SEDAN.read_text().replace("! 245/40 R 18", "! axis system: SAE\n! TYDEX W-axis")
    with pytest.raises(InputError, match=r"tyre\.tir:3: states the ISO axis system, line 2 the SAE"):
        read_tir(write(tmp_path, both))


def test_a_negative_friction_coefficient_is_refused_naming_it(tmp_path):
    """Outside MF-Tyre 5.0 (whose D_y carries K_y's sign, the Chrono truck files) a negative PDY1 is refused."""
    with pytest.raises(InputError, match=r"tyre\.tir:\d+: PDY1 \* LMUY = -1\.0489: expected a friction coefficient"):
        read_tir(write(tmp_path, sub(SEDAN.read_text(), "PDY1", "-1.0489")))
    truck = read_tir(TRUCK_95PSI)
    assert truck["PDY1"] == 1.1188 and any("MF-Tyre 5.0's sign of D_y" in note for note in truck.notes)


def test_a_tyre_without_a_peak_reads_but_is_no_car_tyre(tmp_path):
    truck = read_tir(TRUCK_95PSI)
    assert truck.shape_factor == pytest.approx(0.54764)
    assert np.isnan(tyre_curves(truck).peak_slip).all()
    with pytest.raises(InputError, match=r"PCY1 \* LCY = 0\.54764: a lateral force without a peak"):
        MagicFormulaTyres(truck, read_tir(SEDAN))


def test_the_tyre_command_shows_dialect_side_scaling_defaults_and_zero_slip_force(capsys):
    assert main(["tyre", str(SEDAN), "--loads", "4850"]) == 0
    printed = capsys.readouterr().out
    assert "dialect: PROPERTY_FILE_FORMAT = 'PAC2002' (no FITTYP) -> MF 5.2" in printed
    assert "TYRESIDE = 'LEFT'" in printed and "axis system: ISO (the .tir default)" in printed
    assert "scaling factors not 1: LFZO = 0.81" in printed and "defaulted (omitted in the file): none" in printed
    p, _ = raw_numbers(SEDAN)
    f0, _ = numpy_fy(p, "5.2", 0.0, contact(4850.0, 4850.0))
    row = printed.strip().splitlines()[-1].split()
    assert row[0] == "4.85" and row[-1] == f"{float(f0):.1f}" and abs(float(f0)) > 10


def test_a_car_on_a_chrono_tyre_says_which_stiffnesses_came_from_the_file_at_which_load(tmp_path, capsys):
    car = (ROOT / "rolldesign" / "examples" / "sedan_mf.toml").read_text()
    path = write(tmp_path, car.replace('file = "passenger_205_55R16.tir"', f'file = "{SEDAN}"'), "car.toml")
    vehicle, design = rd.load(path)
    load = static_wheel_load_front(vehicle)
    k, kc = stiffnesses(read_tir(SEDAN), load)
    assert vehicle.cornering_stiffness_front == k and vehicle.camber_stiffness_front == kc
    assert main(["evaluate", str(path), "--speed", "100 km/h", "--lateral-acceleration", "0.4 g"]) == 0
    printed = capsys.readouterr().out
    line = next(x for x in printed.splitlines() if x.startswith("front tyre "))
    assert f"cornering_stiffness_front = {k / 1e3:.5g} kN/rad" in line
    assert f"camber_stiffness_front = {kc / 1e3:.5g} kN/rad" in line
    assert f"at the static tyre load {load / 1e3:.4g} kN" in line and "(MF 5.2)" in line
    assert "scaling factors not 1: LFZO = 0.81" in printed
    limit = rd.evaluate(vehicle, design, 27.8, 0.0)["lateral_acceleration_limit"]
    assert 0.8 * 9.81 < limit < 1.3 * 9.81 and math.isfinite(limit)
