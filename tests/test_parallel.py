"""Multi-start and many studies on an executor: any `concurrent.futures.Executor`, same answers."""

from __future__ import annotations

import multiprocessing
from concurrent.futures import Executor, Future, ProcessPoolExecutor

import pytest
from conftest import DEFAULT_STUDY

import rolldesign as rd
from rolldesign.optimization import Target, load_study, optimize, optimize_many

DEFAULT = DEFAULT_STUDY


class RecordingExecutor(Executor):
    """A minimal in-process Executor: runs each task at submit and records it (stands in for any other)."""

    def __init__(self):
        self.tasks = []

    def submit(self, fn, /, *args, **kwargs):
        self.tasks.append(args)
        future = Future()
        future.set_result(fn(*args, **kwargs))
        return future


@pytest.fixture(scope="module")
def pool():
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as executor:
        yield executor


def _same(a: rd.Result, b: rd.Result) -> None:
    assert a.success and b.success
    assert a.objective == b.objective and a.design == b.design
    assert a.starts == b.starts and a.starts_reached == b.starts_reached


def test_multistart_on_a_process_pool_gives_the_serial_answer(pool):
    study = load_study(DEFAULT)
    serial = optimize(study, starts=6, seed=3)
    _same(optimize(study, starts=6, seed=3, executor=pool), serial)
    _same(optimize(study, starts=6, seed=3, executor=pool), serial)  # warm workers: their solvers are reused


def test_any_executor_is_accepted_and_gets_two_chunks_per_worker():
    study = load_study(DEFAULT)
    executor = RecordingExecutor()
    result = optimize(study, starts=9, seed=4, executor=executor, workers=3)
    _same(result, optimize(study, starts=9, seed=4))
    sizes = [len(points) for _, points in executor.tasks]
    assert len(sizes) == 6 and sum(sizes) == 9 and max(sizes) - min(sizes) <= 1


def test_optimize_many_equals_one_at_a_time(pool):
    base = load_study(DEFAULT)
    studies = [
        base.replace(targets=(Target("understeer_gradient", f"{u} deg/g"), *base.targets[1:])) for u in (2.0, 2.5, 3.0)
    ]
    one_by_one = [optimize(s) for s in studies]
    for results in (optimize_many(studies, executor=pool), optimize_many(studies, executor=RecordingExecutor())):
        assert len(results) == 3
        for got, want in zip(results, one_by_one):
            _same(got, want)
    achieved = [r.targets[0].achieved for r in one_by_one]
    assert achieved == sorted(achieved)  # the targets were really different studies
    with pytest.raises(rd.InputError, match="workers = 0"):
        optimize_many(studies, workers=0)
