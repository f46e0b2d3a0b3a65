"""Where a sweep's tasks run: this process, a process pool, or a Dask distributed cluster.

:func:`run_tasks` runs ``function(task)`` for every task and returns the results by task key,
whatever runs them: the results never depend on where, or on how many workers. A task that
fails (its worker died, or it raised) is submitted again, at most ``retries`` more times; a task
that still fails is reported, not fatal to the others. Each task must be safe to run again
(the sweep's tasks resume from their run directory's checkpoint).

- ``workers=1`` without a scheduler: one after the other, in this process.
- Dask distributed installed (``pip install biped[sweep]``): a ``LocalCluster`` of ``workers``
  single-threaded worker processes, or the running scheduler at ``scheduler``
  (``dask scheduler`` / ``dask worker ADDRESS`` on any machines that see the output directory).
  Dask itself reschedules a task whose worker dies, up to
  ``distributed.scheduler.allowed-failures`` times, before this module's retries.
- Without Dask: a :class:`concurrent.futures.ProcessPoolExecutor` of ``workers`` processes; a
  worker that dies breaks the pool, which is started again for the tasks not yet done.
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Callable, Hashable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

#: How often the progress is refreshed while nothing finishes (s).
POLL_S = 1.0


def dask_available() -> bool:
    """Whether Dask distributed can be imported (the ``sweep`` extra)."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


@dataclasses.dataclass
class TaskCounts:
    """Where the tasks stand, for a progress line.

    Attributes
    ----------
    total, done, running, failed, retried : int
        Tasks in all, finished, running now, failed for good, and resubmissions so far.
    """

    total: int
    done: int = 0
    running: int = 0
    failed: int = 0
    retried: int = 0


@dataclasses.dataclass
class TaskOutcome:
    """The results by task key, and the error of each task that failed for good."""

    results: dict[Hashable, Any]
    errors: dict[Hashable, str]


def _check_workers(workers: int | None) -> int:
    count = workers if workers is not None else os.cpu_count() or 1
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"--workers must be a positive integer, got {workers!r}")
    return count


def run_tasks(
    function: Callable[[Any], Any],
    tasks: Sequence[tuple[Hashable, Any]],
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    on_progress: Callable[[TaskCounts, Hashable | None, Any], None] | None = None,
    backend: str | None = None,
) -> TaskOutcome:
    """Run ``function(task)`` for every ``(key, task)``; see the module.

    Parameters
    ----------
    function : callable
        A module-level function (it is pickled to the workers).
    tasks : sequence of (key, task)
        Distinct keys; tasks picklable.
    workers : int, optional
        Processes (the cpu count by default); not with ``scheduler``.
    scheduler : str, optional
        A Dask distributed scheduler's address, ``tcp://HOST:PORT``.
    retries : int
        Resubmissions of a failed task, at most.
    on_progress : callable, optional
        ``on_progress(counts, key, result)`` after every task that finishes (``key`` None on a
        refresh while none did; ``result`` None for a failure).
    backend : {"serial", "pool", "dask"}, optional
        Force one (default: as the module says).
    """
    keys = [key for key, _ in tasks]
    if len(set(keys)) != len(keys):
        raise ValueError("task keys must be distinct")
    backend = choose_backend(workers, scheduler, retries, backend)
    runner = {"serial": _run_serial, "pool": _run_pool, "dask": _run_dask}[backend]
    report = on_progress if on_progress is not None else (lambda counts, key, result: None)
    return runner(function, list(tasks), workers, scheduler, retries, report)


def choose_backend(
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    backend: str | None = None,
) -> str:
    """The backend :func:`run_tasks` uses for these arguments; a bad one is a ``ValueError``."""
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"--retries must be a non-negative integer, got {retries!r}")
    if scheduler is not None and workers is not None:
        raise ValueError("--workers goes without --scheduler: the scheduler has its workers")
    if backend is None:
        if scheduler is not None:
            backend = "dask"
        elif _check_workers(workers) == 1:
            backend = "serial"
        else:
            backend = "dask" if dask_available() else "pool"
    if backend not in ("serial", "pool", "dask"):
        raise ValueError(f"backend must be serial, pool or dask, got {backend!r}")
    if backend == "dask" and not dask_available():
        raise ValueError("Dask distributed is not installed: pip install 'biped[sweep]'")
    return backend


class _Book:
    """The bookkeeping every backend shares: results, attempts, errors, counts."""

    def __init__(self, tasks: list, retries: int, report: Callable) -> None:
        self.tasks = dict(tasks)
        self.retries = retries
        self.report = report
        self.results: dict = {}
        self.errors: dict = {}
        self.attempts = dict.fromkeys(self.tasks, 0)
        self.counts = TaskCounts(total=len(tasks))

    def succeeded(self, key: Hashable, result: Any) -> None:
        self.results[key] = result
        self.counts.done += 1
        self.report(self.counts, key, result)

    def failed(self, key: Hashable, error: BaseException) -> bool:
        """Record a failed attempt; True if the task is to be submitted again."""
        self.attempts[key] += 1
        if self.attempts[key] <= self.retries:
            self.counts.retried += 1
            return True
        self.errors[key] = f"{type(error).__name__}: {error}"
        self.counts.failed += 1
        self.report(self.counts, key, None)
        return False

    def outcome(self) -> TaskOutcome:
        return TaskOutcome(self.results, self.errors)


def _run_serial(function, tasks, workers, scheduler, retries, report) -> TaskOutcome:
    book = _Book(tasks, retries, report)
    for key, task in tasks:
        while True:
            book.counts.running = 1
            try:
                result = function(task)
            except Exception as err:  # a task's failure is reported, the sweep goes on
                book.counts.running = 0
                if book.failed(key, err):
                    continue
                break
            book.counts.running = 0
            book.succeeded(key, result)
            break
    return book.outcome()


def _run_pool(function, tasks, workers, scheduler, retries, report) -> TaskOutcome:
    book = _Book(tasks, retries, report)
    count = min(_check_workers(workers), max(len(tasks), 1))
    todo = [key for key, _ in tasks]
    while todo:
        with ProcessPoolExecutor(max_workers=count) as pool:
            futures = {pool.submit(function, book.tasks[key]): key for key in todo}
            todo = []
            broken = False
            while futures:
                finished, _ = wait(futures, timeout=POLL_S, return_when=FIRST_COMPLETED)
                book.counts.running = min(count, len(futures) - len(finished))
                if not finished:
                    report(book.counts, None, None)
                for future in finished:
                    key = futures.pop(future)
                    error = future.exception()
                    if error is None:
                        book.succeeded(key, future.result())
                    elif book.failed(key, error):
                        broken = broken or isinstance(error, BrokenProcessPool)
                        if broken:
                            todo.append(key)  # a new pool runs it; this one is dead
                        else:
                            futures[pool.submit(function, book.tasks[key])] = key
        book.counts.running = 0
    return book.outcome()


def _run_dask(function, tasks, workers, scheduler, retries, report) -> TaskOutcome:
    import dask
    from distributed import Client, LocalCluster
    from distributed import wait as dask_wait

    book = _Book(tasks, retries, report)
    cluster = None
    # Dask's own rescheduling of a task whose worker died, before ours (LocalCluster only: a
    # running scheduler keeps its own setting).
    with dask.config.set({"distributed.scheduler.allowed-failures": max(retries, 1)}):
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=min(_check_workers(workers), max(len(tasks), 1)),
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
            )
        try:
            with Client(cluster if cluster is not None else scheduler) as client:
                _drive_dask(client, function, book, dask_wait)
        finally:
            if cluster is not None:
                cluster.close()
    return book.outcome()


def _drive_dask(client, function, book: _Book, dask_wait) -> None:
    def submit(key: Hashable, attempt: int):
        name = f"biped-sweep-{key}-{attempt}-{time.time_ns()}"
        return client.submit(function, book.tasks[key], key=name, pure=False, retries=0)

    futures = {submit(key, 0): key for key in book.tasks}
    while futures:
        try:
            done = dask_wait(list(futures), timeout=POLL_S, return_when="FIRST_COMPLETED").done
        except TimeoutError:
            done = set()
        book.counts.running = _running(client, {f.key for f in futures})
        if not done:
            book.report(book.counts, None, None)
        for future in done:
            key = futures.pop(future)
            if future.status == "finished":
                book.succeeded(key, future.result())
            else:
                error = future.exception()
                if book.failed(key, error):
                    futures[submit(key, book.attempts[key])] = key
            future.release()


def _running(client, keys: set) -> int:
    """How many of ``keys`` a worker is running now (at most one per worker thread)."""
    try:
        processing = client.processing()
        threads = client.nthreads()
    except Exception:  # the scheduler is busy or away: the count is only for the progress line
        return 0
    return sum(
        min(len([k for k in tasks if k in keys]), threads.get(worker, 1))
        for worker, tasks in processing.items()
    )
