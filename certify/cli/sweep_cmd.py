"""``certify sweep FILE --param P --from A --to B --steps N``: certified figures along a field.

Exit codes: 0 success (whatever the verdicts), 2 usage or input error (one stderr line naming
the option or field and the value; nothing written), 4 an output could not be written.
stdout: a table (or ``--format json``); ``--out DIR``: sweep.csv, sweep.json and (``--plot``,
the default with ``--out``) sweep.png, written atomically.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import TYPE_CHECKING, Any

from certify.errors import SpecError

if TYPE_CHECKING:
    from fractions import Fraction

#: the keys of certify.tuning.sweep.ALIASES, repeated so that ``certify --help`` imports no
#: numerics (tests/cli/test_startup.py pins them)
_ALIASES = ("D", "Delta", "M", "M_hat", "lambda", "sigma", "M_sigma", "epsilon", "nu", "mu0",
            "tau")

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:
    p = sub.add_parser("sweep", help="certified threshold, rate, T, Omega along one field",
                       description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("file", help="plant file (certify/plant@1 JSON)")
    p.add_argument("--param", required=True,
                   help=f"a JSON pointer (/D, /A/0/1, /K/1) or one of {', '.join(_ALIASES)}")
    p.add_argument("--from", dest="start", required=True, help="first value (exact text)")
    p.add_argument("--to", dest="stop", required=True, help="last value (exact text)")
    p.add_argument("--steps", type=int, default=10, help="number of values (default 10)")
    p.add_argument("--log", action="store_true", help="geometric spacing and a log axis")
    p.add_argument("--empirical", action="store_true",
                   help="also the coarsest Delta/M at which the switched law converges")
    p.add_argument("--no-coarsest", action="store_true",
                   help="skip the coarsest threshold over every design (halves the work)")
    p.add_argument("--seed", type=int, default=0, help="seed of the empirical search")
    p.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    p.add_argument("--out", metavar="DIR", help="write sweep.csv, sweep.json, sweep.png here")
    p.add_argument("--no-plot", action="store_true", help="no sweep.png")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--progress", action="store_true", help="progress bar even without a TTY")
    p.set_defaults(run=run)


def _number(option: str, text: str) -> Fraction:
    from certify.spec.numbers import parse_exact

    v = parse_exact(text)
    if isinstance(v, str):
        raise SpecError(option, "", text, v)
    return v


def run(args: argparse.Namespace) -> int:
    from certify.spec.reader import read_plant
    from certify.tuning.plantdoc import plain_document
    from certify.tuning.sweep import SweepOptions, resolve_pointer, sweep_rows, sweep_values
    from certify.tuning.sweep_output import csv_text, figure_png, sweep_document, table_text

    if args.workers < 1:
        raise SpecError("--workers", "", str(args.workers), "at least 1")
    plant = read_plant(args.file)
    doc = plain_document(plant.document)
    pointer = resolve_pointer(doc, args.param)
    if args.empirical and pointer not in ("/D", "/simulation/dt"):
        # before any numerics: a simulation grid too coarse is an input error (a swept D or dt
        # is refused where it makes the grid too coarse, by the empirical search itself)
        from certify.simulate.from_plant import file_cells

        file_cells(plant)
    opts = SweepOptions(pointer=pointer, start=_number("--from", args.start),
                        stop=_number("--to", args.stop), steps=args.steps, log=args.log,
                        empirical=args.empirical, coarsest=not args.no_coarsest,
                        seed=args.seed, workers=args.workers)
    n = len(sweep_values(opts))
    bar = None
    if args.progress or sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=n, desc="certify sweep", unit="value", file=sys.stderr, leave=False)
    try:
        rows = sweep_rows(doc, plant.source, opts, None if bar is None else bar.update)
    finally:
        if bar is not None:
            bar.close()
    settings = {"from": args.start, "to": args.stop, "steps": args.steps, "log": args.log,
                "empirical": args.empirical, "coarsest": not args.no_coarsest,
                "seed": args.seed}
    document = sweep_document(os.path.basename(args.file), pointer, rows, settings)
    if args.out:
        from certify.io.output import OutputDir

        with OutputDir(args.out) as out:
            out.write_text("sweep.csv", csv_text(rows))
            out.write_json("sweep.json", document)
            if not args.no_plot:
                name = json.dumps(os.path.basename(args.file))[1:-1][:60]
                title = f"certify sweep of {pointer} for {name}"
                out.write_bytes("sweep.png", figure_png(pointer, rows, args.log, title))
    if args.format == "json":
        sys.stdout.write(json.dumps(document, sort_keys=True, indent=2) + "\n")
    else:
        sys.stdout.write(table_text(pointer, rows))
    return 0
