"""``certify reproduce paper``: regenerate the paper's Figs. 2-4 into a directory.

Writes ``<figure>.png``, ``<figure>.csv``, ``summary.json`` and ``README.md`` (as printed, with
the theorem's constants when ``certify check`` gives them, several tau) atomically.  Exit codes:
0 success, 2 usage error, 4 an output could not be written.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:
    p = sub.add_parser("reproduce", help="reproduce a paper's figures",
                       description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("what", choices=("paper",))
    p.add_argument("--out", default="reports/paper")
    p.add_argument("--tau", type=float, action="append", default=None,
                   help="a tau for Fig. 2 (repeatable; default 0.1 0.25 0.5 0.75 1 2)")
    p.add_argument("--progress", action="store_true")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    taus = tuple(args.tau) if args.tau else None
    if taus is not None and not all(t > 0 and math.isfinite(t) for t in taus):
        sys.stderr.write(f"certify reproduce: --tau {taus}: each tau must be > 0\n")
        return 2
    from certify.io.output import OutputDir
    from certify.simulate.output import summary_json
    from certify.simulate.paper import TAUS, csv_text, figure_bytes, paper_plant, reproduce
    from certify.simulate.paper_readme import readme_text

    show = args.progress or sys.stderr.isatty()

    def say(msg: str) -> None:
        if show:
            sys.stderr.write(f"certify reproduce: {msg}\n")

    figs, facts = reproduce(paper_plant(), taus or TAUS, say)
    with OutputDir(args.out) as out:
        for f in figs:
            out.write_bytes(f"{f.key}.png", figure_bytes(f))
            out.write_text(f"{f.key}.csv", csv_text(f.tr, 2))
        summ = {"figures": {f.key: f.summary for f in figs}, "facts": facts}
        out.write_text("summary.json", summary_json(summ))
        out.write_text("README.md", readme_text(figs, facts))
    sys.stdout.write(f"wrote {len(figs)} figures, data and README.md to {args.out}\n")
    return 0
