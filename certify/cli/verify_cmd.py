"""``certify verify CERT``: re-check a certificate with the independent checker.

Exit codes: 0 accepted, 1 rejected (the first failing item is named), 2 malformed certificate or
usage error.  The checker (:mod:`certify.checker`) reads only the certificate.
"""

from __future__ import annotations

import argparse
import os
import stat
import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # imported when run, so that ``certify --help`` stays light
    from certify.checker.verify import Outcome

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:
    p = sub.add_parser("verify", help="re-check a certificate (certify/certificate@1)")
    p.add_argument("cert", help="certificate file (or - for stdin)")
    p.set_defaults(run=run)


def _read(path: str) -> bytes | Outcome:
    from certify.checker.verify import MAX_BYTES, Outcome

    if path == "-":
        return sys.stdin.buffer.read(MAX_BYTES + 1)
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):
            return Outcome("malformed", "", f"{path}: not a regular file")
        with open(path, "rb") as fh:
            return fh.read(MAX_BYTES + 1)
    except OSError as exc:
        return Outcome("malformed", "", f"{path}: cannot read ({exc.strerror})")


def run(args: argparse.Namespace) -> int:
    from certify.checker.verify import Outcome, verify_bytes

    data = _read(args.cert)
    from certify.cli.feedback import status

    with status("certify verify: re-checking the certificate"):
        out = data if isinstance(data, Outcome) else verify_bytes(data)
    if out.status == "accepted":
        sys.stdout.write(f"accepted: {args.cert}: {out.message}\n")
    elif out.status == "rejected":
        sys.stdout.write(f"rejected: {out.item}\n")
        sys.stderr.write(f"certify verify: {out.message}\n")
    else:
        sys.stdout.write("malformed\n")
        sys.stderr.write(f"certify verify: malformed certificate: {out.message}\n")
    return out.exit_code
