"""Figures that tell the truth: no title leaves its figure, the root locus shows the dominant poles,
every figure names the operating point it shows, multi-case figures name the case."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import DEFAULT_STUDY, SEDAN_TYRES, STUDIES

import rolldesign as rd
from rolldesign.analysis import transient
from rolldesign.plots import (
    bode_figure,
    carpet_figure,
    design_change_figure,
    modes_over_speed_figure,
    root_locus_figure,
    step_figure,
    sweep_figure,
)
from rolldesign.plots.transient import locus_window, modes_over_speed


def _titles(fig) -> list:
    texts = [fig._suptitle] + [t for ax in fig.axes for t in (ax.title, ax._left_title, ax._right_title)]
    return [t for t in texts if t is not None and t.get_visible() and t.get_text()]


def _assert_titles_inside(fig) -> list[str]:
    fig.draw_without_rendering()
    renderer = fig._get_renderer()  # (also for a Figure made without pyplot)
    frame = fig.bbox
    titles = _titles(fig)
    assert titles
    for text in titles:
        box = text.get_window_extent(renderer)
        assert frame.x0 - 0.5 <= box.x0 and box.x1 <= frame.x1 + 0.5, text.get_text()
        assert frame.y0 - 0.5 <= box.y0 and box.y1 <= frame.y1 + 0.5, text.get_text()
    return [" ".join(t.get_text().split()) for t in titles]


def test_every_title_of_the_response_figures_lies_inside_its_figure_and_names_the_point(sedan):
    vehicle, design = sedan
    step = _assert_titles_inside(step_figure(vehicle, design, 100 / 3.6, lateral_acceleration=0.3 * 9.80665))
    assert "100 km/h" in step[0] and "a_y = 0.3 g" in step[0]
    assert "100 km/h" in _assert_titles_inside(bode_figure(vehicle, design, 100 / 3.6))[0]
    over = modes_over_speed(vehicle, design)
    assert "a_y = 0" in _assert_titles_inside(root_locus_figure(vehicle, design, over_speed=over))[0]
    assert "a_y = 0" in _assert_titles_inside(modes_over_speed_figure(vehicle, design, over_speed=over))[0]


def test_every_title_of_the_analysis_figures_lies_inside_its_figure(sedan):
    vehicle, design = sedan
    s = rd.sensitivity(vehicle, design, "100 km/h", metrics=["understeer_gradient", "roll_gradient", "damping_ratio"])
    assert "100 km/h, a_y = 0 g" in _assert_titles_inside(s.figure())[0]
    grid = {"roll_steer_rear": np.linspace(-0.1, 0.15, 5), "camber_rate_front": np.linspace(0.0, 1.0, 4)}
    w = rd.sweep(
        vehicle, design, "80 km/h", grid, metrics=["understeer_gradient", "damping_ratio"], lateral_acceleration="0.2 g"
    )
    assert (
        "80 km/h, a_y = 0.2 g" in _assert_titles_inside(carpet_figure(w, ["understeer_gradient", "damping_ratio"]))[0]
    )
    line = rd.sweep(vehicle, design, "80 km/h", {"roll_steer_rear": [0.0, 0.1, 0.2]}, metrics=["understeer_gradient"])
    assert "80 km/h, a_y = 0 g" in _assert_titles_inside(sweep_figure(line, ["understeer_gradient"]))[0]
    tyred = rd.load(SEDAN_TYRES)
    assert "100 km/h" in _assert_titles_inside(rd.handling_diagram(*tyred, "100 km/h").figure())[0]
    study = rd.load_study(DEFAULT_STUDY)
    _assert_titles_inside(design_change_figure(study, rd.optimize(study)))


def test_root_locus_zooms_on_the_dominant_poles_and_counts_the_ones_it_leaves_out(sedan):
    vehicle, design = sedan
    over = modes_over_speed(vehicle, design)
    fig = root_locus_figure(vehicle, design, over_speed=over)
    ax = fig.axes[0]
    left, right = ax.get_xlim()
    locus = transient.locus_of(vehicle, design, over[0])
    poles = np.concatenate([locus.yaw.ravel(), locus.roll.ravel()])
    # the 3-DOF yaw and roll poles above 40 km/h (where handling is judged) are all in view...
    fast = locus.speeds * 3.6 >= 40
    shown = np.concatenate([locus.yaw[fast].ravel(), locus.roll[fast].ravel()])
    assert left <= shown.real.min() and shown.real.max() <= right
    # ... and fill a good part of the window, no longer squeezed by the -200 1/s real pole at 5 km/h
    assert poles.real.min() < 2 * left and shown.real.min() < 0.5 * left
    # the window is 1.5 x the reach of the complex poles (docs/exploration.md R1)
    complex_ = poles[np.abs(poles.imag) > 1e-9]
    two_dof = locus.two_dof.ravel()
    reach = max(np.abs(complex_.real).max(), np.abs(two_dof[np.abs(two_dof.imag) > 1e-9].real).max(),
                np.abs(np.concatenate([poles, two_dof]).imag).max())  # fmt: skip
    assert left == pytest.approx(-1.5 * reach)
    assert locus_window(np.concatenate([poles, two_dof])) == pytest.approx(1.5 * reach)
    note = [t.get_text() for t in ax.texts if "further left" in t.get_text()]
    assert len(note) == 1 and note[0].startswith(f"◀ {int((poles.real < left).sum())} fast real 3-DOF poles")


def test_a_multi_case_design_change_names_the_case_of_every_requirement():
    study = rd.load_study(STUDIES / "laden_and_driver.toml")
    result = rd.optimize(study)
    fig = design_change_figure(study, result)
    rows = [t.get_text() for t in fig.axes[1].get_yticklabels()]
    cases = {c.case for c in result.constraints if c.case} | {t.case for t in result.targets if t.case}
    assert len(cases) >= 2
    labelled = [r for r in rows if "[case " in r]
    assert len(labelled) == len(rows) and len(set(labelled)) == len(labelled)  # no row twice
    for case in cases:
        assert any(f"[case {case}]" in r for r in rows)
    _assert_titles_inside(fig)
