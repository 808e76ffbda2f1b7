"""Beyond one machine: multi-start, many studies and a bulk sweep through a dask.distributed executor.

A `LocalCluster` of two worker processes stands in for a cluster: the same `Client.get_executor()`
that a scheduler on other machines hands out. The answers must be those of the serial runs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import DEFAULT_STUDY

import rolldesign as rd
from rolldesign.analysis.distributed_sweep import point, scatter_sweep
from rolldesign.analysis.parameter_sweep import sweep
from rolldesign.optimization import Target, load_study, optimize, optimize_many

distributed = pytest.importorskip(
    "distributed", reason="dask.distributed is not installed (pip install -e '.[dev]' brings it)"
)


@pytest.fixture(scope="module")
def executor():
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield client.get_executor()


def test_multistart_and_many_studies_on_a_dask_cluster_give_the_serial_answers(executor):
    study = load_study(DEFAULT_STUDY)
    serial = optimize(study, starts=4, seed=2)
    remote = optimize(study, starts=4, seed=2, executor=executor, workers=2)
    assert remote.success and serial.success
    assert remote.objective == serial.objective and remote.design == serial.design
    assert remote.starts_reached == serial.starts_reached
    studies = [study.replace(targets=(Target("understeer_gradient", f"{u} deg/g"), *study.targets[1:])) for u in (2, 3)]
    many = optimize_many(studies, executor=executor, workers=2)
    for one, result in zip(studies, many):
        alone = optimize(one)
        assert result.objective == alone.objective and result.design == alone.design


def test_a_bulk_sweep_split_over_the_cluster_equals_the_sweep_here(executor, sedan):
    vehicle, design = sedan
    design = design.replace(roll_stiffness_rear=2e3)  # soft: with a soft front, statically unstable in roll
    grid = {
        "roll_stiffness_front": np.linspace(0.0, 9e4, 13),
        "roll_centre_height_rear": np.linspace(-0.05, 0.6, 11),  # roll centres above the CG: unstable
        "mass": np.linspace(1400, 1800, 7),  # a Vehicle field swept too
    }
    names = ["understeer_gradient", "roll_gradient", "critical_speed"]
    here = sweep(vehicle, design, 30.0, grid, metrics=names, lateral_acceleration="0.4 g")
    summary = scatter_sweep(executor, vehicle, design, 30.0, grid, names, "0.4 g", chunk=97)  # 11 ragged chunks
    assert summary.designs == 13 * 11 * 7
    assert summary.roll_stable == int(here.roll_stable.sum()) < summary.designs
    for name in names:
        values = here.metrics[name].reshape(-1)
        if np.isnan(values).all():
            assert math.isnan(summary.minimum[name]) and summary.argmin[name] == -1
            continue
        assert summary.minimum[name] == np.nanmin(values) and summary.maximum[name] == np.nanmax(values)
        assert summary.argmin[name] == int(np.nanargmin(values))
        where = point(grid, summary.argmax[name])
        assert list(where) == list(grid)
        cell = tuple(int(np.flatnonzero(grid[n] == v)[0]) for n, v in where.items())
        assert here.metrics[name][cell] == summary.maximum[name]
    # the same without an executor, and in chunks of one design
    assert repr(scatter_sweep(None, vehicle, design, 30.0, grid, names, "0.4 g", chunk=1)) == repr(summary)


def test_scatter_sweep_input_errors(sedan):
    vehicle, design = sedan
    with pytest.raises(rd.InputError, match="chunk = 0: expected a whole number"):
        scatter_sweep(None, vehicle, design, 30.0, {"roll_stiffness_front": [1e4]}, chunk=0)
    with pytest.raises(rd.InputError, match="'roll_stifness_front' is not a Vehicle or Design field"):
        scatter_sweep(None, vehicle, design, 30.0, {"roll_stifness_front": [1e4]})
    with pytest.raises(rd.InputError, match="expected a concurrent.futures.Executor"):
        scatter_sweep("pool", vehicle, design, 30.0, {"roll_stiffness_front": [1e4]})
    with pytest.raises(rd.InputError, match="index = 5: expected 0 <= index < 2"):
        point({"roll_stiffness_front": [1e4, 2e4]}, 5)
