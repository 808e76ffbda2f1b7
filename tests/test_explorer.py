"""`rd.explore` in a real kernel (nbclient): sliders moved programmatically, the metrics shown equal
`evaluate`'s on the car they set, the requirement rows equal `check`'s, the button writes that car."""

from __future__ import annotations

import json
import re

import nbformat
import pytest
from conftest import DEFAULT_STUDY, SEDAN
from nbclient import NotebookClient

import rolldesign as rd
from rolldesign.units import convert

G = 9.80665


def _run(cells: list[str], tmp_path) -> list[list[dict]]:
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    errors = [o for cell in nb.cells for o in cell.outputs if o.output_type == "error"]
    assert not errors, errors
    return [cell.outputs for cell in nb.cells]


def _printed(outputs: list[dict]) -> dict:
    return json.loads("".join(o["text"] for o in outputs if o.output_type == "stream"))


def _rows(html: str) -> list[list[str]]:
    return [re.findall(r"<td[^>]*>(.*?)</td>", row) for row in re.findall(r"<tr>(<td.*?)</tr>", html)]


def _displayed(metric: str, value: float) -> float:
    info = rd.METRICS.get(metric) or rd.TYRE_METRICS[metric]
    return convert(value, info.unit or "dimensionless", info.display or "dimensionless")


def test_moving_a_study_s_sliders_shows_evaluate_s_metrics_and_check_s_rows(tmp_path):
    cells = [
        f"import json\nimport rolldesign as rd\nstudy = rd.load_study({str(DEFAULT_STUDY)!r})\n"
        "ex = rd.explore(study, speed='100 km/h', figures=())\nex",
        # display units: % for the split, kN*m/rad for the total, deg/deg (= rad/rad) for roll steer
        "ex.sliders['roll_stiffness_split'].value = 55.0\nex.sliders['roll_stiffness_total'].value = 120.0\n"
        "ex.sliders['roll_steer_rear'].value = 0.12",
        "print(json.dumps({'values': ex.values, 'table': ex.table.value, 'requirements': ex.requirements.value}))",
        "ex.save_button.click()\nprint(json.dumps({'status': ex.status.value}))",
    ]
    outputs = _run(cells, tmp_path)
    assert any("application/vnd.jupyter.widget-view+json" in o.get("data", {}) for o in outputs[0])
    shown = _printed(outputs[2])
    assert shown["values"]["roll_stiffness_split"] == pytest.approx(0.55)
    assert shown["values"]["roll_stiffness_total"] == pytest.approx(120e3)
    # the car those knobs mean, built here by hand: K_phi_f = lambda K_phi, K_phi_r = (1 - lambda) K_phi
    study = rd.load_study(DEFAULT_STUDY)
    values = shown["values"]
    design = study.design.replace(
        roll_stiffness_front=values["roll_stiffness_split"] * values["roll_stiffness_total"],
        roll_stiffness_rear=(1 - values["roll_stiffness_split"]) * values["roll_stiffness_total"],
        **{k: v for k, v in values.items() if not k.startswith("roll_stiffness_")},
    )
    assert design.roll_steer_rear == pytest.approx(0.12)
    expected = rd.evaluate(study.vehicle, design, "100 km/h")
    rows = _rows(shown["table"])
    assert len(rows) >= 10
    for name, value, _ in rows:
        assert float(value) == pytest.approx(_displayed(name, expected[name]), rel=6e-4), name
    check = rd.check(study, design)
    verdicts = [row[5] for row in _rows(shown["requirements"])]
    assert verdicts == ["pass" if r.passed else "FAIL" for r in check.rows]
    assert "FAIL" in verdicts and "pass" in verdicts  # the rows do turn
    status = _printed(outputs[3])["status"]
    assert status.startswith("wrote ") and status.endswith("car.toml")
    vehicle, written = rd.load(tmp_path / "car.toml")
    assert written.roll_stiffness_front == pytest.approx(design.roll_stiffness_front, rel=1e-12)
    assert written.roll_steer_rear == pytest.approx(design.roll_steer_rear, rel=1e-12)


def test_a_car_s_explorer_draws_its_figures_and_reads_the_car_where_it_says(tmp_path):
    cells = [
        f"import json\nimport rolldesign as rd\nvehicle, design = rd.load({str(SEDAN)!r})\n"
        "ex = rd.explore(vehicle, design, speed='80 km/h', lateral_acceleration='0.3 g', throttle=0.0)\nex",
        "ex.sliders['camber_rate_front'].value = 1.0\nex.redraw()\n"
        "print(json.dumps({'values': ex.values, 'table': ex.table.value, 'figures': len(ex.figures.outputs)}))",
    ]
    outputs = _run(cells, tmp_path)
    shown = _printed(outputs[1])
    assert shown["figures"] == 3
    vehicle, design = rd.load(SEDAN)
    expected = rd.evaluate(vehicle, design.replace(**shown["values"]), "80 km/h", lateral_acceleration="0.3 g")
    for name, value, _ in _rows(shown["table"]):
        assert float(value) == pytest.approx(_displayed(name, expected[name]), rel=6e-4), name
    assert "V = 80 km/h, a_y = 0.3 g" in shown["table"]
