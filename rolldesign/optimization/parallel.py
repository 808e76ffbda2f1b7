"""Parallel work of the optimiser: process pools and executors, chunks of work, Ctrl-C.

Parallel work goes to processes, never threads (CasADi solvers are not thread-safe to share): any
`concurrent.futures.Executor` whose workers are processes -- a `ProcessPoolExecutor`, or e.g.
``dask.distributed.Client(...).get_executor()`` on a cluster.
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Iterator
from concurrent.futures import Executor, as_completed
from contextlib import contextmanager

import numpy as np

from ..errors import InputError
from ..params import whole_number


def in_chunks(executor: Executor, task, common, items: list, workers: int, done=None) -> list:
    """``task(common, chunk)`` over contiguous chunks of ``items`` on ``executor`` (two chunks per worker);
    the results concatenated in the order of ``items``. Pending chunks are cancelled on an error or Ctrl-C.
    ``done(n)``, if given, is called as each chunk of ``n`` items finishes (a progress bar)."""
    count = min(len(items), 2 * max(1, workers))
    bounds = np.linspace(0, len(items), count + 1).round().astype(int)
    futures = [executor.submit(task, common, items[a:b]) for a, b in zip(bounds[:-1], bounds[1:])]
    sizes = {future: int(b - a) for future, a, b in zip(futures, bounds[:-1], bounds[1:])}
    try:
        if done is not None:
            for future in as_completed(futures):
                future.result()  # an error stops here
                done(sizes[future])
        return [value for future in futures for value in future.result()]
    except BaseException:
        for future in futures:
            future.cancel()
        raise


def check_parallel(workers: object, executor: object) -> None:
    whole_number(workers, "workers", 1)
    if executor is not None and not isinstance(executor, Executor):
        raise InputError(f"executor = {executor!r}: expected a concurrent.futures.Executor (process-based) or None")


def size_of(executor: Executor, workers: int) -> int:
    """How many workers ``executor`` has: ``workers`` when given (> 1), else what it says, else the cores."""
    return workers if workers > 1 else getattr(executor, "_max_workers", None) or os.cpu_count() or 1


@contextmanager
def process_pool(workers: int) -> Iterator[Executor]:
    """A new pool of ``workers`` spawned processes for one call.

    Its workers ignore SIGINT, so Ctrl-C reaches only this process. It then cancels what is pending
    and sets a stop event that the workers check between starts, so they return within one solve,
    and re-raises once they have (terminating them instead can hang multiprocessing at exit).
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    context = multiprocessing.get_context("spawn")  # CasADi objects are not fork-safe to share
    stop = context.Event()
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_init_worker, initargs=(stop,))
    try:
        _spawn_ignoring_interrupts(pool, workers)
        yield pool
    except BaseException:
        stop.set()
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown()


#: In a worker of `process_pool`: set when the parent was interrupted.
_STOP = None


def _init_worker(stop) -> None:
    global _STOP
    _STOP = stop
    _ignore_interrupts()


def _ignore_interrupts() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _spawn_ignoring_interrupts(pool: Executor, workers: int) -> None:
    """Start the pool's processes now, with SIGINT ignored: an ignored signal stays ignored across
    exec, so a Ctrl-C while they import (about a second) does not print their tracebacks."""
    if threading.current_thread() is not threading.main_thread():
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        for _ in range(workers):  # a spawn pool starts one process per submit while none is idle
            pool.submit(_ignore_interrupts)
    finally:
        signal.signal(signal.SIGINT, previous)


def stopped() -> bool:
    """In a worker of `process_pool`: True once the parent was interrupted (its answer is not wanted)."""
    return _STOP is not None and _STOP.is_set()
