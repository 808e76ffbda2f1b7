"""Issue 26: the public .tir files of Project Chrono (tests/data/tir/chrono, BSD-3) all read, and their
cornering stiffness and zero-slip force equal a hand-written numpy evaluation of the Magic Formula.

The evaluation below is written from the MF equations (Pacejka 2012, (4.E19)-(4.E30); docs/tyres.md
(MF.1)-(MF.19)) on the file's numbers as written (its own tiny reader: no rolldesign parsing, no sign
normalisation), so the reader's dialect handling is checked against the formula, not against itself.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from mf_reference import contact, family_of, numpy_fy, raw_numbers, zero_slip_slope_52

from rolldesign.analysis.tyre_data import tyre_curves
from rolldesign.car.tir import read_tir
from rolldesign.model.magic_formula import stiffnesses

CORPUS = Path(__file__).parent / "data" / "tir" / "chrono"
FILES = sorted(CORPUS.glob("*.tir"))


def test_the_corpus_is_the_15_chrono_files_with_their_licence():
    assert len(FILES) == 15
    assert "BSD" in (CORPUS / "README.md").read_text() and "Redistribution" in (CORPUS / "LICENSE").read_text()


@pytest.mark.parametrize("path", FILES, ids=[f.stem for f in FILES])
def test_every_chrono_file_reads_with_the_hand_written_stiffness_and_zero_slip_force(path):
    c = read_tir(path)
    p, text = raw_numbers(path)
    family = family_of(p, text)
    assert c.family == family
    fz = contact(p["FNOMIN"], p["FNOMIN"])
    # slope of F_y at zero slip (the shifts are not zero in these files): central difference of the numpy F_y0
    h = 1e-6
    f_plus, _ = numpy_fy(p, family, h, fz)
    f_minus, _ = numpy_fy(p, family, -h, fz)
    slope = (f_plus - f_minus) / (2 * h)  # dF_y0/dalpha at alpha = 0 (ISO sign); the sheet's K is -slope (MF.0)
    k, _ = stiffnesses(c, p["FNOMIN"])
    assert k == pytest.approx(-slope, rel=1e-7)
    assert k == pytest.approx(-zero_slip_slope_52(p, fz), rel=1e-12)  # (MF.21), the closed form of that slope
    f0, _ = numpy_fy(p, family, 0.0, fz)  # ply steer and conicity: the force at zero slip and camber
    curves = tyre_curves(c, loads=[p["FNOMIN"]], slips=[0.0, 0.05])
    assert curves.forces[0, 0] == pytest.approx(float(f0), rel=1e-9, abs=1e-9 * p["FNOMIN"])
    f5, _ = numpy_fy(p, family, -0.05, fz)  # sheet slip beta = -alpha
    assert curves.forces[0, 1] == pytest.approx(float(f5), rel=1e-9)
    assert c.version in ("5.0", "5.2") and abs(f0) > 0  # every one of them has ply steer / conicity


@pytest.mark.parametrize("path", FILES, ids=[f.stem for f in FILES])
def test_without_shifts_the_stiffness_is_the_closed_form(tmp_path, path):
    """PHY1 = PHY2 = PVY1 = PVY2 = 0: K(F_z0) = -PKY1 F'z0 sin(PKY4 atan(F_z/(PKY2 F'z0))) LKY, PKY4 = 2 (MF 5.x)."""
    text = path.read_text(errors="replace")
    for key in ("PHY1", "PHY2", "PVY1", "PVY2"):
        text, n = re.subn(rf"(?m)^(\s*{key}\s*=\s*)[-+0-9.eEdD]+", r"\g<1>0", text)
        assert n == 1
    copy = tmp_path / path.name
    copy.write_text(text)
    p, _ = raw_numbers(copy)
    fz0 = p["FNOMIN"] * p.get("LFZO", 1.0)
    load = contact(p["FNOMIN"], p["FNOMIN"])
    closed = p["PKY1"] * fz0 * math.sin(2 * math.atan(load / (p["PKY2"] * fz0))) * p.get("LKY", 1.0)
    k, _ = stiffnesses(read_tir(copy), p["FNOMIN"])
    assert k == pytest.approx(-closed, rel=1e-12)
    _, k_numpy = numpy_fy(p, "5.2", 0.0, load)
    assert k_numpy == pytest.approx(closed, rel=1e-14)


def test_the_sedan_file_scales_the_nominal_load_and_has_ply_steer_and_conicity():
    """Chrono's sedan: LFZO = 0.81 puts F'z0 at 0.81 FNOMIN; PHY1, PVY1 give a force at zero slip."""
    c = read_tir(CORPUS / "sedan_tire_Sedan_Pac02Tire.tir")
    assert c["LFZO"] == 0.81 and c.scaling_not_one() == {"LFZO": 0.81}
    assert c["PHY1"] == 0.0026747 and c["PVY1"] == 0.037318
    k_nominal, _ = stiffnesses(c, c.nominal_load)
    k_scaled, _ = stiffnesses(c, 0.81 * c.nominal_load)
    assert k_scaled < k_nominal  # F_z0' = 3929 N is below FNOMIN = 4850 N, so K(FNOMIN) is higher up the curve


def test_left_and_right_files_of_one_tyre_give_mirror_image_forces(tmp_path):
    """TYRESIDE = 'RIGHT' mirrors the file's tyre (MF.0'): F_right(beta, gamma) = -F_left(-beta, -gamma)."""
    left_path = CORPUS / "sedan_tire_Sedan_Pac02Tire.tir"
    text = left_path.read_text()
    assert "TYRESIDE                 = 'LEFT'" in text
    right_path = tmp_path / "right.tir"
    right_path.write_text(text.replace("TYRESIDE                 = 'LEFT'", "TYRESIDE                 = 'RIGHT'"))
    left, right = read_tir(left_path), read_tir(right_path)
    assert (left["SIDE"], right["SIDE"], right.side) == (1.0, -1.0, "RIGHT")
    slips = np.linspace(-0.2, 0.2, 41)
    loads = [3000.0, 4850.0]
    for camber in (0.0, 0.03):
        r = tyre_curves(right, loads, slips, camber).forces
        mirrored = -tyre_curves(left, loads, -slips, -camber).forces
        np.testing.assert_allclose(r, mirrored, rtol=1e-12, atol=1e-9)
    assert abs(tyre_curves(left, loads, [0.0]).forces[1, 0]) > 10  # not a trivially symmetric tyre
