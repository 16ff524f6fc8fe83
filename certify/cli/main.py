"""``certify`` entry point: dispatch to one module per subcommand.

Each subcommand module exposes ``add_parser(subparsers) -> None`` and ``run(args) -> int``.
Exit codes (DESIGN.md): check: 0 certified, 1 not certified, 2 usage or input error,
3 inconclusive; other commands: 0 success, 2 usage or input error, others documented per command.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import Final, NoReturn

from certify.errors import CertifyError, OutputError, SpecError

__all__ = ["main", "entry", "EXIT_USAGE", "EXIT_OUTPUT", "EXIT_INTERRUPTED"]

EXIT_USAGE: Final = 2
#: An output could not be written (disk full, permission): earlier outputs are intact.
EXIT_OUTPUT: Final = 4
#: Interrupted (Ctrl-C): nothing partial was left behind.
EXIT_INTERRUPTED: Final = 130

#: subcommand name -> module under certify.cli
_COMMANDS: Final = {
    "check": "certify.cli.check_cmd",
    "simulate": "certify.cli.simulate_cmd",
    "reproduce": "certify.cli.reproduce_cmd",
    "verify": "certify.cli.verify_cmd",
    "proofs": "certify.cli.proofs_cmd",
    "validate": "certify.cli.validate_cmd",
    "campaign": "certify.cli.campaign_cmd",
}


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2, without a traceback."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"certify: {message}\n")
        raise SystemExit(EXIT_USAGE)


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
    except KeyboardInterrupt:
        sys.stderr.write("certify: interrupted; no partial output was written\n")
        return EXIT_INTERRUPTED


def entry() -> NoReturn:
    from certify.io.output import sigterm_as_interrupt

    with sigterm_as_interrupt():  # SIGTERM cleans up outputs like Ctrl-C (exit 130)
        code = main()
    sys.exit(code)
