"""The rolldesign command: tables, JSON, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import SEDAN

import rolldesign as rd
from rolldesign.cli import main


def test_evaluate_table(capsys):
    assert main(["evaluate", str(SEDAN), "--speed", "100 km/h"]) == 0
    out = capsys.readouterr().out
    assert "understeer_gradient" in out and "deg/g" in out and "Hz" in out and "kN*m/rad" in out


def test_evaluate_json_is_si_and_matches_the_api(capsys):
    assert main(["evaluate", str(SEDAN), "--speed", "27.5", "--lateral-acceleration", "0.5 g", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    expected = rd.evaluate(*rd.load(SEDAN), 27.5, lateral_acceleration=0.5 * 9.80665)
    assert data["natural_frequency"] == pytest.approx(expected["natural_frequency"])
    assert data["roll_angle"] == pytest.approx(expected["roll_angle"])
    for key in (
        "roll_axis_height",
        "roll_arm",
        "roll_gradient",
        "load_transfer_front",
        "load_transfer_rear",
        "stability_factor",
        "roll_stability_factor",
        "equivalent_stability_factor",
        "understeer_gradient",
        "yaw_rate_gain",
        "natural_frequency",
        "damping_ratio",
    ):
        assert key in data


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["evaluate", "missing.toml", "--speed", "20"], "missing.toml: no such file"),
        (["evaluate", str(SEDAN), "--speed", "20 kg"], "speed = '20 kg': wrong unit"),
        (["evaluate", str(SEDAN), "--speed", "-3"], "expected a forward speed > 0"),
        (["evaluate", str(SEDAN)], "the following arguments are required: --speed"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, message):
    proc = subprocess.run([sys.executable, "-m", "rolldesign.cli", *args], capture_output=True, text=True)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert proc.stdout == ""
