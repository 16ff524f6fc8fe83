"""``certify validate FILE``: the theorem's and lemmas' claims along a simulated trajectory.

Check the plant, simulate the switched law over several zoom-in intervals (or ``--horizon``),
evaluate every claim (docs/validation.md).  Exit codes: 0 every applicable claim holds (beyond
the simulation's error estimate), 1 a claim is violated (beyond it), 2 usage or input error,
3 no claim applies, 4 an output could not be written, 5 no claim is violated but one is only
within the error estimate (neither confirmed nor refuted at this dt).  stdout: the table
(text) or the JSON report; ``--out DIR`` writes validation.json (and with ``--plot``
norm_bounds.png and .pdf) atomically.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from certify.render.escape import text_safe

__all__ = ["add_parser", "run", "render_table"]

_MARK = {"holds": "\u2713", "violated": "\u2717", "within-error": "?",
         "not-applicable": "\u2013"}


def add_parser(sub: Any) -> None:
    p = sub.add_parser("validate", help="the theorem's claims along a simulated trajectory",
                       description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("file", help="plant file (certify/plant@1 JSON)")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--out", metavar="DIR", help="write validation.json (and the figure) here")
    p.add_argument("--plot", action="store_true",
                   help="with --out: norm_bounds.png and norm_bounds.pdf")
    p.add_argument("--horizon", type=float, default=None,
                   help="simulated time (default: t0 bound + 4 T)")
    p.add_argument("--dt", type=float, default=None, help="time step (default: the file's)")
    p.add_argument("--no-error-estimate", action="store_true",
                   help="skip the half-step rerun (any excess then counts as a violation)")
    p.set_defaults(run=run)


def _fail(msg: str) -> int:
    sys.stderr.write(f"certify validate: {msg}\n")
    return 2


def _g(v: Any) -> str:
    return "-" if v is None else f"{v:.4g}"


def render_table(d: dict[str, Any]) -> str:
    """The text report of a validation JSON dict."""
    lines = [f"plant      {text_safe(str(d['plant']))}",
             f"verdict    {d['verdict']} (Theorem {d['theorem']})",
             f"simulated  horizon {d['horizon']:g}, dt {d['dt']:g} (N = {d['N']}); t0 = "
             f"{'never' if d['t0'] is None else format(d['t0'], 'g')}; error estimate: "
             f"{d['error_estimate']}", "",
             f"  {'claim':<20} {'max lhs/rhs':>12} {'worst t':>9} {'lhs':>11} {'rhs':>11} "
             f"{'error est.':>10}  paper"]
    for c in d["claims"]:
        lines.append(f"{_MARK[c['status']]} {c['id']:<20} {_g(c['max_ratio']):>12} "
                     f"{_g(c['worst_t']):>9} {_g(c['lhs']):>11} {_g(c['rhs']):>11} "
                     f"{_g(c['error_estimate']):>10}  {c['paper_ref']}")
        if c["reason"]:
            lines.append(f"    {c['reason']}")
    lines.append("")
    lines.extend(f"note: {n}" for n in d["notes"])
    lines.append(f"{_MARK['holds']} holds  {_MARK['violated']} violated  "
                 f"{_MARK['within-error']} within the error estimate (undecided)  "
                 f"{_MARK['not-applicable']} not applicable   (float simulation against "
                 "rigorous constants: an estimate, not a proof)")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    for name in ("horizon", "dt"):
        v = getattr(args, name)
        if v is not None and not (v > 0 and math.isfinite(v)):
            return _fail(f"--{name} = {v}: must be a positive number")
    if args.plot and args.out is None:
        return _fail("--plot needs --out DIR")
    from certify.spec.reader import read_plant  # here: certify --help loads no numerics

    plant = read_plant(args.file)
    from certify.validate import ValidationOptions, validate_plant
    from certify.validate.run import ValidationInputError

    opts = ValidationOptions(horizon=args.horizon, dt=args.dt,
                             error_estimate=not args.no_error_estimate)
    if sys.stderr.isatty():
        sys.stderr.write("certify validate: checking and simulating...\n")
    try:
        report = validate_plant(plant, None, opts)
    except ValidationInputError as exc:
        return _fail(str(exc))
    d = report.to_json()
    if args.out is not None:
        from certify.io.output import OutputDir, json_bytes

        with OutputDir(args.out) as out:
            if args.plot and report.curves is not None:
                from certify.figures.norm_bounds import norm_bounds_figure

                title = plant.name
                for fmt in ("png", "pdf"):
                    out.write_bytes(f"norm_bounds.{fmt}", norm_bounds_figure(
                        report.curves, report.theorem, title, fmt=fmt))
            out.write_bytes("validation.json", json_bytes(d))
    sys.stdout.write(json.dumps(d, sort_keys=True, indent=2) + "\n" if args.format == "json"
                     else render_table(d))
    return report.exit_code
