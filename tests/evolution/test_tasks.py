"""cpm/tasks.py, the resumable task runner: cache hits, the in-flight window, progress, the
stores' damage reports, and a real SIGKILL mid-run whose resumption equals an uninterrupted run."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from cpm.tasks import (InlineExecutor, Journal, JsonDir, StoreError, Task, default_window, process_pool,
                       run_tasks)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def square(x):
    return {"x": x, "y": x * x + 0.1}


def tasks(n=6, fn=square):
    return [Task(f"t{k}", fn, (k,)) for k in range(n)]


def refuse(x):
    raise AssertionError("a cached task was run again")


@pytest.mark.parametrize("kind", ["dir", "journal"])
def test_cached_results_are_not_recomputed(tmp_path, kind):
    store = (lambda: JsonDir(str(tmp_path / "c"))) if kind == "dir" else (lambda: Journal(str(tmp_path / "j.jsonl")))
    first = run_tasks(tasks(), store=store())
    assert first == {f"t{k}": square(k) for k in range(6)}
    seen = []
    again = run_tasks(tasks(fn=refuse), store=store(), on_result=lambda t, r, cached: seen.append((t.key, cached)))
    assert again == first
    assert seen == [(f"t{k}", True) for k in range(6)]


def test_only_missing_tasks_run(tmp_path):
    store = str(tmp_path / "c")
    run_tasks(tasks(3), store=JsonDir(store))
    ran = []
    got = run_tasks(tasks(5), store=JsonDir(store), on_result=lambda t, r, cached: cached or ran.append(t.key))
    assert ran == ["t3", "t4"] and got == {f"t{k}": square(k) for k in range(5)}


def test_results_come_back_in_task_order_whatever_the_completion_order():
    def slow_first(k):
        time.sleep(0.05 if k == 0 else 0.0)
        return k
    with ThreadPoolExecutor(4) as ex:
        got = run_tasks([Task(f"k{k}", slow_first, (k,)) for k in range(4)], ex)
    assert list(got) == ["k0", "k1", "k2", "k3"] and list(got.values()) == [0, 1, 2, 3]


class CountingExecutor(ThreadPoolExecutor):
    """Threads that record how many submitted calls had not finished at each submit."""

    def __init__(self, n):
        super().__init__(n)
        self.lock = threading.Lock()
        self.open = 0
        self.peak = 0

    def submit(self, fn, *args):
        with self.lock:
            self.open += 1
            self.peak = max(self.peak, self.open)
        f = super().submit(fn, *args)
        f.add_done_callback(self._done)
        return f

    def _done(self, f):
        with self.lock:
            self.open -= 1


def nap(k):
    time.sleep(0.02)
    return k


def test_window_bounds_the_tasks_in_flight():
    with CountingExecutor(8) as ex:
        run_tasks([Task(f"k{k}", nap, (k,)) for k in range(24)], ex, window=3)
    # 8 threads could take 8; the runner holds 3 (submitting 3 takes microseconds, a task 20 ms)
    assert ex.peak == 3
    assert default_window(InlineExecutor()) == 1
    with process_pool(2) as pp:
        assert default_window(pp) == 4


def test_progress_counts_cached_and_computed(tmp_path):
    store = str(tmp_path / "c")
    run_tasks(tasks(2), store=JsonDir(store))
    ticks = []
    run_tasks(tasks(5), store=JsonDir(store), progress=lambda t: ticks.append((t.done, t.cached, t.total)))
    assert ticks == [(2, 2, 5), (3, 2, 5), (4, 2, 5), (5, 2, 5)]


def test_duplicate_keys_are_refused():
    with pytest.raises(ValueError, match="duplicate task key"):
        run_tasks([Task("a", square, (1,)), Task("a", square, (2,))])


def fail_on_three(k):
    if k == 3:
        raise RuntimeError("task 3 failed")
    return k


def test_a_failing_task_propagates_and_earlier_results_stay(tmp_path):
    with pytest.raises(RuntimeError, match="task 3 failed"):
        run_tasks([Task(f"k{k}", fail_on_three, (k,)) for k in range(6)], store=JsonDir(str(tmp_path / "c")))
    assert sorted(os.listdir(tmp_path / "c")) == ["k0.json", "k1.json", "k2.json"]


def test_journal_drops_a_line_cut_by_a_kill_and_appends_cleanly(tmp_path):
    j = tmp_path / "j.jsonl"
    run_tasks(tasks(2), store=Journal(str(j)))
    with open(j, "a") as f:
        f.write('{"key": "t2", "resu')                     # what a kill mid-write leaves
    got = run_tasks(tasks(3), store=Journal(str(j)))
    assert got["t2"] == square(2)
    lines = j.read_text().splitlines()
    assert len(lines) == 3 and all(json.loads(ln)["key"] == f"t{k}" for k, ln in enumerate(lines))


@pytest.mark.parametrize("line,needle", [
    ('{"key": "t1"}', "a record without a result"),
    ('[1, 2]', "a record without a key and a result"),
    ('{"key": "t1", "resu', "not a JSON record"),
])
def test_journal_damage_names_file_and_line(tmp_path, line, needle):
    j = tmp_path / "j.jsonl"
    j.write_text(json.dumps({"key": "t0", "result": 1}) + "\n" + line + "\n")
    with pytest.raises(StoreError) as e:
        run_tasks(tasks(2), store=Journal(str(j)))
    assert f"{j}:2: {needle}" in str(e.value) and "delete this line" in str(e.value)


@pytest.mark.parametrize("content,needle", [(b"", "is empty"), (b'{"x": 1', "is not a cached result"),
                                            (b"\xff\xfe\x00", "is not a cached result")])
def test_damaged_cache_file_is_named(tmp_path, content, needle):
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "t0.json").write_bytes(content)
    with pytest.raises(StoreError) as e:
        run_tasks(tasks(1), store=JsonDir(str(tmp_path / "c")))
    assert f"t0.json {needle}" in str(e.value) and "delete it" in str(e.value)


SCRIPT = textwrap.dedent('''
    import json, os, sys, time
    from cpm.tasks import Journal, JsonDir, Task, process_pool, run_tasks

    def work(k):
        """Deterministic in k; with GATE set, every call after the GATE-th hangs (a known kill point)."""
        gate = os.environ.get("GATE")
        if gate:
            fd = os.open(os.environ["COUNTER"], os.O_WRONLY | os.O_APPEND | os.O_CREAT)
            os.write(fd, b".")
            os.close(fd)
            if os.path.getsize(os.environ["COUNTER"]) > int(gate):
                time.sleep(120)
        x = 0.0
        for i in range(1, 200):
            x += ((k * 7919 + i) % 97) / i
        return {"k": k, "x": x}

    if __name__ == "__main__":
        kind, where, out = sys.argv[1:4]
        store = JsonDir(where) if kind == "dir" else Journal(where)
        with process_pool(2) as ex:
            got = run_tasks([Task(f"t{k}", work, (k,)) for k in range(20)], ex, store=store)
        with open(out, "w") as f:
            json.dump(got, f)
''')


def _count(kind, where):
    if kind == "dir":
        return len([n for n in os.listdir(where) if n.endswith(".json")]) if os.path.isdir(where) else 0
    if not os.path.exists(where):
        return 0
    with open(where) as f:
        return sum(1 for ln in f if ln.endswith("\n"))


@pytest.mark.parametrize("kind", ["dir", "journal"])
def test_sigkill_mid_run_then_resume_equals_uninterrupted(tmp_path, kind):
    """A real SIGKILL of the run and its two worker processes after 7 stored results (the 8th
    and later calls hang: a deterministic kill point, not a timer), then the same command again."""
    script = tmp_path / "job.py"
    script.write_text(SCRIPT)
    env = {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}
    full = tmp_path / "full.json"
    subprocess.run([sys.executable, str(script), kind, str(tmp_path / "s_full"), str(full)], env=env, check=True,
                   timeout=120)
    where = str(tmp_path / "s_cut")
    gated = {**env, "GATE": "7", "COUNTER": str(tmp_path / "calls")}
    p = subprocess.Popen([sys.executable, str(script), kind, where, str(tmp_path / "never.json")], env=gated,
                         start_new_session=True, stderr=subprocess.PIPE)
    t0 = time.time()
    while time.time() - t0 < 60 and p.poll() is None and _count(kind, where) < 7:
        time.sleep(0.02)
    time.sleep(0.2)                                   # a stray eighth result would show now
    assert p.poll() is None, p.stderr.read().decode()
    assert _count(kind, where) == 7
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    resumed = tmp_path / "resumed.json"
    subprocess.run([sys.executable, str(script), kind, where, str(resumed)], env=env, check=True, timeout=120)
    assert resumed.read_text() == full.read_text()
    assert _count(kind, where) == 20
