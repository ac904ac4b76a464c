"""Worker processes for the batch commands (``grade``, ``sheet`` and ``export`` with
``--jobs``): one rule for how a pool is started and ended, and how its workers treat Ctrl-C.

The pool's processes are forked where the platform can (and no other thread runs, which a
fork would not carry over), else spawned; either way a worker ignores SIGINT, which is the
parent's to handle: a worker that died of it could hold a lock of the pool's queues, and its
traceback would reach the terminal. Results never depend on the number of workers."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from cgtutor.errors import CgtutorError

__all__ = ["AUTO_JOBS", "cpu_jobs", "ignore_sigint", "start_pool"]

#: ``--jobs 0`` means one worker per CPU.
AUTO_JOBS = 0


def cpu_jobs(n: int) -> int:
    """The number of workers ``--jobs n`` asks for (``0``: one per CPU)."""
    return max(1, os.cpu_count() or 1) if n == AUTO_JOBS else n


def ignore_sigint() -> None:
    """For a worker's initializer: Ctrl-C is the parent's to handle."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def can_fork() -> bool:
    """True where the workers can be forked (they then share the parent's state as it is,
    unpickled): a platform with ``fork`` and no other thread running."""
    import multiprocessing as mp
    import threading

    return "fork" in mp.get_all_start_methods() and threading.active_count() == 1


@contextmanager
def start_pool(
    jobs: int, initializer: Callable[..., None], initargs: tuple[Any, ...]
) -> Iterator[Any]:
    """A pool of ``jobs`` workers (ended with ``terminate`` on leaving the block, as ``with
    Pool`` does), started with SIGINT blocked so that no worker can get a Ctrl-C before it
    ignores it (``initializer`` calls :func:`ignore_sigint`); a Ctrl-C meanwhile reaches the
    parent once the pool is in the block, which ends it and exits cleanly."""
    import gc
    import multiprocessing as mp
    import signal
    import sys

    ctx = mp.get_context("fork" if can_fork() else "spawn")
    for stream in (sys.stdout, sys.stderr):  # a forked worker flushes its copies on exit:
        try:  # what this process had not written yet would be written twice
            stream.flush()
        except (AttributeError, OSError, ValueError):
            pass
    # Python's advice for a fork without exec (gc.freeze): what this process holds is left
    # out of the workers' collections, which would otherwise walk all of it (and copy every
    # page they touch); this process unfreezes once they are forked
    freeze = ctx.get_start_method() == "fork"
    block = hasattr(signal, "pthread_sigmask")
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT}) if block else set()
    if freeze:
        gc.freeze()
    try:
        pool = ctx.Pool(jobs, initializer=initializer, initargs=initargs)
    except OSError as e:
        if block:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
        from cgtutor.fsutil import os_reason_de

        raise CgtutorError(f"cannot start {jobs} worker processes: {e.strerror or e}").with_german(
            f"{jobs} Arbeitsprozesse lassen sich nicht starten: {os_reason_de(e)}"
        ) from None
    finally:
        if freeze:
            gc.unfreeze()
    try:
        if block:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
        yield pool
    finally:
        pool.terminate()
