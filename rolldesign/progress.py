"""Progress bars for long work (sweeps, multi-start, Pareto fronts, batches of studies): tqdm on stderr.

`tqdm.auto` draws a widget in a notebook (where ipywidgets is installed) and a text bar on a terminal.
By default a bar is drawn only where someone watches: it stays quiet when stderr is not a terminal
(a pipe, a log file, the tests), so redirected output holds no bar.
"""

from __future__ import annotations

from collections.abc import Callable


def progress_bar(total: int, description: str, show: bool | None = None):
    """A tqdm bar of ``total`` steps (a context manager; ``bar.update(n)`` after ``n`` more).

    Parameters
    ----------
    total
        Number of steps.
    description
        The bar's label (``"starts"``, ``"sweep"``).
    show
        True: always draw it; False: never; None: in a notebook, or where stderr is a terminal.
    """
    if show is False:
        return _NoBar(total)  # (a solve of one start need not import or build a tqdm bar: issue 17)
    import sys

    from tqdm.auto import tqdm

    if show is None:
        disable = None if tqdm.__module__ != "tqdm.notebook" else False  # None: tqdm's "not a terminal"
    else:
        disable = not show
    return tqdm(total=total, desc=description, disable=disable, file=sys.stderr, leave=False, dynamic_ncols=True)


class _NoBar:
    """What `progress_bar` gives when nothing is to be drawn: counts, draws nothing."""

    def __init__(self, total: int):
        self.total, self.n = total, 0

    def update(self, n: int = 1) -> None:
        self.n += n

    def close(self) -> None:
        pass

    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *exc) -> None:
        pass


def counter(bar) -> Callable[[int, int], None]:
    """A ``progress(done, total)`` callback that moves ``bar`` to ``done``."""

    def update(done: int, total: int) -> None:
        bar.update(done - bar.n)

    return update
