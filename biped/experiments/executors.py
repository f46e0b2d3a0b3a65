"""Where a sweep's tasks run: this process, a process pool, or a Dask distributed cluster.

:func:`run_tasks` runs ``function(task)`` for every task and returns the results by task key,
whatever runs them: the results never depend on where, or on how many workers. A task that
fails (its worker died, or it raised) is submitted again, at most ``retries`` more times; a task
that still fails is reported, not fatal to the others. Each task must be safe to run again
(the sweep's tasks resume from their run directory's checkpoint). A task that raised one of
:data:`DETERMINISTIC_ERRORS` (its input refused, or its simulation diverged) is reported at
once: its function is a pure function of the task, so another attempt would fail the same way.

- ``workers=1`` without a scheduler: one after the other, in this process.
- Dask distributed installed (``pip install biped[sweep]``): a ``LocalCluster`` of ``workers``
  single-threaded worker processes (:func:`local_cluster`), or the running scheduler at
  ``scheduler`` (``dask scheduler`` / ``dask worker ADDRESS`` on any machines that see the output
  directory). Dask itself reschedules a task whose worker dies, up to
  ``distributed.scheduler.allowed-failures`` times, before this module's retries. Tasks are
  handed to the scheduler no faster than the cluster has worker threads, in their order, so a
  worker that comes free takes the next task, as in a process pool, rather than one queued
  behind a long run on another worker.
- Without Dask: a :class:`concurrent.futures.ProcessPoolExecutor` of ``workers`` processes; a
  worker that dies breaks the pool, which is started again for the tasks not yet done.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import time
from collections.abc import Callable, Hashable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from biped.dynamics.simulator import SimulationDiverged

#: How often the progress is refreshed while nothing finishes (s).
POLL_S = 1.0

#: Errors that another attempt of the same task would raise again: a refused input (the
#: package's ``ValueError`` / ``TypeError`` for a bad config, robot or run directory) and a
#: diverged simulation (a run is bit for bit the same each time). A dead worker, a broken pool or
#: any other error is retried.
DETERMINISTIC_ERRORS: tuple[type[BaseException], ...] = (ValueError, TypeError, SimulationDiverged)

#: The Dask settings of the cluster :func:`local_cluster` starts. Each of Dask's defaults wakes a
#: worker's event loop thread, which then takes the GIL from the learning run in the task thread:
#: the statistical profiler every 10 ms (it walks the running task's stack), the event loop
#: health check every 20 ms, the memory monitor every 0.1 s, the system monitor every 0.5 s. A
#: sweep's tasks last seconds to minutes and nobody watches a dashboard, so the profiler is off
#: and the rest are checked about once a second.
LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
}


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
        if self.attempts[key] <= self.retries and not isinstance(error, DETERMINISTIC_ERRORS):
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


@contextlib.contextmanager
def local_cluster(workers: int, allowed_failures: int = 2) -> Iterator[Any]:
    """A Dask ``LocalCluster`` of ``workers`` single-threaded worker processes, for a sweep.

    Its scheduler, nannies and workers run with :data:`LOCAL_CLUSTER_CONFIG`, and reschedule a
    task whose worker died up to ``allowed_failures`` times. No dashboard.

    Parameters
    ----------
    workers : int
        Worker processes, at least 1.
    allowed_failures : int
        Dask's ``distributed.scheduler.allowed-failures``.

    Yields
    ------
    distributed.LocalCluster
        The running cluster; closed on exit.
    """
    import dask
    from distributed import LocalCluster

    settings = {**LOCAL_CLUSTER_CONFIG, "distributed.scheduler.allowed-failures": allowed_failures}
    # Read when the scheduler and the nannies start, and passed by each nanny to the worker
    # process it starts (again after a worker died): kept set while the cluster runs.
    with (
        dask.config.set(settings),
        LocalCluster(
            n_workers=_check_workers(workers),
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
        ) as cluster,
    ):
        yield cluster


def _run_dask(function, tasks, workers, scheduler, retries, report) -> TaskOutcome:
    from distributed import Client
    from distributed import wait as dask_wait

    book = _Book(tasks, retries, report)
    if scheduler is not None:  # a running scheduler keeps its own settings
        with Client(scheduler) as client:
            _drive_dask(client, function, book, dask_wait)
        return book.outcome()
    # Dask's own rescheduling of a task whose worker died comes before ours.
    count = min(_check_workers(workers), max(len(tasks), 1))
    with local_cluster(count, max(retries, 1)) as cluster, Client(cluster) as client:
        _drive_dask(client, function, book, dask_wait)
    return book.outcome()


def _drive_dask(client, function, book: _Book, dask_wait) -> None:
    """Run the book's tasks on ``client``'s cluster, at most one submitted per worker thread.

    Submitted all at once, the scheduler would hand each worker a task ahead (its
    ``worker-saturation``) or, with fewer tasks than twice the threads, all of them at once:
    a worker that comes free would then wait on work stealing for a task queued behind a long
    run elsewhere. Held here, the next task in order goes to whichever worker comes free first.
    """

    def submit(key: Hashable, attempt: int):
        name = f"biped-sweep-{key}-{attempt}-{time.time_ns()}"
        return client.submit(function, book.tasks[key], key=name, pure=False, retries=0)

    def fill() -> None:
        while waiting and len(futures) < threads:
            key = waiting.pop(0)
            futures[submit(key, book.attempts[key])] = key
        # Every task submitted has a worker thread to itself (fewer after a worker died).
        book.counts.running = min(len(futures), threads)

    waiting = list(book.tasks)  # in order; a task to run again goes first
    futures: dict = {}
    threads = _threads(client)
    fill()
    while futures:
        try:
            done = dask_wait(list(futures), timeout=POLL_S, return_when="FIRST_COMPLETED").done
        except TimeoutError:
            done = set()
        for future in done:
            key = futures.pop(future)
            if future.status == "finished":
                result, error = future.result(), None
            else:
                result, error = None, future.exception()
            future.release()
            if error is not None and book.failed(key, error):
                waiting.insert(0, key)
            fill()  # the freed thread's next task first, the bookkeeping after
            if error is None:
                book.succeeded(key, result)
        threads = _threads(client)
        fill()  # a worker may have joined
        if not done:
            book.report(book.counts, None, None)


def _threads(client) -> int:
    """The worker threads of ``client``'s cluster now, at least 1 (a task waits for a worker)."""
    try:
        threads = client.nthreads()
    except Exception:  # the scheduler is busy or away: one task submitted, the rest held
        return 1
    return max(sum(threads.values()), 1)
