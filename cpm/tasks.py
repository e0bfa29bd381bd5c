"""One resumable task runner: keyed tasks on an executor, every result kept on disk under its key.

    from cpm.tasks import Task, JsonDir, run_tasks, process_pool
    ex = process_pool(2)
    results = run_tasks([Task("a", f, (1,)), Task("b", f, (2,))], ex, store=JsonDir("out/cache"))
    results["a"]                                   # f(1), computed now or read back from out/cache/a.json

Invariants (what callers rely on):

* A key names its result.  A task whose key the store already holds is not run again (a cache
  hit), so a key must contain everything its result depends on (settings, seeds, inputs).
* A result is written to the store (a flushed and fsync'ed journal line, or a temp file moved into
  place with ``os.replace``) before it counts as done.  A run killed at any moment, SIGKILL
  included, loses only the tasks in flight; run again with the same tasks it returns exactly the
  results of an uninterrupted run, provided each task is a deterministic function of its
  arguments.  Every result, fresh or cached, is returned as the store reads it back (encoded and
  decoded once), so fresh and cached results cannot differ.
* At most ``window`` tasks are submitted ahead of their results (default :func:`default_window`:
  1 in this process, 2 per worker process or dask worker thread, so workers never idle while a
  result is recorded); a kill loses at most that many and memory stays bounded.
* Tasks are submitted in the order given (put the most expensive first so a batch does not end on
  one long task); results are keyed, so the order of completion changes nothing.
* Tasks known before the batch that needs them (the next generation's random genomes of a GA) can
  fill a batch's tail: :class:`Ahead` holds them; ``run_tasks(..., ahead=A)`` submits them once its
  own tasks are all submitted and the window has room, returns when its own tasks are done (the
  ahead ones run on), and a later call with the same ``A`` takes over those of its tasks that ``A``
  holds, finished or in flight.  Their results are stored by the call whose tasks they are, so the
  results, the store and what a kill loses are those of running each batch alone.

Executors: any ``concurrent.futures.Executor``: :class:`InlineExecutor` (runs each task when it is
submitted, in this process), :func:`process_pool` (worker processes, forked where the platform
allows so they start with the parent's loaded modules), or a ``dask.distributed`` cluster through
:func:`dask_executor` (``Client.get_executor()``).  This module knows nothing of what the tasks
compute; the functions and arguments must pickle for the process and dask executors.
"""
from __future__ import annotations

import json
import math
import multiprocessing
import os
import re
import sys
import time
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Optional

__all__ = ["Task", "Tally", "StoreError", "JsonDir", "Journal", "MemoryStore", "InlineExecutor", "Ahead", "run_tasks",
           "default_window", "process_pool", "dask_executor", "stderr_progress", "atomic_write"]


class StoreError(ValueError):
    """A result store on disk that cannot be read (the message names the file, the line where there
    is one, what is wrong and what to do)."""


@dataclass(frozen=True)
class Task:
    """``fn(*args)``, whose result is stored under ``key`` (a non-empty string)."""
    key: str
    fn: Callable
    args: tuple = ()


@dataclass
class Tally:
    """Progress of one :func:`run_tasks` call (``done`` counts cached results too)."""
    total: int
    cached: int = 0
    done: int = 0
    in_flight: int = 0
    started: float = field(default_factory=time.perf_counter)

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.started

    @property
    def rate(self) -> float:
        """Tasks computed (not cached) per second of this call."""
        el = self.elapsed
        return (self.done - self.cached) / el if el > 0 else float("nan")

    @property
    def eta(self) -> float:
        """Seconds left at the current rate (NaN before the first computed result)."""
        r = self.rate
        return (self.total - self.done) / r if r and r > 0 and math.isfinite(r) else float("nan")


def atomic_write(path: str, text: str) -> None:
    """Replace ``path`` by ``text`` so that a reader (or a kill at any moment) sees the old or the new
    file, never a part: fsync'ed temp file in the same folder, then ``os.replace``."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


# ---------------------------------------------------------------------- stores
def _identity(x):
    return x


class MemoryStore:
    """No disk: results live for one call (what a plain parallel map needs)."""

    def load(self) -> dict:
        return {}

    def put(self, key: str, value):
        return value

    def close(self):
        pass


_SAFE_KEY = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]*$")


class JsonDir:
    """One JSON file per key in ``folder`` (``<key>.json``; keys are file-name safe:
    letters, digits and ``. _ + -``).  ``encode(result) -> JSON value`` and ``decode(value) ->
    result`` convert results (default: results are JSON values already); ``decode`` raises
    ``ValueError`` for a value that is not a result, which is reported with the file's name."""

    def __init__(self, folder: str, encode: Callable = _identity, decode: Callable = _identity):
        self.folder = folder
        self.encode, self.decode = encode, decode

    def path(self, key: str) -> str:
        if not _SAFE_KEY.match(key):
            raise ValueError(f"task key {key!r} is not a safe file name (letters, digits, . _ + -)")
        return os.path.join(self.folder, key + ".json")

    def load(self) -> dict:
        out = {}
        if not os.path.isdir(self.folder):
            return out
        for name in sorted(os.listdir(self.folder)):
            if not name.endswith(".json"):
                continue                       # temp files of a killed writer, other files
            path = os.path.join(self.folder, name)
            try:
                with open(path, "rb") as f:
                    data = f.read()
                value = self.decode(json.loads(data.decode("utf-8")))
            except (UnicodeDecodeError, json.JSONDecodeError, ValueError, TypeError, KeyError) as e:
                what = "is empty" if not data else f"is not a cached result ({_short(e)})"
                raise StoreError(f"{path} {what}; results are written atomically, so the file was damaged "
                                 f"afterwards: delete it and its task is computed again") from None
            out[name[:-5]] = value
        return out

    def put(self, key: str, value):
        os.makedirs(self.folder, exist_ok=True)
        text = json.dumps(self.encode(value))
        atomic_write(self.path(key), text)
        return self.decode(json.loads(text))

    def close(self):
        pass


class Journal:
    """An append-only JSON-lines file, one ``{"key": ..., "result": ...}`` line per finished task.

    A kill can cut only the last line (it has no newline yet): that tail is dropped when the journal
    is opened, so the task it held is computed again.  Any other line that is not such a record is
    damage from outside and raises :class:`StoreError` with ``file:line``.  ``key_of(record)``
    (optional) gives the key of a record without ``"key"`` (a caller's older line format)."""

    def __init__(self, path: str, encode: Callable = _identity, decode: Callable = _identity,
                 key_of: Optional[Callable[[dict], Optional[str]]] = None):
        self.path = path
        self.encode, self.decode, self.key_of = encode, decode, key_of
        self._f = None

    def load(self) -> dict:
        out: dict = {}
        if not os.path.exists(self.path):
            return out
        with open(self.path, "rb") as f:
            data = f.read()
        end = data.rfind(b"\n") + 1            # bytes after the last newline: a line cut by a kill
        if end < len(data):
            with open(self.path, "r+b") as f:
                f.truncate(end)
        for n, raw in enumerate(data[:end].split(b"\n")[:-1], start=1):
            where = f"{self.path}:{n}"
            try:
                rec = json.loads(raw.decode("utf-8"))
            except (UnicodeDecodeError, json.JSONDecodeError) as e:
                raise StoreError(f"{where}: not a JSON record ({_short(e)}); delete this line and its task "
                                 f"is computed again") from None
            key = None
            if isinstance(rec, dict):
                key = rec.get("key")
                if key is None and self.key_of is not None:
                    try:
                        key = self.key_of(rec)
                    except (KeyError, TypeError, ValueError):
                        key = None
            if not isinstance(rec, dict) or not isinstance(key, str) or "result" not in rec:
                missing = "a result" if isinstance(rec, dict) and key is not None else "a key and a result"
                raise StoreError(f"{where}: a record without {missing}; delete this line and its task is "
                                 f"computed again")
            try:
                out[key] = self.decode(rec["result"])
            except (ValueError, TypeError, KeyError) as e:
                raise StoreError(f"{where}: the result of {key!r} is not valid ({_short(e)}); delete this line "
                                 f"and its task is computed again") from None
        return out

    def put(self, key: str, value):
        if self._f is None:
            d = os.path.dirname(os.path.abspath(self.path))
            os.makedirs(d, exist_ok=True)
            self._f = open(self.path, "a", encoding="utf-8")
        enc = self.encode(value)
        self._f.write(json.dumps({"key": key, "result": enc}) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())
        return self.decode(json.loads(json.dumps(enc)))

    def close(self):
        if self._f is not None:
            self._f.close()
            self._f = None


def _short(e: BaseException) -> str:
    s = str(e) or type(e).__name__
    return s if len(s) <= 120 else s[:117] + "..."


# ---------------------------------------------------------------------- executors
class InlineExecutor(Executor):
    """Runs each call when it is submitted, in this process (one worker, no pickling)."""

    def submit(self, fn, /, *args, **kwargs):
        f: Future = Future()
        try:
            f.set_result(fn(*args, **kwargs))
        except BaseException as e:          # delivered by f.result(), as a pool would
            f.set_exception(e)
        return f


def default_window(executor: Executor) -> int:
    """Tasks in flight at most: 1 inline, 2 per worker process, 2 per dask worker thread (at the
    time of the call), else 2 per core of this machine."""
    if isinstance(executor, InlineExecutor):
        return 1
    if isinstance(executor, ProcessPoolExecutor):
        return 2 * max(1, executor._max_workers)
    client = getattr(executor, "_client", None)          # dask.distributed's ClientExecutor
    if client is not None:
        try:
            return 2 * max(1, sum(client.nthreads().values()))
        except Exception:                                # pragma: no cover - a client without workers yet
            pass
    return 2 * max(1, os.cpu_count() or 1)


def process_pool(workers: int, initializer: Optional[Callable] = None) -> ProcessPoolExecutor:
    """``workers`` processes, forked where the platform has fork (they start with what this process
    has loaded, e.g. compiled kernels), else spawned (then ``initializer`` loads it)."""
    methods = multiprocessing.get_all_start_methods()
    ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    return ProcessPoolExecutor(max_workers=int(workers), mp_context=ctx, initializer=initializer)


def dask_executor(address: str):
    """(executor, closer) for a dask.distributed scheduler ``address``; ``local`` starts a
    LocalCluster of two single-threaded worker processes (dashboard on a free port).  The closer
    shuts the client and, for ``local``, the cluster.  Raises ImportError (with the install hint)
    where dask.distributed is missing."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ImportError("a dask scheduler needs dask.distributed, which is not installed: "
                          "pip install 'cpm-potts[dask]' (or pip install 'dask[distributed]')") from None
    if address == "local":
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)

        def closer():
            client.close()
            cluster.close()
        return client.get_executor(), closer
    client = Client(address)
    return client.get_executor(), client.close


# ---------------------------------------------------------------------- the runner
class Ahead:
    """Tasks of a later batch that may run in an earlier batch's tail (see the module doc).

    ``add(tasks)`` queues them (keys already held are ignored); ``run_tasks(..., ahead=self)``
    submits queued ones into free window slots after its own tasks, and takes over the tasks of its
    own that are queued (submitted as its own), in flight or finished here.  ``cancel()`` drops all
    (a finished batch sequence: call it in a ``finally``).  Nothing is stored here but futures: an
    ahead task's exception is raised by the call that takes it over, as if it had run there."""

    def __init__(self):
        self.queue: list = []                 # not submitted yet, in the order added
        self.futures: dict = {}               # key -> (future, task), submitted
        self._keys: set = set()

    def add(self, tasks: Iterable[Task]) -> None:
        for t in tasks:
            if t.key not in self._keys:
                self._keys.add(t.key)
                self.queue.append(t)

    def __len__(self) -> int:
        return len(self._keys)

    def take(self, key: str):
        """The future of ``key`` if it was submitted (then it is no longer held), else None (a queued
        one is dropped from the queue: the caller submits it itself)."""
        if key not in self._keys:
            return None
        self._keys.discard(key)
        if key in self.futures:
            return self.futures.pop(key)[0]
        self.queue = [t for t in self.queue if t.key != key]
        return None

    def in_flight(self) -> int:
        return sum(1 for f, _ in self.futures.values() if not f.done())

    def submit_next(self, executor: Executor) -> bool:
        if not self.queue:
            return False
        t = self.queue.pop(0)
        self.futures[t.key] = (executor.submit(t.fn, *t.args), t)
        return True

    def discard(self, stale: Callable[[str], bool]) -> None:
        """Drop (and cancel) the held tasks whose key ``stale(key)`` is true (no batch will ask for them)."""
        for k in [k for k in self._keys if stale(k)]:
            self._keys.discard(k)
            if k in self.futures:
                self.futures.pop(k)[0].cancel()
        self.queue = [t for t in self.queue if t.key in self._keys]

    def cancel(self) -> None:
        for f, _ in self.futures.values():
            f.cancel()
        self.queue, self.futures, self._keys = [], {}, set()


def run_tasks(tasks: Iterable[Task], executor: Optional[Executor] = None, *, store=None,
              window: Optional[int] = None, progress: Optional[Callable[[Tally], None]] = None,
              on_result: Optional[Callable[[Task, Any, bool], None]] = None,
              ahead: Optional[Ahead] = None) -> dict:
    """Run every task whose key ``store`` does not hold; {key: result} for all tasks, in task order.

    ``executor``: default :class:`InlineExecutor`.  ``store``: :class:`JsonDir`, :class:`Journal`
    or None (in memory).  ``window``: tasks in flight at most (default :func:`default_window`).
    ``on_result(task, result, cached)``: called once per task as its result is known (cached ones
    first, in task order; then in order of completion).  ``progress(tally)``: after the cached
    results are counted and after every computed one.  ``ahead``: an :class:`Ahead` whose tasks
    fill free window slots once these are all submitted, and whose tasks of this batch are taken
    over (a taken-over result is stored and reported like one computed here).  A task that raises
    cancels the tasks not started yet and the exception propagates; results stored until then
    stay stored."""
    tasks = list(tasks)
    keys = [t.key for t in tasks]
    if len(set(keys)) != len(keys):
        dup = sorted({k for k in keys if keys.count(k) > 1})
        raise ValueError(f"run_tasks: duplicate task key(s) {', '.join(map(repr, dup[:5]))}")
    store = MemoryStore() if store is None else store
    executor = InlineExecutor() if executor is None else executor
    window = default_window(executor) if window is None else max(1, int(window))
    results: dict = {}
    cached = store.load()
    tally = Tally(total=len(tasks))
    for t in tasks:
        if t.key in cached:
            results[t.key] = cached[t.key]
            tally.cached += 1
            tally.done += 1
            if on_result:
                on_result(t, results[t.key], True)
    if progress:
        progress(tally)
    todo = [t for t in tasks if t.key not in results]
    pending: dict = {}
    if ahead is not None:                    # this batch's tasks that ran (or run) ahead: take them over
        rest = []
        for t in todo:
            f = ahead.take(t.key)
            if f is None:
                rest.append(t)
            else:
                pending[f] = t
        todo = rest
    nxt = 0
    try:
        while nxt < len(todo) or pending:
            while nxt < len(todo) and len(pending) < window:
                t = todo[nxt]
                pending[executor.submit(t.fn, *t.args)] = t
                nxt += 1
                tally.in_flight = len(pending)
            if ahead is not None and nxt == len(todo):
                while ahead.queue and len(pending) + ahead.in_flight() < window:
                    ahead.submit_next(executor)
            # an ahead task finishing also frees a slot: wake for it too
            running = list(pending) + ([f for f, _ in ahead.futures.values() if not f.done()] if ahead else [])
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for f in finished:
                if f not in pending:
                    continue
                t = pending.pop(f)
                results[t.key] = store.put(t.key, f.result())
                tally.done += 1
                tally.in_flight = len(pending)
                if on_result:
                    on_result(t, results[t.key], False)
                if progress:
                    progress(tally)
    finally:
        for f in pending:
            f.cancel()
        store.close()
    return {k: results[k] for k in keys}


def stderr_progress(label: str = "tasks", min_interval: float = 0.5) -> Callable[[Tally], None]:
    """A ``progress`` callback that redraws one line on stderr (at most every ``min_interval`` s,
    and at the end): done/total, cached, rate, elapsed, ETA."""
    last = [-math.inf]

    def show(t: Tally):
        el = t.elapsed
        if t.done < t.total and el - last[0] < min_interval:
            return
        last[0] = el
        eta = t.eta
        eta_s = time.strftime("%H:%M:%S", time.gmtime(eta)) if math.isfinite(eta) else "--:--:--"
        cached = f" ({t.cached} cached)" if t.cached else ""
        sys.stderr.write(f"\r  {label} {t.done}/{t.total}{cached}  {el:7.1f} s elapsed, ETA {eta_s}   ")
        if t.done == t.total:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return show
