"""``certify campaign``: many cases of check + validate, sharded, resumable, summarized.

Exit codes: 0 the campaign completed and no claim was violated, 1 it completed with violations
(each shrunk to a plant file under DIR/findings/), 2 usage or input error, 4 an output could
not be written, 130 interrupted (the rows logged so far stay; ``--resume`` continues).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import MutableMapping
from typing import Any

from certify.errors import CertifyError

__all__ = ["add_parser", "run", "MAX_CASES", "BLAS_THREADS", "one_blas_thread"]

MAX_CASES = 10_000_000
PROFILES = ("default", "small-n0", "wide", "any")
#: the BLAS / OpenMP thread counts a campaign sets (unless the user set them): one process per
#: core already uses every core, and OpenBLAS threads that spin between the tiny matrix calls
#: of two workers cost ~20 % more CPU time (200 cases, seed 12, 2 workers: 48 s -> 41 s)
BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def one_blas_thread(environ: MutableMapping[str, str], numpy_loaded: bool) -> list[str]:
    """Set each of :data:`BLAS_THREADS` the user did not set to 1 (read when numpy loads: too
    late once it is loaded, then nothing is set); the names set."""
    if numpy_loaded:
        return []
    done = [k for k in BLAS_THREADS if k not in environ]
    for k in done:
        environ[k] = "1"
    return done


class CampaignUsageError(CertifyError, ValueError):
    pass


def add_parser(sub: Any) -> None:
    p = sub.add_parser("campaign", help="check and validate many generated plants or initial "
                       "conditions (sharded, resumable)")
    p.add_argument("--cases", type=int, required=True, metavar="N", help="number of cases")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="campaign seed (default 0)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--plant", metavar="FILE", help="one plant over many initial conditions "
                   "(random, and every 10th case a short search for the worst)")
    p.add_argument("--profile", choices=PROFILES, default="default",
                   help="generated plants: default (certified by construction, n <= 4, "
                   "D <= 1), small-n0, wide (n <= 6, D <= 5), any (not necessarily certified)")
    p.add_argument("--workers", type=int, default=None, metavar="K",
                   help="worker processes (default: all cores)")
    p.add_argument("--executor", choices=("local", "dask"), default="local")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="dask scheduler address (default: a LocalCluster of --workers)")
    p.add_argument("--resume", action="store_true",
                   help="continue the campaign in DIR (after an interruption or a kill)")
    p.add_argument("--shrink-budget", type=int, default=None, metavar="B",
                   help="evaluations spent shrinking each violation (default 24)")
    p.set_defaults(run=run)


def _positive(name: str, value: int | None, hi: int) -> None:
    if value is not None and not 1 <= value <= hi:
        raise CampaignUsageError(f"{name} = {value}: must be an integer in [1, {hi}]")


def _plant_doc(path: str) -> tuple[dict[str, Any], str]:
    """The plant document, validated by certify's reader, numbers kept as their exact text."""
    from certify.spec.reader import read_plant

    plant = read_plant(path)
    with open(path, "rb") as f:
        doc = json.loads(f.read(), parse_float=str, parse_int=str)
    doc.pop("simulation", None)  # the campaign sets dt itself (dt = D / 40)
    return doc, plant.name


def run(args: argparse.Namespace) -> int:
    one_blas_thread(os.environ, "numpy" in sys.modules)  # before certify.campaign loads numpy
    from certify.campaign import CampaignOptions, Executor, Profile, run_campaign
    from certify.campaign.executors import default_workers
    from certify.campaign.shrink import DEFAULT_BUDGET

    _positive("--cases", args.cases, MAX_CASES)
    _positive("--workers", args.workers, 1024)
    if args.shrink_budget is not None and not 0 <= args.shrink_budget <= 10_000:
        raise CampaignUsageError(f"--shrink-budget = {args.shrink_budget}: must be in "
                                 "[0, 10000]")
    if args.scheduler is not None and args.executor != "dask":
        raise CampaignUsageError("--scheduler needs --executor dask")
    doc, name = _plant_doc(args.plant) if args.plant else (None, "")
    opts = CampaignOptions(
        cases=args.cases, seed=args.seed, out=args.out, profile=Profile(args.profile),
        plant_doc=doc, plant_name=name,
        workers=args.workers if args.workers is not None else default_workers(),
        executor=Executor(args.executor), scheduler=args.scheduler, resume=args.resume,
        shrink_budget=DEFAULT_BUDGET if args.shrink_budget is None else args.shrink_budget,
        progress=True)
    res = run_campaign(opts)
    s = res.summary
    verdicts = ", ".join(f"{k} {v}" for k, v in s["verdicts"].items())
    new = len(res.rows) - res.resumed_from
    rate = new / res.seconds if res.seconds > 0 else 0.0
    sys.stdout.write(f"campaign {json.dumps(args.out)}: {s['cases']} cases ({res.resumed_from} "
                     f"from an earlier run), check verdicts: {verdicts}; findings: "
                     f"{res.findings}; summary in summary.md\n")
    sys.stderr.write(f"certify campaign: {new} cases in {res.seconds:.1f} s "
                     f"({rate:.2f} cases/s)\n")
    return 1 if res.findings else 0
