"""Ctrl-C around CasADi calls: hold SIGINT while CasADi runs and raise `KeyboardInterrupt` after.

CasADi checks for interrupts inside its C++ code and turns one into a failed solve (IPOPT:
"NonIpopt_Exception_Thrown") or drops it, so a Ctrl-C that lands in a solve or in building a
large Function would be lost and the program would carry on.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

try:  # the C functions under `signal` (without its enum conversions: ~1 us a call instead of ~8 us)
    import _signal as _raw_signal
except ImportError:  # pragma: no cover - another Python implementation
    _raw_signal = signal


@contextmanager
def deferred_interrupt() -> Iterator[None]:
    """Hold Ctrl-C (SIGINT) during a CasADi call (a solve, a build) and raise `KeyboardInterrupt` right after it.

    CasADi turns a `KeyboardInterrupt` inside IPOPT into a failed solve ("NonIpopt_Exception_Thrown",
    with a warning on stderr), so a multi-start would carry on with the next start and Ctrl-C would
    never stop it. A solve takes milliseconds; the interrupt is honoured when it returns. Outside the
    main thread, or when SIGINT is not Python's default handler, nothing changes.
    """
    if threading.current_thread() is not threading.main_thread() or (
        _raw_signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        yield
        return
    received: list[int] = []
    _raw_signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        _raw_signal.signal(signal.SIGINT, signal.default_int_handler)
    if received:
        raise KeyboardInterrupt
