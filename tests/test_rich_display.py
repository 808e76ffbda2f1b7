"""What results show in a notebook: `_repr_html_` tables in display units with the flags, short reprs,
and the pandas / xarray views, each checked against an independent evaluation."""

from __future__ import annotations

import csv
import json
import math
import pickle
import re
import sys

import numpy as np
import pytest
from conftest import oversteering_textbook_car

import rolldesign as rd
from rolldesign.rich_display import MissingExtraError, html_table

G = 9.80665
DEG_PER_G = 180 / math.pi * G  # rad per m/s^2 -> deg/g


def _cell(html: str, row: str, column: int = 1) -> str:
    """The text of cell ``column`` of the table row whose first cell is ``row``."""
    match = re.search(rf"<tr><td>{re.escape(row)}</td>(.*?)</tr>", html)
    assert match, row
    return re.findall(r"<td[^>]*>(.*?)</td>", match.group(1))[column - 1]


def test_metrics_stay_a_dict_and_show_a_table_in_display_units(sedan):
    m = rd.evaluate(*sedan, "100 km/h", lateral_acceleration="0.5 g")
    assert isinstance(m, dict) and dict(m) == m and json.loads(json.dumps(m)) == dict(m)
    again = pickle.loads(pickle.dumps(m))
    assert again == m and again.speed == pytest.approx(100 / 3.6) and again.lateral_acceleration == 0.5 * G
    html = m._repr_html_()
    assert float(_cell(html, "understeer_gradient")) == pytest.approx(m["understeer_gradient"] * DEG_PER_G, rel=1e-3)
    assert _cell(html, "understeer_gradient", 2) == "deg/g"
    assert float(_cell(html, "yaw_natural_frequency")) == pytest.approx(
        m["yaw_natural_frequency"] / (2 * math.pi), rel=1e-3
    )
    assert _cell(html, "directionally_stable") == "yes" and "V = 100 km/h, a_y = 0.5 g" in html
    text = repr(m)
    assert len(text) < 300 and "understeer_gradient 1.899 deg/g" in text and "\n" not in text


def test_a_false_flag_is_shown_where_the_metrics_it_covers_are_undefined():
    vehicle, design = oversteering_textbook_car()
    m = rd.evaluate(vehicle, design, 45.0)
    assert m["oscillatory_yaw_mode"] == 0.0 and m["above_critical_speed"] == 1.0
    html = m._repr_html_()
    assert _cell(html, "oscillatory_yaw_mode") == "no: undefined"
    assert _cell(html, "above_critical_speed") == "yes: warning"
    assert _cell(html, "oversteering") == "yes" and _cell(html, "understeering") == "no"
    assert _cell(html, "damping_ratio") == "undefined"
    assert "oscillatory_yaw_mode = 0" in repr(m) and "above_critical_speed = 1" in repr(m)


def test_bulk_metrics_to_pandas_has_one_row_a_design_with_its_inputs(sedan):
    vehicle, design = sedan
    fronts, rears = np.linspace(3e4, 9e4, 4), np.linspace(0.0, 0.2, 3)
    many = design.replace(roll_stiffness_front=fronts[:, None], roll_centre_height_rear=rears)
    m = rd.evaluate(vehicle, many, "80 km/h", metrics=["understeer_gradient", "roll_gradient"])
    frame = m.to_pandas()
    assert len(frame) == 12 and frame.attrs["units"]["roll_stiffness_front"] == "N*m/rad"
    for _, row in frame.sample(4, random_state=0).iterrows():
        one = design.replace(
            roll_stiffness_front=row.roll_stiffness_front, roll_centre_height_rear=row.roll_centre_height_rear
        )
        single = rd.evaluate(vehicle, one, "80 km/h")
        assert row.understeer_gradient == pytest.approx(single["understeer_gradient"], rel=1e-13)
        assert row.roll_gradient == pytest.approx(single["roll_gradient"], rel=1e-13)
    assert "arrays of shape (4, 3)" in repr(m) and "<td>roll_gradient</td>" in m._repr_html_()
    single = rd.evaluate(vehicle, design, "80 km/h").to_pandas()
    assert len(single) == 1 and single["roll_gradient"][0] == rd.evaluate(vehicle, design, 80 / 3.6)["roll_gradient"]


def test_sweep_to_xarray_labels_every_dimension_and_equals_pointwise_evaluate(sedan, tmp_path):
    vehicle, design = sedan
    grid = {"roll_steer_rear": np.linspace(-0.1, 0.15, 4), "camber_rate_front": np.linspace(0.0, 1.0, 3)}
    w = rd.sweep(vehicle, design, "100 km/h", grid, metrics=["understeer_gradient", "yaw_damping_ratio"])
    ds = w.to_xarray()
    assert ds.understeer_gradient.dims == ("roll_steer_rear", "camber_rate_front")
    assert ds.roll_steer_rear.attrs["units"] == "rad/rad" and ds.understeer_gradient.attrs["display_units"] == "deg/g"
    assert ds.attrs["speed"] == pytest.approx(100 / 3.6)
    point = ds.sel(roll_steer_rear=grid["roll_steer_rear"][2], camber_rate_front=0.5)
    m = rd.evaluate(
        vehicle, design.replace(roll_steer_rear=grid["roll_steer_rear"][2], camber_rate_front=0.5), 100 / 3.6
    )
    assert float(point.understeer_gradient) == pytest.approx(m["understeer_gradient"], rel=1e-12)
    assert float(point.yaw_damping_ratio) == pytest.approx(m["yaw_damping_ratio"], rel=1e-9)
    frame = w.to_pandas()
    with open(w.to_csv(tmp_path / "sweep.csv"), newline="") as handle:
        rows = list(csv.reader(handle))[1:]
    assert len(frame) == len(rows) == 12
    assert [float(x) for x in rows[5][:-1]] == pytest.approx(frame.iloc[5, :-1].to_numpy(float), rel=1e-15)
    assert "roll_steer_rear (4) x camber_rate_front (3)" in repr(w) and "<td>roll_steer_rear</td>" in w._repr_html_()


def test_sensitivity_ranks_by_the_effect_over_the_range_and_keeps_the_elasticity(sedan):
    vehicle, design = sedan
    s = rd.sensitivity(vehicle, design, "100 km/h", metrics=["understeer_gradient"])
    ranked = s.ranked("understeer_gradient")
    assert ranked[0][0] == "design.roll_steer_rear"  # although its elasticity ranks it low (baseline 0.05)
    by_elasticity = [name for name, _, _ in s.ranked("understeer_gradient", by="elasticity")]
    assert by_elasticity.index("design.roll_steer_rear") >= 2
    # A' l is linear in the roll-steer rate (theory section 7), so the first-order effect over the
    # usual range (-0.5 to 0.5 rad/rad) is exactly the difference of two evaluations
    ends = [rd.evaluate(vehicle, design.replace(roll_steer_rear=x), "100 km/h") for x in (-0.5, 0.5)]
    exact = (ends[1]["understeer_gradient"] - ends[0]["understeer_gradient"]) * DEG_PER_G
    assert s.effect("understeer_gradient", "design.roll_steer_rear") == pytest.approx(exact, rel=1e-9)
    narrow = rd.sensitivity(vehicle, design, "100 km/h", ["understeer_gradient"], ranges={"roll_steer_rear": [0, 0.1]})
    assert narrow.effect("understeer_gradient", "design.roll_steer_rear") == pytest.approx(exact / 10, rel=1e-9)
    assert narrow.ranked("understeer_gradient")[0][0] != "design.roll_steer_rear"
    frame = s.to_pandas().set_index(["metric", "parameter"])
    row = frame.loc[("understeer_gradient", "design.roll_steer_rear")]
    assert row.elasticity == pytest.approx(row.derivative * design.roll_steer_rear / s.metric_values[0], rel=1e-12)
    assert (row.low, row.high) == (-0.5, 0.5)
    assert "effect over range" in s.table("understeer_gradient") and "elasticity" in s._repr_html_()
    with pytest.raises(rd.InputError, match="ranges: 'roll_stear_rear' is not a Vehicle or Design field"):
        rd.sensitivity(vehicle, design, 20.0, ["roll_gradient"], ranges={"roll_stear_rear": [0, 1]})


def test_handling_diagram_to_pandas_equals_its_rows():
    vehicle, design = rd.load("rolldesign/examples/sedan_tyres.toml")
    diagram = rd.handling_diagram(vehicle, design, "100 km/h", points=7)
    frame = diagram.to_pandas()
    assert frame.to_dict("records") == diagram.rows()
    assert (
        "front axle saturates first" in repr(diagram) and "<td>lateral acceleration limit</td>" in diagram._repr_html_()
    )


def test_result_and_pareto_front_tables(sedan):
    vehicle, design = sedan
    study = rd.Study(
        vehicle,
        design,
        (rd.Variable("roll_stiffness_split", 0.45, 0.75), rd.Variable("roll_steer_rear", -0.2, 0.2)),
        (rd.Target("understeer_gradient", "2.2 deg/g"),),
        constraints=(rd.Constraint("roll_gradient", max="5 deg/g"),),
    )
    result = rd.optimize(study)
    assert result.success
    frame = result.to_pandas()
    assert list(frame["kind"]) == ["target", "constraint", "variable", "variable"]
    assert frame["after"][0] == pytest.approx(result.targets[0].achieved)
    metrics = result.to_pandas("metrics")
    assert metrics.loc["understeer_gradient", "after"] == pytest.approx(
        rd.evaluate(*result.car, result.metrics_point.speed)["understeer_gradient"], rel=1e-12
    )
    html = result._repr_html_()
    assert "SOLVED" in html and _cell(html, "roll_gradient", 8) == "pass"
    assert len(repr(result)) < 300 and "targets 1/1 pass" in repr(result)
    with pytest.raises(rd.InputError, match="table = 'cars'"):
        result.to_pandas("cars")
    front = rd.pareto(
        study.replace(constraints=()),
        rd.Objective(metric="understeer_gradient", sense="maximize"),
        rd.Objective(metric="roll_gradient", sense="minimize"),
        points=3,
        progress=False,
    )
    table = front.to_pandas()
    assert len(table) == 3 and list(table.columns[:3]) == ["understeer_gradient", "roll_gradient", "success"]
    np.testing.assert_array_equal(table["understeer_gradient"], front.first)
    assert table["roll_steer_rear"].iloc[2] == front.results[2].design.roll_steer_rear
    assert len(repr(front)) < 300 and html_table.__name__ and "<td>FAIL</td>" not in front._repr_html_()


def test_a_missing_notebook_package_is_one_line_naming_the_extra(sedan, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    with pytest.raises(
        MissingExtraError,
        match=r"^Metrics.to_pandas needs pandas, which is not installed: pip install 'rolldesign\[notebook\]'$",
    ):
        rd.evaluate(*sedan, 20.0).to_pandas()
