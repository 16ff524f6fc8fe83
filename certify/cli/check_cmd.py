"""``certify check FILE [FILE ...]``: the verdict of Theorem 1 or 2 for each plant file.

Exit codes: 0 certified, 1 not certified, 2 usage or input error, 3 inconclusive,
4 an output could not be written.  With several files: each report, then a summary table; the
exit code is the worst over the files, in the order 0 (certified) < 3 (inconclusive) < 1 (not
certified) < 2 (a file could not be read) < 4; ``--jobs N`` checks N files at a time.

Advice (each lever's estimated effect, docs/advice.md) is shown by default in the text format
whenever the verdict is not "certified" or a practicality note fires; ``--no-advice`` turns it
off, ``--advice`` forces it (also into the ``--out`` reports of ``--format json|md``).  The
advice modules are imported only then; the certificate never carries advice.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from dataclasses import dataclass
from typing import Any

from certify.spec.limits import validate_precision_bits

__all__ = ["add_parser", "run", "worst_exit_code", "SEVERITY", "DEFAULT_PREC_CAP", "ADVICE_ON",
           "ADVICE_OFF", "ADVICE_DUE", "wants_advice"]

#: --advice modes: always, never, by default when due (text format; see the module docstring)
ADVICE_ON, ADVICE_OFF, ADVICE_DUE = "on", "off", "due"

#: exit codes from best to worst (the exit code of a multi-file check is the worst)
SEVERITY = (0, 3, 1, 2, 4)

#: certify.check.DEFAULT_PREC_CAP, repeated so that ``certify --help`` imports no numerics
#: (tests/cli/test_startup.py pins the two equal)
DEFAULT_PREC_CAP = 4096


def add_parser(sub: Any) -> None:
    p = sub.add_parser("check", help="decide the hypotheses of Theorem 1/2 for plant files")
    p.add_argument("files", nargs="+", metavar="FILE", help="plant files (certify/plant@1 JSON)")
    p.add_argument("--format", choices=("text", "json", "md"), default="text",
                   help="output on stdout (json: the certificate; several files: a list)")
    p.add_argument("--out", metavar="DIR", help="also write certificate.json and report.md/.txt "
                   "here (several files: one subdirectory each)")
    p.add_argument("--max-prec", type=int, default=DEFAULT_PREC_CAP, metavar="BITS",
                   help=f"precision cap in bits (default {DEFAULT_PREC_CAP})")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="check N files in parallel (processes; default 1)")
    adv = p.add_mutually_exclusive_group()
    adv.add_argument("--advice", dest="advice", action="store_const", const=ADVICE_ON,
                     default=ADVICE_DUE,
                     help="always estimate each lever's effect (step, M, K, D, tau), also into "
                          "the --out reports of --format json|md (default: in the text format "
                          "when not certified or a practicality note fires)")
    adv.add_argument("--no-advice", dest="advice", action="store_const", const=ADVICE_OFF,
                     help="never estimate the levers' effects")
    p.set_defaults(run=run)


def worst_exit_code(codes: list[int]) -> int:
    return max(codes, key=lambda c: SEVERITY.index(c) if c in SEVERITY else len(SEVERITY))


@dataclass(frozen=True)
class _One:
    file: str
    code: int
    stdout: str = ""
    text: str = ""
    md: str = ""
    cert: str = ""
    error: str = ""  # one line (an input error) when code == 2
    verdict: str = ""
    summary: str = ""


def _summary_cell(result: Any) -> str:
    failed = [c.id for c in result.checks if c.verdict.value == "false"]
    if failed:
        return "fails: " + ", ".join(failed)
    rate = result.constants.get("rate")
    if rate is not None and rate.meaningful and rate.mid is not None:
        return f"rate {rate.mid:.3g}/s"
    return str(result.reason)[:60]


def wants_advice(result: Any, fmt: str, want_files: bool, advice: str) -> bool:
    """Whether to add the levers' effects to this result (for the reports, not the certificate)."""
    if advice == ADVICE_ON:
        return fmt != "json" or want_files
    if advice == ADVICE_DUE and fmt == "text":
        from certify.advice import advice_is_due

        return advice_is_due(result)
    return False


def check_one(file: str, fmt: str, prec: int, want_files: bool, advice: str) -> _One:
    """Check one file; never raises for a bad file (its code is 2 with the message).

    ``advice`` is ADVICE_ON, ADVICE_OFF or ADVICE_DUE."""
    from certify.api.check import with_advice
    from certify.check import run_check
    from certify.errors import SpecError
    from certify.render.markdown import render_markdown
    from certify.render.text import render_text
    from certify.spec.reader import read_plant

    try:
        plant = read_plant(file)
    except SpecError as exc:
        return _One(file, 2, error=f"certify: {exc}")
    result = run_check(plant, prec_cap=prec)
    if wants_advice(result, fmt, want_files, advice):
        result = with_advice(result)
    cert = ""
    if fmt == "json" or want_files:
        from certify.certificate.writer import to_json

        cert = to_json(result)
    text = render_text(result) if fmt == "text" or want_files else ""
    md = render_markdown(result) if fmt == "md" or want_files else ""
    out = {"text": text, "md": md, "json": cert}[fmt]
    return _One(file, result.verdict.exit_code, out, text, md, cert, "",
                result.verdict.value, _summary_cell(result))


def _write(one: _One, directory: str) -> None:
    from certify.io.output import OutputDir

    with OutputDir(directory) as out:
        out.write_text("report.md", one.md)
        out.write_text("report.txt", one.text)
        out.publish_last("certificate.json", one.cert)


def _table(ones: list[_One]) -> str:
    w = max(len(o.file) for o in ones)
    lines = ["", f"Summary ({len(ones)} files):", f"  {'file':<{w}}  exit  verdict          "]
    for o in ones:
        verdict = o.verdict or "input error"
        detail = o.summary or o.error.removeprefix("certify: ")
        lines.append(f"  {o.file:<{w}}  {o.code:<4}  {verdict:<15}  {detail}")
    return "\n".join(lines) + "\n"


def _run_all(args: argparse.Namespace, want_files: bool) -> list[_One]:
    from certify.cli.feedback import bar, status

    todo = [(f, args.format, args.max_prec, want_files, args.advice) for f in args.files]
    if args.jobs > 1 and len(todo) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=min(args.jobs, len(todo))) as pool:
            futures = [pool.submit(check_one, *t) for t in todo]
            return [f.result() for f in bar(futures, "certify check", len(futures))]
    if len(todo) == 1:
        slow = want_files or args.format == "json"
        advising = args.format == "text" and args.advice != ADVICE_OFF  # the levers: seconds
        what = ("checking and writing the certificate" if slow else
                "checking (and estimating the levers' effects when due)")
        with status(f"certify check: {what}") if slow or advising \
                else contextlib.nullcontext():
            return [check_one(*todo[0])]
    return [check_one(*t) for t in bar(todo, "certify check", len(todo))]


def run(args: argparse.Namespace) -> int:

    validate_precision_bits(args.max_prec)
    if args.jobs < 1:
        sys.stderr.write(f"certify check: --jobs = {args.jobs}: needs at least 1\n")
        return 2
    many = len(args.files) > 1
    ones = _run_all(args, args.out is not None)
    if not many and ones[0].code == 2:
        sys.stderr.write(ones[0].error + "\n")
        return 2
    for i, one in enumerate(ones):
        if args.out and one.code != 2:
            stem = os.path.splitext(os.path.basename(one.file))[0] or "plant"
            _write(one, os.path.join(args.out, f"{i + 1:02d}-{stem}") if many else args.out)
    if args.format == "json" and many:
        docs = [{"file": o.file, "exit_code": o.code, "verdict": o.verdict or "input-error",
                 "certificate": json.loads(o.cert) if o.cert else None,
                 "error": o.error or None} for o in ones]
        sys.stdout.write(json.dumps({"format": "certify/check-list@1", "results": docs},
                                    sort_keys=True, indent=1, ensure_ascii=True) + "\n")
    else:
        for one in ones:
            if one.code == 2:
                sys.stderr.write(one.error + "\n")
            elif many and args.format != "json":
                sys.stdout.write(f"==> {one.file} <==\n{one.stdout}\n")
            else:
                sys.stdout.write(one.stdout)
        if many and args.format != "json":
            sys.stdout.write(_table(ones))
    return worst_exit_code([o.code for o in ones])
