"""Independent runs in parallel: local worker processes, or a Ray cluster.

Every long job of beamloco is a list of independent, deterministic tasks -- the main job's modes, the converged rungs,
a ladder's settings, a CMA-ES generation's candidates -- so one function runs them all: :func:`run_tasks` calls
``fn(*args)`` for each task and yields ``(index, result)`` as each finishes.  Two executors:

- ``"process"``: ``jobs`` spawned processes on this machine (no fork of a process that holds MuJoCo, GL or threads).
  A worker that dies (killed, out of memory) breaks the pool; the tasks not finished then are started again in a new
  pool.
- ``"ray"``: tasks on a Ray cluster, the one ``RAY_ADDRESS`` names or, without it, a local one started for the call
  and stopped after it (``pip install beamloco[cluster]``); at most ``jobs`` in flight.  Ray retries a task whose
  worker dies.  Every node needs beamloco installed (the same lock); results come back through Ray's object store, so
  a task that makes files returns their content rather than writing them where the driver cannot see.

Under both, a task is started at most ``attempts`` times; a task whose worker died that often yields
:class:`WorkerDied`, a task that raised yields its exception (the caller decides what a failure means: the main job
reports it in its table and goes on).

This module imports nothing of beamloco: it sits at the bottom of the layers.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import multiprocessing
import os
from typing import Any, Callable, Iterator, Sequence

EXECUTORS = ("process", "ray")
"""The executors :func:`run_tasks` knows."""
ATTEMPTS = 2
"""Times a task is started before a dying worker fails it."""


class WorkerDied(RuntimeError):
    """A task's worker process died (killed, out of memory) on each of its attempts."""


def check_executor(executor: str) -> None:
    """Refuse an unknown executor, or ``"ray"`` where Ray is not installed, with the fix."""
    if executor not in EXECUTORS:
        raise ValueError(f"executor={executor!r}: one of {', '.join(EXECUTORS)}")
    if executor == "ray":
        try:
            import ray  # noqa: F401
        except ImportError as err:
            raise ValueError("executor='ray' needs Ray: pip install 'beamloco[cluster]' (or make cluster)") from err


@contextlib.contextmanager
def session(executor: str, jobs: int) -> Iterator[None]:
    """Hold the executor's resources over several :func:`run_tasks` calls (a CMA-ES run's generations): on Ray, the
    cluster is joined (or a local one of ``jobs`` CPUs started) once, and left at the end; for processes, nothing."""
    check_executor(executor)
    if executor != "ray":
        yield
        return
    import ray

    started = not ray.is_initialized()
    if started:
        _ray_init(jobs)
    try:
        yield
    finally:
        if started:
            ray.shutdown()


def _ray_init(jobs: int) -> None:
    import ray

    address = os.environ.get("RAY_ADDRESS")
    ray.init(address=address or None, num_cpus=None if address else jobs, include_dashboard=False,
             log_to_driver=True, configure_logging=False)


def run_tasks(fn: Callable[..., Any], tasks: Sequence[tuple], *, jobs: int, executor: str = "process",
              attempts: int = ATTEMPTS, on_retry: Callable[[list[int]], None] | None = None
              ) -> Iterator[tuple[int, Any]]:
    """Run ``fn(*tasks[i])`` for every task, ``jobs`` at a time, on ``executor``; yield ``(i, result)`` as each
    finishes, in the order they finish.  ``result`` is the exception where ``fn`` raised, :class:`WorkerDied` where
    its worker died ``attempts`` times.  ``on_retry(indices)``: told when the process pool broke and those tasks start
    again.  ``fn`` must be importable by the workers (a module-level function)."""
    check_executor(executor)
    if not (isinstance(jobs, int) and jobs >= 1):
        raise ValueError(f"jobs={jobs!r} must be a whole number >= 1")
    if executor == "ray":
        yield from _ray(fn, tasks, jobs, attempts)
    else:
        yield from _processes(fn, tasks, jobs, attempts, on_retry)


def _processes(fn: Callable[..., Any], tasks: Sequence[tuple], jobs: int, attempts: int,
               on_retry: Callable[[list[int]], None] | None) -> Iterator[tuple[int, Any]]:
    tries = [0] * len(tasks)
    pending = list(range(len(tasks)))
    ctx = multiprocessing.get_context("spawn")
    while pending:
        pool = concurrent.futures.ProcessPoolExecutor(max_workers=min(jobs, len(pending)), mp_context=ctx)
        drained = False
        try:
            futures = {}
            for i in pending:
                tries[i] += 1
                futures[pool.submit(fn, *tasks[i])] = i
            pending = []
            for future in concurrent.futures.as_completed(futures):
                i = futures[future]
                try:
                    result = future.result()
                except concurrent.futures.process.BrokenProcessPool as err:
                    # a broken pool fails every future not yet done, those whose worker lived too: all go again
                    if tries[i] < attempts:
                        pending.append(i)
                        continue
                    result = WorkerDied(f"worker process died: {err}")
                except Exception as err:  # noqa: BLE001 - the caller decides
                    result = err
                yield i, result
            drained = True
        finally:  # also when the caller stops early: drop the queued tasks, do not wait for the running ones
            pool.shutdown(wait=drained, cancel_futures=True)
        if pending and on_retry is not None:
            on_retry(sorted(pending))


def _ray(fn: Callable[..., Any], tasks: Sequence[tuple], jobs: int, attempts: int) -> Iterator[tuple[int, Any]]:
    import ray
    import ray.exceptions

    started = not ray.is_initialized()
    if started:
        _ray_init(jobs)
    flight: dict[Any, int] = {}
    try:
        remote = ray.remote(num_cpus=1, max_retries=attempts - 1, retry_exceptions=False)(fn)
        queue = list(range(len(tasks)))
        while queue or flight:
            while queue and len(flight) < jobs:
                i = queue.pop(0)
                flight[remote.remote(*tasks[i])] = i
            (ref,), _ = ray.wait(list(flight), num_returns=1)
            i = flight.pop(ref)
            try:
                result = ray.get(ref)
            except ray.exceptions.RayTaskError as err:
                result = err.as_instanceof_cause()
            except ray.exceptions.RayError as err:  # the worker (or its node) died on every attempt
                result = WorkerDied(f"worker process died {attempts} times: {err}")
            yield i, result
    finally:
        for ref in flight:  # the caller stopped early
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
