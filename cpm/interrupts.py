"""Ctrl-C (SIGINT) and SIGTERM: a run stops at an MCS boundary and keeps what it computed.

:func:`install` (called once by ``cpm.cli.main``) gives both signals one handler:

* while a run loop is :func:`deferring` (``cpm.run.Runner.run``), the first signal is only
  recorded: the loop asks :func:`pending` before every MCS (or batch of quiet MCS) and
  stops there by raising :class:`RunInterrupted` with its ``RunResult``, so the caller
  writes summary.json (``"interrupted": true``), cells.csv and field.png; a second signal
  raises at once;
* while outputs are written (:func:`shielded`), signals are recorded and raised when the
  writing is done, so a second Ctrl-C cannot leave half a file;
* anywhere else (loading, compiling) the signal raises :class:`RunInterrupted` at once.

In a process forked from the installing one (a worker of a process pool) SIGINT is
ignored — the parent got the same Ctrl-C and stops its workers — and SIGTERM ends the
process at once (exit 143), without a traceback.

Without :func:`install` (library use) Python's own KeyboardInterrupt applies; the Runner
turns it into :class:`RunInterrupted` with the result reached so far.
"""
from __future__ import annotations

import os
import signal
import sys
from contextlib import contextmanager

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class RunInterrupted(KeyboardInterrupt):
    """A run (or the command around it) was stopped by a signal.  A KeyboardInterrupt, so
    ``except Exception`` in a steppable or a script does not swallow it.  ``result``: the
    ``cpm.run.RunResult`` reached (None when no MCS loop had started)."""

    def __init__(self, signum: int = signal.SIGINT, result=None):
        self.signum = int(signum)
        self.result = result
        super().__init__(f"interrupted by {self.name}")

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name

    @property
    def exit_code(self) -> int:
        """The shell's convention: 128 + the signal number (130 for SIGINT, 143 for SIGTERM)."""
        return 128 + self.signum


_installed_pid = None
_defer = 0          # nesting depth of deferring()
_shield = 0         # nesting depth of shielded()
_pending = None     # the signal recorded while deferring or shielded


def _handler(signum, frame):
    global _pending
    if os.getpid() != _installed_pid:          # a forked worker
        if signum == signal.SIGINT:
            return
        os._exit(128 + signum)
    if _shield:
        if _pending is None:
            _pending = signum
        return
    if _defer and _pending is None:
        _pending = signum
        name = signal.Signals(signum).name
        sys.stderr.write(f"\n{name}: stopping after this MCS and writing the outputs "
                         f"(send it again to stop at once)\n")
        sys.stderr.flush()
        return
    raise RunInterrupted(signum)


def install():
    """Install the handler for SIGINT and SIGTERM (main thread only).  Returns the previous
    handlers, for :func:`restore` (None when not installed: not the main thread)."""
    global _installed_pid
    try:
        previous = {s: signal.getsignal(s) for s in SIGNALS}
        for s in SIGNALS:
            signal.signal(s, _handler)
    except ValueError:                          # not the main thread
        return None
    _installed_pid = os.getpid()
    clear()
    return previous


def restore(previous) -> None:
    """Put back the handlers :func:`install` replaced (``cpm.cli.main`` called in-process)."""
    global _installed_pid
    if not previous:
        return
    for s, h in previous.items():
        signal.signal(s, h if h is not None else signal.SIG_DFL)
    _installed_pid = None


def installed() -> bool:
    return _installed_pid == os.getpid()


def pending():
    """The signal number recorded while deferring, else None."""
    return _pending


def clear() -> None:
    global _pending
    _pending = None


@contextmanager
def deferring():
    """Record the first signal instead of raising it (the run loop polls :func:`pending`)."""
    global _defer
    _defer += 1
    try:
        yield
    finally:
        _defer -= 1


@contextmanager
def shielded():
    """Record every signal while the block runs (writing outputs); a signal that arrived
    during the block (and none before it) is raised when the block ends."""
    global _shield
    before = _pending
    _shield += 1
    try:
        yield
    finally:
        _shield -= 1
    if before is None and _pending is not None and installed():
        raise RunInterrupted(_pending)


def stop_children() -> int:
    """Terminate this process's multiprocessing children (the workers of a process pool), so a
    command stopped by a signal does not wait for the runs in flight; returns how many."""
    import multiprocessing
    n = 0
    for child in multiprocessing.active_children():
        child.terminate()
        n += 1
    for child in multiprocessing.active_children():
        child.join(timeout=5)
    return n
