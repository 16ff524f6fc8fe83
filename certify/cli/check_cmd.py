"""``certify check FILE``: the verdict of Theorem 1 or 2 for one plant file.

Exit codes: 0 certified, 1 not certified, 2 usage or input error, 3 inconclusive,
4 an output could not be written.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["add_parser", "run"]

#: certify.check.DEFAULT_PREC_CAP, repeated so that ``certify --help`` imports no numerics
#: (tests/cli/test_startup.py pins the two equal)
DEFAULT_PREC_CAP = 4096


def add_parser(sub: Any) -> None:
    p = sub.add_parser("check", help="decide the hypotheses of Theorem 1/2 for a plant file")
    p.add_argument("file", help="plant file (certify/plant@1 JSON)")
    p.add_argument("--format", choices=("text", "json", "md"), default="text",
                   help="output on stdout (json: the certificate)")
    p.add_argument("--out", metavar="DIR", help="also write certificate.json and report.md here")
    p.add_argument("--max-prec", type=int, default=DEFAULT_PREC_CAP, metavar="BITS",
                   help=f"precision cap in bits (default {DEFAULT_PREC_CAP})")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from certify.check import run_check
    from certify.spec.limits import validate_precision_bits
    from certify.spec.reader import read_plant

    validate_precision_bits(args.max_prec)
    plant = read_plant(args.file)
    result = run_check(plant, prec_cap=args.max_prec)
    from certify.render.markdown import render_markdown
    from certify.render.text import render_text

    if args.format == "text":
        out_text = render_text(result)
    elif args.format == "md":
        out_text = render_markdown(result)
    else:
        from certify.certificate.writer import to_json

        out_text = to_json(result)
    if args.out:
        from certify.certificate.writer import to_json as cert_json
        from certify.io.output import OutputDir

        # one result, three renderings: the certificate is a formatting of the same result
        cert = out_text if args.format == "json" else cert_json(result)
        with OutputDir(args.out) as out:
            out.write_text("report.md", render_markdown(result))
            out.write_text("report.txt", render_text(result))
            out.publish_last("certificate.json", cert)
    sys.stdout.write(out_text)
    return result.verdict.exit_code
