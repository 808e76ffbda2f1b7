"""Every study script runs and writes its figures; the notebook runs end to end (and is stored clean)."""

from __future__ import annotations

import re
import subprocess
import sys

import nbformat
import pytest
from conftest import STUDIES
from nbclient import NotebookClient


def _run(script: str, *args: str) -> str:
    proc = subprocess.run([sys.executable, str(STUDIES / script), *args], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_abe_problems_prints_the_textbook_answers(tmp_path):
    out = _run("abe_problems.py", "--out", str(tmp_path))
    assert re.search(r"6\.1 .* 2\.20 deg .*4\.41 deg/g", out)
    assert re.search(r"6\.2 .* front 1666 N, rear 897 N", out)
    assert "reduced by 10.0 %" in out
    assert re.search(r"6\.4 .* 10\.00 x the roll-steer rate \(K_f/K_cf = 10\.0\)", out)
    steer = float(re.search(r"rear roll steer (\d\.\d+) rad/rad", out).group(1))
    # A' = 0 in closed form (6.46): A + m_S h_s a_r / (l K_phi') = 0
    mass, ms, l, lf, lr, k, hs, kphi, g = 1500, 1400, 2.6, 1.5, 1.1, 60e3, 0.52, 100e3, 9.81
    a = -mass / (2 * l**2) * (lf * k - lr * k) / k**2
    assert steer == pytest.approx(-a * l * (kphi - ms * g * hs) / (ms * hs), abs=1e-3)


@pytest.mark.parametrize(
    ("script", "figure", "options"),
    [
        ("abe_fig_6_24.py", "fig_6_24.png", ()),
        ("pareto_understeer_damping.py", "pareto.png", ("--points", "6")),  # (an exact-model front: ~4 s a point)
    ],
)
def test_study_scripts_write_their_figures(tmp_path, script, figure, options):
    _check_figures(_run(script, "--out", str(tmp_path), *options), tmp_path / figure)


def _check_figures(out: str, figure) -> None:
    assert figure.stat().st_size > 20_000
    assert figure.with_suffix(".svg").read_text().lstrip().startswith("<?xml")
    assert "wrote" in out


def test_notebook_is_stored_without_outputs_and_runs_end_to_end():
    path = STUDIES / "explore.ipynb"
    nb = nbformat.read(path, as_version=4)
    code = [cell for cell in nb.cells if cell.cell_type == "code"]
    assert code and all(not cell.outputs and cell.execution_count is None for cell in code)
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(STUDIES)}}).execute()
    errors = [o for cell in code for o in cell.outputs if o.output_type == "error"]
    assert not errors, errors
    images = [o for cell in code for o in cell.outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 4


def test_roll_balance_split_moves_understeer_only_with_load_sensitive_tyres(tmp_path):
    import json

    import numpy as np

    _check_figures(_run("roll_balance.py", "--out", str(tmp_path)), tmp_path / "roll_balance.png")  # run once
    data = json.loads((tmp_path / "roll_balance.json").read_text())["understeer_gradient_deg_per_g"]
    for a_g in ("0.3", "0.6"):
        linear = np.array(data[f"linear tyre at {a_g} g"])
        assert np.ptp(linear) < 1e-9  # the split is invisible to the linear model
        sensitive = np.array(data[f"load-sensitive tyre at {a_g} g"])
        assert np.all(np.diff(sensitive) > 0)
    rise = lambda key: data[key][-1] - data[key][0]
    assert rise("load-sensitive tyre at 0.6 g") > 2 * rise("load-sensitive tyre at 0.3 g")
