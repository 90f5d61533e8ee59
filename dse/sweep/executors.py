"""Where the chunks of a sweep run: in this process, in local worker processes, or on Dask.

All three offer the same four verbs to the runner: ``submit(fn, *args)``
returns a future, ``wait(futures)`` returns (done, not done) as soon as one
is done, ``capacity`` is how many chunks to keep in flight (enough to keep
every worker busy, few enough that memory does not grow with the sweep), and
``close()``.  Results never depend on the executor: a chunk's outcome is a
pure function of its tasks.

- ``serial``: in this process, one chunk at a time (``--jobs 1``);
- ``local``: ``concurrent.futures.ProcessPoolExecutor`` with ``--jobs``
  spawned worker processes (spawned, not forked, so a worker never inherits
  the store's open database, and exits when the sweep process dies);
- ``dask``: ``distributed.Client(address)`` on an existing scheduler; the
  workers must be able to import ``dse`` (the same version).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import time
from typing import Any, Callable, Optional

from ..errors import InputError

__all__ = ["Executor", "SerialExecutor", "ProcessExecutor", "DaskExecutor", "make_executor",
           "WorkerLost"]

_PARENT_POLL_S = 0.25
#: How long to try reaching a dask scheduler before giving up.
CONNECT_TIMEOUT_S = 10.0


def _worker_init(parent: int) -> None:
    """Worker initializer: leave Ctrl-C to the sweep process, and die with it.

    Ctrl-C reaches the whole process group; the sweep process handles it and
    stops the pool.  A worker blocks reading its task queue, whose other end
    it also holds, so it would not notice its parent being killed (SIGKILL):
    a daemon thread watches the parent and ends the worker when it is gone.
    """
    import signal
    import threading
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # ``parent`` comes from the parent itself: a worker still starting up when the
    # parent died would otherwise take its new parent (init) for the real one.

    def watch() -> None:
        """End the worker (exit status 3) once its parent is gone."""
        while os.getppid() == parent:
            time.sleep(_PARENT_POLL_S)
        os._exit(3)
    threading.Thread(target=watch, name="dse-parent-watch", daemon=True).start()


class WorkerLost(RuntimeError):
    """A chunk failed outside the points' own code (a worker died or was lost)."""


class Executor:
    """Interface of the sweep executors (see the module docstring)."""
    name = "executor"
    capacity = 1

    def submit(self, fn: Callable, *args: Any):
        """Start ``fn(*args)``; a future whose result is the chunk's outcomes."""
        raise NotImplementedError

    def wait(self, futures) -> tuple[set, set]:
        """(done, not done) of ``futures``, as soon as at least one is done."""
        done, pending = cf.wait(futures, return_when=cf.FIRST_COMPLETED)
        return set(done), set(pending)

    def result(self, future):
        """The chunk's outcomes; :class:`WorkerLost` when the worker, not the chunk, failed."""
        try:
            return future.result()
        except cf.process.BrokenProcessPool as exc:
            raise WorkerLost(f"a worker process died ({exc})") from None
        except cf.CancelledError:
            raise WorkerLost("the chunk was cancelled when its worker pool was replaced") \
                from None

    def restart(self) -> None:
        """Make the executor usable again after a lost worker."""

    def close(self) -> None:
        """Release the workers (the executor is not used again)."""
        pass

    def describe(self) -> str:
        """The executor as the run summary names it."""
        return self.name


class SerialExecutor(Executor):
    """Runs each chunk at once, in this process."""
    name = "serial"
    capacity = 1

    def submit(self, fn, *args):
        """Run ``fn(*args)`` now; a finished future holding its result or exception."""
        fut: cf.Future = cf.Future()
        try:
            fut.set_result(fn(*args))
        except Exception as exc:   # stored on the future, as a pool would
            fut.set_exception(exc)
        return fut


class ProcessExecutor(Executor):
    """``jobs`` spawned worker processes on this machine."""
    name = "local"

    def __init__(self, jobs: int) -> None:
        self.jobs = jobs
        self.capacity = 2 * jobs
        self._pool = self._new_pool()

    def _new_pool(self) -> cf.ProcessPoolExecutor:
        """A pool of ``jobs`` spawned workers that ignore Ctrl-C and die with this process."""
        return cf.ProcessPoolExecutor(max_workers=self.jobs,
                                      mp_context=multiprocessing.get_context("spawn"),
                                      initializer=_worker_init, initargs=(os.getpid(),))

    def submit(self, fn, *args):
        return self._pool.submit(fn, *args)

    def restart(self) -> None:
        """Drop the broken pool (its queued chunks are cancelled) and start a new one."""
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new_pool()

    def close(self) -> None:
        """Wait for running chunks, cancel queued ones, end the workers."""
        self._pool.shutdown(wait=True, cancel_futures=True)

    def describe(self) -> str:
        return f"local ({self.jobs} worker processes)"


class DaskExecutor(Executor):
    """Chunks as tasks on a dask.distributed cluster."""
    name = "dask"

    def __init__(self, address: str, source: str) -> None:
        """Connect to the scheduler at ``address`` (``source`` names where it was given,
        for messages); InputError when dask.distributed is missing or the scheduler
        cannot be reached within CONNECT_TIMEOUT_S."""
        try:
            import distributed
        except ImportError:
            raise InputError("needs dask.distributed, which is not installed", source=source,
                             value=address, fix="pip install 'dask[distributed]'") from None
        self._distributed = distributed
        self.address = address
        try:
            self.client = distributed.Client(address, timeout=CONNECT_TIMEOUT_S,
                                             set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the dask scheduler ({exc})", source=source,
                             value=address, fix="start one with `dask scheduler` and "
                             "`dask worker ADDRESS`, or leave out --scheduler to run locally"
                             ) from None
        threads = sum(self.client.nthreads().values()) or 1
        self.capacity = max(2, 2 * threads)

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def wait(self, futures):
        """(done, not done) of ``futures``: every future that is ready once one is."""
        # distributed.wait needs a global default client; as_completed works on ours.  It
        # is made per call over the few futures in flight, so nothing keeps finished
        # futures (and their results on the workers) alive.
        completed = self._distributed.as_completed(list(futures), loop=self.client.loop)
        done = {next(completed)}
        while completed.has_ready():
            done.add(next(completed))
        return done, set(futures) - done

    def result(self, future):
        """The chunk's outcomes; :class:`WorkerLost` when a worker died or its
        connection was lost (dask's KilledWorker, CommClosedError)."""
        try:
            return future.result()
        except self._distributed.comm.CommClosedError as exc:
            raise WorkerLost(f"lost the connection to a dask worker ({exc})") from None
        except Exception as exc:
            if type(exc).__name__ == "KilledWorker":
                raise WorkerLost(f"dask workers died running this chunk ({exc})") from None
            raise

    def close(self) -> None:
        self.client.close()

    def describe(self) -> str:
        return f"dask ({self.address}, {sum(self.client.nthreads().values())} threads)"


def make_executor(kind: str, jobs: Optional[int], source: str = "--scheduler") -> Executor:
    """The executor for ``kind``: ``serial``, ``local`` or a scheduler address (``source``
    names where it was given, for messages).  ``jobs`` sizes the local pool (default:
    one worker per core); one job, or ``serial``, runs in this process."""
    if "://" in kind:
        return DaskExecutor(kind, source)
    if jobs is None:
        jobs = os.cpu_count() or 1
    if kind == "serial" or jobs <= 1:
        return SerialExecutor()
    return ProcessExecutor(jobs)
