"""``certify report FILE``: a check (and optionally a simulation, a campaign) as a document.

Writes into ``--out DIR`` atomically: ``report.md`` (``--format md``, figures as PNG) or
``report.tex`` (``--format tex``, figures as PDF; ``--fragment``: ``report-fragment.tex``
without preamble), ``report.pdf`` with ``--pdf`` when pdflatex is on PATH, and the certificate
``certificate.json`` whose SHA-256 the report quotes.  Without ``--out`` the document goes to
stdout.  Exit codes: 0 written, 2 usage or input error, 4 an output could not be written,
5 pdflatex failed (nothing written).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from typing import Any

__all__ = ["add_parser", "run", "command_line", "EXIT_PDF"]

EXIT_PDF = 5


def add_parser(sub: Any) -> None:
    p = sub.add_parser("report", help="write a Markdown or LaTeX report of a check",
                       description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("file", help="plant file (certify/plant@1 JSON)")
    p.add_argument("--format", choices=("md", "tex"), default="md")
    p.add_argument("--fragment", action="store_true",
                   help="LaTeX only: a section and tables to \\input, no preamble")
    p.add_argument("--pdf", action="store_true", help="also compile report.pdf (pdflatex)")
    p.add_argument("--out", metavar="DIR", default=None, help="output directory")
    p.add_argument("--simulate", action="store_true",
                   help="add the closed-loop figures of a simulation (float estimate)")
    p.add_argument("--campaign", metavar="DIR", default=None,
                   help="add the summary of a campaign directory (summary.json)")
    p.add_argument("--tune", action="store_true",
                   help="add what certify tune finds (rate and coarsest designs, upper bound)")
    p.add_argument("--max-prec", type=int, default=None, metavar="BITS",
                   help="precision cap in bits (default: certify check's)")
    p.add_argument("--no-advice", action="store_true",
                   help="leave out the Advice section (each lever's estimated effect; by "
                        "default there when not certified or a practicality note fires)")
    p.set_defaults(run=run)


def command_line(args: argparse.Namespace) -> str:
    """The command, rebuilt from the parsed options in a fixed order (deterministic)."""
    argv = ["certify", "report", args.file, "--format", args.format]
    for flag in ("fragment", "pdf", "simulate", "tune", "no_advice"):
        if getattr(args, flag, False):  # callers may build the namespace without --tune
            argv.append(f"--{flag.replace('_', '-')}")
    if args.campaign is not None:
        argv += ["--campaign", args.campaign]
    if args.max_prec is not None:
        argv += ["--max-prec", str(args.max_prec)]
    if args.out is not None:
        argv += ["--out", args.out]
    return shlex.join(argv)


def _fail(msg: str, code: int = 2) -> int:
    sys.stderr.write(f"certify report: {msg}\n")
    return code


def run(args: argparse.Namespace) -> int:
    from certify.check import DEFAULT_PREC_CAP
    from certify.report.render import Format
    from certify.spec.limits import validate_precision_bits

    max_prec = DEFAULT_PREC_CAP if args.max_prec is None else args.max_prec
    validate_precision_bits(max_prec)
    if args.fragment and args.format != "tex":
        return _fail("--fragment needs --format tex")
    if args.pdf and (args.format != "tex" or args.fragment):
        return _fail("--pdf needs --format tex (a standalone document)")
    if args.out is None and (args.pdf or args.simulate or args.campaign is not None):
        return _fail("--pdf, --simulate and --campaign need --out DIR (they write files)")
    fmt = Format.MD if args.format == "md" else (Format.FRAGMENT if args.fragment else Format.TEX)
    from certify.report.assemble import ReportRequest, assemble

    if args.simulate and sys.stderr.isatty():
        sys.stderr.write("certify report: simulating and validating the claims (float "
                         "estimate; the first run compiles the kernel)...\n")

    files = assemble(ReportRequest(args.file, fmt, max_prec, command_line(args),
                                   args.simulate, args.campaign, getattr(args, "tune", False),
                                   not getattr(args, "no_advice", False)))
    if args.out is None:
        sys.stdout.write(files.document)
        return 0
    pdf: bytes | None = None
    if args.pdf:
        from certify.report.pdf import compile_pdf, pdflatex_path

        exe = pdflatex_path()
        if exe is None:
            sys.stderr.write("certify report: --pdf: pdflatex is not on PATH; wrote the .tex "
                             "only\n")
        else:
            res = compile_pdf(files.document, files.figures, exe)
            if res.pdf is None:
                return _fail(f"pdflatex failed, nothing written: {res.message}", EXIT_PDF)
            pdf = res.pdf
    from certify.io.output import OutputDir

    with OutputDir(args.out) as out:
        for name in sorted(files.figures):
            out.write_bytes(name, files.figures[name])
        out.write_text(files.document_name, files.document)
        if pdf is not None:
            out.write_bytes("report.pdf", pdf)
        out.publish_last("certificate.json", files.certificate)
    sys.stdout.write(f"wrote {out.target(files.document_name)}"
                     + (" and report.pdf" if pdf is not None else "") + "\n")
    return 0
