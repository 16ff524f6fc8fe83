"""Where shards run: in this process, in local worker processes, or on dask.distributed.

Each executor yields every shard's outcomes as the shard completes (any order); the runner
logs rows as they arrive and sorts by index at the end, so the result does not depend on the
executor or on scheduling.  Worker processes are forked (Linux) before any thread of the
parent starts; numba's on-disk cache makes their first simulation cheap.
"""

from __future__ import annotations

import enum
import multiprocessing
import os
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

from certify.campaign.jobs import Outcome, Shard, run_shard

__all__ = ["Executor", "run_serial", "run_local", "run_dask", "default_workers"]


class Executor(enum.Enum):
    LOCAL = "local"
    DASK = "dask"


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
               else (os.cpu_count() or 1))


def run_serial(shards: list[Shard]) -> Iterator[list[Outcome]]:
    for s in shards:
        yield run_shard(s)


def _context() -> multiprocessing.context.BaseContext:
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def run_local(shards: list[Shard], workers: int) -> Iterator[list[Outcome]]:
    """``workers`` processes, at most 2 shards in flight per worker (bounded memory)."""
    if workers <= 1:
        yield from run_serial(shards)
        return
    pending = list(reversed(shards))
    with ProcessPoolExecutor(max_workers=workers, mp_context=_context()) as pool:
        live: set[Future[list[Outcome]]] = set()
        while pending or live:
            while pending and len(live) < 2 * workers:
                live.add(pool.submit(run_shard, pending.pop()))
            done, live = wait(live, return_when=FIRST_COMPLETED)
            for f in done:
                yield f.result()


def run_dask(shards: list[Shard], workers: int,
             scheduler: str | None) -> Iterator[list[Outcome]]:
    """On a dask.distributed scheduler at ``scheduler`` (an address such as
    ``tcp://host:8786``), or on a LocalCluster of ``workers`` single-threaded processes."""
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        futures = client.map(run_shard, shards, pure=False)
        for f in as_completed(futures):
            yield f.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
