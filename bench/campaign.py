"""Benchmark of ``certify campaign`` (not a test: prints rates measured in one run).

For the default case profile (plants certified by construction, n <= 2, D <= 1; each case =
generation + check + validation with its half-step error run):
- cases/s with 1 local worker (in-process), 2 local worker processes, and a dask LocalCluster
  of 2 worker processes (start-up included, the rates a user sees);
- the share of a case's CPU time spent in ``certify check`` (run_check), measured in-process.
Targets (issue 9): >= 10 cases/s on 2 cores, 2 workers >= 1.7x one.

Usage: .venv/bin/python bench/campaign.py [--cases N] [--seed S]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from certify.campaign import CampaignOptions, Executor, run_campaign  # noqa: E402


def _rate(cases: int, seed: int, workers: int, executor: Executor) -> float:
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        run_campaign(CampaignOptions(cases=cases, seed=seed, out=os.path.join(d, "c"),
                                     workers=workers, executor=executor))
        return cases / (time.perf_counter() - t)


def _check_share(cases: int, seed: int) -> tuple[float, float]:
    """(CPU seconds per case, fraction of it in run_check) for the serial path."""
    import certify.campaign.evaluate as ev
    import certify.check as chk
    import certify.strategies.certified as cert

    spent = [0.0]
    orig = chk.run_check

    def timed(*a, **k):  # type: ignore[no-untyped-def]
        c0 = time.process_time()
        try:
            return orig(*a, **k)
        finally:
            spent[0] += time.process_time() - c0

    chk.run_check = timed
    try:
        from certify.campaign.jobs import Shard, run_shard

        c0 = time.process_time()
        run_shard(Shard(seed + 1000, tuple(range(cases))))
        total = time.process_time() - c0
    finally:
        chk.run_check = orig
    del ev, cert
    return total / cases, spent[0] / total


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=64)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    _rate(4, a.seed + 99, 1, Executor.LOCAL)  # warm the numba cache and imports
    one = _rate(a.cases, a.seed, 1, Executor.LOCAL)
    two = _rate(a.cases, a.seed, 2, Executor.LOCAL)
    dask2 = _rate(a.cases, a.seed, 2, Executor.DASK)
    per_case, share = _check_share(min(a.cases, 32), a.seed)
    print(f"cases: {a.cases} (default profile), load average {os.getloadavg()[0]:.2f}")
    print(f"1 worker (in-process)   : {one:7.2f} cases/s")
    print(f"2 local workers         : {two:7.2f} cases/s  ({two / one:.2f}x one)")
    print(f"dask LocalCluster, 2    : {dask2:7.2f} cases/s  ({dask2 / one:.2f}x one)")
    print(f"CPU per case (serial)   : {per_case * 1e3:7.1f} ms, of which certify check "
          f"{100 * share:.0f}% (the construction's placeholder check and the case's check)")


if __name__ == "__main__":
    main()
