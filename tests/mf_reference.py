"""A hand-written numpy evaluation of the Magic Formula pure-slip lateral force (tests' reference).

Written from the MF equations (Pacejka 2012, (4.E19)-(4.E30); docs/tyres.md (MF.1)-(MF.19)) on a
file's numbers as written (its own tiny reader: no rolldesign parsing, no sign normalisation), so the
reader's dialect handling is checked against the formula, not against itself.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np


def raw_numbers(path: Path) -> tuple[dict[str, float], str]:
    """KEY -> number of every ``KEY = number`` line (first occurrence), and the FITTYP/format text."""
    values: dict[str, float] = {}
    for line in path.read_text(errors="replace").splitlines():
        m = re.match(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([-+0-9.eEdD]+)\s*(?:[$!].*)?$", line)
        if m:
            values.setdefault(m.group(1).upper(), float(m.group(2).replace("D", "e").replace("d", "e")))
    text = path.read_text(errors="replace").upper()
    return values, text


def family_of(values: dict[str, float], text: str) -> str:
    if "FITTYP" in values:
        return "6.1" if values["FITTYP"] in (61, 62) else "5.2"
    return "5.2" if re.search(r"PROPERTY_FILE_FORMAT\s*=\s*'(PAC2002|MF_05)'", text) else "6.1"


def numpy_fy(p: dict[str, float], family: str, alpha, fz, gamma=0.0):
    """F_y0 of the MF pure-slip lateral force in the file's own (ISO) signs; omitted coefficients are 0,
    scaling factors 1, PKY4 = 2 before MF 6.1, (INFLPRES - NOMPRES)/NOMPRES = dpi."""

    def c(name):
        return p.get(name, 1.0 if name.startswith("L") else 0.0)

    alpha = np.asarray(alpha, dtype=float)
    fz0 = c("FNOMIN") * c("LFZO")
    dfz = (fz - fz0) / fz0
    dpi = (c("INFLPRES") - c("NOMPRES")) / c("NOMPRES") if "NOMPRES" in p and "INFLPRES" in p else 0.0
    if family == "5.2":
        g = gamma * c("LGAY")
        sh = (c("PHY1") + c("PHY2") * dfz) * c("LHY") + c("PHY3") * g
        sv = fz * ((c("PVY1") + c("PVY2") * dfz) * c("LVY") + (c("PVY3") + c("PVY4") * dfz) * g) * c("LMUY")
        mu = (c("PDY1") + c("PDY2") * dfz) * (1 - c("PDY3") * g**2) * c("LMUY")
        k = c("PKY1") * fz0 * math.sin(2 * math.atan(fz / (c("PKY2") * fz0))) * (1 - c("PKY3") * abs(g)) * c("LKY")
        e0, e3 = (c("PEY1") + c("PEY2") * dfz) * c("LEY"), c("PEY3") + c("PEY4") * g
    else:
        g = math.sin(gamma)
        lmu = 10 * c("LMUY") / (1 + 9 * c("LMUY"))
        kyg = fz * (c("PKY6") + c("PKY7") * dfz) * (1 + c("PPY5") * dpi) * c("LKYC")
        svg = fz * (c("PVY3") + c("PVY4") * dfz) * g * c("LKYC") * lmu
        sv = fz * (c("PVY1") + c("PVY2") * dfz) * c("LVY") * lmu + svg
        load = (fz / fz0) / ((c("PKY2") + c("PKY5") * g**2) * (1 + c("PPY2") * dpi))
        k = c("PKY1") * fz0 * (1 + c("PPY1") * dpi) * (1 - c("PKY3") * abs(g)) * math.sin(c("PKY4") * math.atan(load))
        k *= c("LKY")
        sh = (c("PHY1") + c("PHY2") * dfz) * c("LHY") + (kyg * g - svg) / k
        mu = (c("PDY1") + c("PDY2") * dfz) * (1 + c("PPY3") * dpi + c("PPY4") * dpi**2) * (1 - c("PDY3") * g**2)
        mu *= c("LMUY")
        e0, e3 = (c("PEY1") + c("PEY2") * dfz) * (1 + c("PEY5") * g**2) * c("LEY"), c("PEY3") + c("PEY4") * g
    cy = c("PCY1") * c("LCY")
    d = mu * fz
    b = k / (cy * d)
    ay = np.tan(alpha) + sh
    e = np.minimum(e0 * (1 - e3 * np.sign(ay)), 1.0)
    x = b * ay
    return d * np.sin(cy * np.arctan(x - e * (x - np.arctan(x)))) + sv, k


def contact(load: float, fnomin: float) -> float:
    """The model's smooth contact load (docs/tyres.md "Load"): (F + sqrt(F^2 + eps^2))/2, eps = 1e-3 F_z0."""
    eps = 1e-3 * fnomin
    return (load + math.sqrt(load**2 + eps**2)) / 2


def zero_slip_slope_52(p: dict[str, float], fz: float) -> float:
    """dF_y0/dalpha at alpha = 0, zero camber, MF 5.2, from docs/tyres.md (MF.21)."""

    def c(name):
        return p.get(name, 1.0 if name.startswith("L") else 0.0)

    fz0 = c("FNOMIN") * c("LFZO")
    dfz = (fz - fz0) / fz0
    sh = (c("PHY1") + c("PHY2") * dfz) * c("LHY")
    d = (c("PDY1") + c("PDY2") * dfz) * c("LMUY") * fz
    cy = c("PCY1") * c("LCY")
    k = c("PKY1") * fz0 * math.sin(2 * math.atan(fz / (c("PKY2") * fz0))) * c("LKY")
    e = min((c("PEY1") + c("PEY2") * dfz) * (1 - c("PEY3") * math.copysign(1.0, sh)) * c("LEY"), 1.0)
    u = k / (cy * d) * sh
    w = u - e * (u - math.atan(u))
    return k * math.cos(cy * math.atan(w)) / (1 + w * w) * (1 - e * u * u / (1 + u * u))
