"""``certify`` entry point: dispatch to one module per subcommand.

Each subcommand module exposes ``add_parser(subparsers) -> None`` and ``run(args) -> int``.
Exit codes (README.md, "Exit codes"): check: 0 certified, 1 not certified, 2 usage or input
error, 3 inconclusive, 4 an output could not be written; other commands: 0 success, 2 usage or
input error, others documented per command.  Every command: 70 an internal error (a bug: one
stderr line asking for a report, never a traceback, never read as a verdict), 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from typing import Any, Final, NoReturn

from certify.errors import CertifyError, OutputError, SpecError

__all__ = ["main", "entry", "EXIT_USAGE", "EXIT_OUTPUT", "EXIT_INTERNAL", "EXIT_INTERRUPTED"]

EXIT_USAGE: Final = 2
#: An output could not be written (disk full, permission): earlier outputs are intact.
EXIT_OUTPUT: Final = 4
#: An unexpected exception inside certify (like sysexits' EX_SOFTWARE): a bug, never a verdict.
EXIT_INTERNAL: Final = 70
#: Interrupted (Ctrl-C): nothing partial was left behind.
EXIT_INTERRUPTED: Final = 130

#: subcommand name -> module under certify.cli
_COMMANDS: Final = {
    "check": "certify.cli.check_cmd",
    "simulate": "certify.cli.simulate_cmd",
    "reproduce": "certify.cli.reproduce_cmd",
    "verify": "certify.cli.verify_cmd",
    "proofs": "certify.cli.proofs_cmd",
    "report": "certify.cli.report_cmd",
    "validate": "certify.cli.validate_cmd",
    "campaign": "certify.cli.campaign_cmd",
    "tune": "certify.cli.tune_cmd",
    "sweep": "certify.cli.sweep_cmd",
}


def _terminal_columns() -> int:
    """``shutil.get_terminal_size().columns`` without importing shutil (and with it bz2 and
    lzma, ~4 ms of every start): $COLUMNS if positive, else the terminal's width, else 80."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns or 80


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2, without a traceback."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"certify: {message}\n")
        raise SystemExit(EXIT_USAGE)

    def _get_formatter(self) -> argparse.HelpFormatter:
        # argparse builds one on every add_argument; its default width imports shutil
        make: Any = self.formatter_class
        formatter: argparse.HelpFormatter = make(prog=self.prog, width=_terminal_columns() - 2)
        return formatter


def _build(only: str | None = None) -> argparse.ArgumentParser:
    """The parser; with ``only``, import just that subcommand's module (fast start-up: the
    simulator's numba is not loaded by ``certify check``)."""
    parser = _Parser(prog="certify", description="Rigorous certificates for switched predictor "
                     "feedback under quantization (Koudohode & Bekiaris-Liberis).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    names = [only] if only is not None else list(_COMMANDS)
    for modname in (_COMMANDS[n] for n in names):
        try:
            mod = importlib.import_module(modname)
        except ModuleNotFoundError as exc:
            if exc.name == modname:
                continue  # subcommand not built yet
            raise
        mod.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; its exit code (see the module docstring)."""
    try:
        return _main(argv)
    except KeyboardInterrupt:
        sys.stderr.write("certify: interrupted; no partial output was written\n")
        return EXIT_INTERRUPTED
    except Exception as exc:  # noqa: BLE001 - any bug becomes exit 70 and one line, by design
        what = "".join(c if c.isprintable() else repr(c)[1:-1] for c in " ".join(
            str(exc).split())[:200])  # one printable line, whatever the message holds
        sys.stderr.write(f"certify: internal error ({type(exc).__name__}: {what}); this is a "
                         "bug, please report it with the command and input file\n")
        return EXIT_INTERNAL


def _main(argv: Sequence[str] | None) -> int:
    args_list = list(sys.argv[1:] if argv is None else argv)
    first = args_list[0] if args_list else None
    parser = _build(first if first in _COMMANDS else None)
    try:
        args = parser.parse_args(args_list)
    except SystemExit as exc:
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    try:
        rc: int = args.run(args)
        return rc
    except SpecError as exc:
        sys.stderr.write(f"certify: {exc}\n")
        return EXIT_USAGE
    except OutputError as exc:
        sys.stderr.write(f"certify: {exc}\n")
        return EXIT_OUTPUT
    except CertifyError as exc:
        sys.stderr.write(f"certify: {exc}\n")
        return EXIT_USAGE


def entry() -> NoReturn:
    from certify.cli.process_exit import exit_process
    from certify.io.output import sigterm_as_interrupt

    with sigterm_as_interrupt():  # SIGTERM cleans up outputs like Ctrl-C (exit 130)
        code = main()
    exit_process(code)  # without the interpreter's teardown when it has nothing to do
