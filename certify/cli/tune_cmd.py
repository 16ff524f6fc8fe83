"""``certify tune FILE``: the design parameters that certify a plant best, certified.

The float search proposes; ``run_check`` on the written plant decides.  Exit codes: 0 the tuned
plant is certified, 1 no design found that certifies it (the output says the best threshold),
2 usage or input error, 3 inconclusive, 4 an output could not be written.  stdout: the summary
(text, or JSON with sorted keys); ``--out FILE`` writes the tuned plant file atomically, and
only when it is certified.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Any

#: the values of certify.tuning.problem.Objective, repeated so that ``certify --help`` imports
#: no numerics (tests/cli/test_startup.py pins them)
_OBJECTIVES = ("rate", "coarsest")

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:
    p = sub.add_parser("tune", help="search lambda, sigma, M_sigma, epsilon, nu (and K); certify",
                       description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("file", help="plant file (certify/plant@1 JSON)")
    p.add_argument("--objective", choices=_OBJECTIVES, default="rate",
                   help="rate: largest |ln Omega|/T for the plant's quantizer (default); "
                        "coarsest: largest Delta/M the theorem certifies (sets Delta)")
    p.add_argument("--tune-gain", action="store_true",
                   help="also choose K (pole placement over a family of spectra)")
    p.add_argument("--empirical", action="store_true",
                   help="also bisect the coarsest Delta/M at which the switched law still "
                        "converges in simulation (the theorem's conservatism)")
    p.add_argument("--no-bound", action="store_true", help="skip the rigorous upper bound")
    p.add_argument("--seed", type=int, default=0, help="seed of the empirical search")
    p.add_argument("--out", metavar="FILE", help="write the tuned plant file here")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--progress", action="store_true", help="progress bar even without a TTY")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from certify.spec.reader import read_plant
    from certify.tuning.problem import Objective
    from certify.tuning.report import tune_summary, tune_text
    from certify.tuning.tune import TuneOptions, tune_plant

    plant = read_plant(args.file)
    if args.empirical:  # before any numerics: a simulation grid too coarse is an input error
        from certify.simulate.from_plant import file_cells

        file_cells(plant)
    show = args.progress or sys.stderr.isatty()
    bar = None
    if show:
        from tqdm import tqdm

        bar = tqdm(desc="certify tune", unit="sigma", file=sys.stderr, leave=False)
    try:
        options = TuneOptions(objective=Objective(args.objective), tune_gain=args.tune_gain,
                              bound=not args.no_bound,
                              progress=None if bar is None else bar.update)
        outcome = tune_plant(plant, options)
        empirical = None
        if args.empirical and outcome.certified:
            from certify.tuning.empirical import EmpiricalOptions, estimate_empirical_threshold

            empirical = estimate_empirical_threshold(outcome.plant, outcome.result,
                                                     EmpiricalOptions(seed=args.seed))
    finally:
        if bar is not None:
            bar.close()
    summary = tune_summary(outcome, empirical)
    if args.out and not outcome.certified:
        sys.stderr.write(f"certify tune: {args.out} not written: no tuned design is certified "
                         f"({outcome.result.verdict.value})\n")
    elif args.out:
        from certify.io.output import OutputDir
        from certify.tuning.plantdoc import document_bytes

        folder, name = os.path.split(os.path.abspath(args.out))
        with OutputDir(folder) as out:
            out.write_bytes(name, document_bytes(outcome.document))
    if args.format == "json":
        sys.stdout.write(json.dumps(summary, sort_keys=True, indent=2) + "\n")
    else:
        sys.stdout.write(tune_text(summary))
    return outcome.result.verdict.exit_code
