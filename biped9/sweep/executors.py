"""Where a sweep runs: a local process pool, an existing Dask cluster, or a LocalCluster.

Each is a context manager yielding something `run_sweep` takes, and cleaning up on the way
out, also on Ctrl-C: the local pool's workers are terminated (not waited for), a LocalCluster
is closed. Local workers are started with "spawn" (a fresh interpreter: a case never relies on
the parent's memory), ignore Ctrl-C (the parent handles it) and exit by themselves when the
parent dies, even by SIGKILL, so an interrupted sweep leaves no process behind.
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from typing import Any

from biped9.errors import MissingDependencyError
from biped9.sweep.errors import SweepError

#: Seconds to wait for a Dask scheduler before giving up.
CONNECT_TIMEOUT_S = 5.0
#: Memory budget of one worker process [B]: biped9, Pinocchio and the nominal walking references
#: loaded, and a walk's own. Measured: a local worker's peak resident memory (VmHWM) after one
#: 5-step case is 274 MB (tests/sweep/test_sweep_executors.py checks it stays within this).
WORKER_MEMORY_B = 315e6
#: How often a local worker checks that its parent is alive [s].
_PARENT_POLL_S = 0.5


def _watch_parent(parent_pid: int) -> None:
    """Exit this worker once its parent is gone (re-parented: the parent died)."""
    while os.getppid() == parent_pid:
        time.sleep(_PARENT_POLL_S)
    os._exit(1)


def _init_worker(parent_pid: int) -> None:
    """Local worker set-up: leave Ctrl-C to the parent, follow the parent into death."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True).start()


def default_workers() -> int:
    """All the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def available_memory() -> int | None:
    """The memory this machine can give new processes now [B] (Linux's MemAvailable), or None."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def workers_that_fit(workers: int, available: int | None = None) -> int:
    """How many of ``workers`` worker processes fit in the memory at hand (at least 1).

    Args:
        workers: the number asked for.
        available: the memory at hand [B] (default: `available_memory`; unknown: no cap).
    """
    available = available_memory() if available is None else available
    if available is None:
        return workers
    return max(1, min(workers, int(available // WORKER_MEMORY_B)))


def _terminate(pool: ProcessPoolExecutor) -> None:
    # the pool keeps its processes privately; without this, shutdown waits for running cases
    for process in list(getattr(pool, "_processes", {}).values()):
        with contextlib.suppress(Exception):
            process.terminate()


@contextlib.contextmanager
def local_pool(workers: int | None = None) -> Iterator[ProcessPoolExecutor]:
    """A process pool of ``workers`` processes (default: all cores).

    Raises:
        SweepError: for a number of workers < 1.
    """
    workers = default_workers() if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise SweepError(f"workers must be an integer >= 1, got {workers!r}")
    pool = ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_init_worker,
        initargs=(os.getpid(),),
    )
    try:
        yield pool
    except BaseException:
        _terminate(pool)
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise MissingDependencyError(
            "running a sweep on Dask needs the 'distributed' package: "
            "pip install 'biped9[distributed]'"
        ) from None
    return distributed


async def _identify(address: str, timeout_s: float) -> dict[str, Any]:
    from distributed.comm import connect

    comm = await connect(address, timeout=timeout_s)
    try:
        await comm.write({"op": "identity", "reply": True})
        reply = await comm.read()
    finally:
        comm.abort()
    return reply if isinstance(reply, dict) else {"type": type(reply).__name__}


def probe_scheduler(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """Check that a Dask scheduler answers at ``address`` within ``timeout_s``.

    distributed's own Client waits forever on a port that accepts and never answers, and reads
    a reply of another protocol as an absurd frame length (a "3 EiB" allocation); this asks the
    server who it is, bounded by ``timeout_s`` as a whole, before a Client is made.

    Raises:
        SweepError: for a bad address, no answer in time, or an answer that is not a Dask
            scheduler's.
        MissingDependencyError: without the distributed package.
    """
    _distributed()
    try:
        # in a thread of its own: its own event loop, also under a running one (Jupyter)
        with ThreadPoolExecutor(1) as thread:
            ask = asyncio.wait_for(_identify(address, timeout_s), timeout_s)
            reply = thread.submit(asyncio.run, ask).result()
    except TimeoutError:
        raise SweepError(
            f"cannot reach the Dask scheduler at {address!r} within {timeout_s:g} s (no answer)"
        ) from None
    except (OSError, ValueError, TypeError) as error:
        raise SweepError(
            f"cannot reach the Dask scheduler at {address!r} within {timeout_s:g} s "
            f"({type(error).__name__}: {error})"
        ) from None
    except Exception as error:  # the other side speaks another protocol (MemoryError, ...)
        raise SweepError(
            f"{address!r} does not answer as a Dask scheduler ({type(error).__name__})"
        ) from None
    if reply.get("type") != "Scheduler":
        raise SweepError(
            f"{address!r} is not a Dask scheduler (it says it is a {reply.get('type')!r})"
        )


@contextlib.contextmanager
def dask_client(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> Iterator[Any]:
    """A Dask ``distributed.Client`` connected to the scheduler at ``address``.

    The cluster's workers need biped9 installed; one thread per worker process is best (a walk
    holds the GIL: ``dask worker ADDRESS --nthreads 1 --nworkers N``).

    Raises:
        SweepError: if no scheduler answers at ``address`` within ``timeout_s`` (see
            `probe_scheduler`).
        MissingDependencyError: without the distributed package.
    """
    distributed = _distributed()
    probe_scheduler(address, timeout_s)
    try:
        client = distributed.Client(address, timeout=timeout_s, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as error:
        raise SweepError(
            f"cannot reach the Dask scheduler at {address!r} within {timeout_s:g} s "
            f"({type(error).__name__}: {error})"
        ) from None
    try:
        yield client
    finally:
        client.close()


@contextlib.contextmanager
def dask_local(workers: int) -> Iterator[Any]:
    """A Client of a fresh Dask LocalCluster of ``workers`` processes on 127.0.0.1.

    One thread per worker, no dashboard; closed when the context ends.

    Raises:
        SweepError: for a number of workers < 1.
        MissingDependencyError: without the distributed package.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise SweepError(f"dask-local workers must be an integer >= 1, got {workers!r}")
    distributed = _distributed()
    cluster = distributed.LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    )
    try:
        client = distributed.Client(cluster, set_as_default=False)
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()
