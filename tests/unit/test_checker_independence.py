"""The checker is small and independent: its line count, its imports, and a run with every
numerics library blocked (it must work as a copy outside the certify package)."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

CHECKER = Path(__file__).resolve().parents[2] / "certify" / "checker"
ALLOWED = {"__future__", "fractions", "json", "hashlib", "math", "re", "dataclasses", "typing",
           "collections.abc", "functools"}
#: the aim was ~600 lines; the checker is ~730 lines of code for the theorem (the exp_bound
#: evidence check is the bulk) plus ~215 that re-derive sup |u0| when u0 is an expression (its
#: own parser and interval sin/cos/tan, u0expr.py); these bounds keep it reviewable in a sitting
#: (+20: the exact refutation by a Jordan chain, expbound.jordan; x^p at x = 0 for N0 = 0;
#: +20: values beyond 1e400, exp arguments it refuses, exact operations on exact points;
#: refutations beyond exp's range from e^x >= e^(2^20), within the same 1000;
#: +15: the partition's chord test with K_up-propagated errors and the P-norm tail, which
#: replaced the |Gh| <= 1 Taylor test and made the evidence of n = 4..8 plants cheap to check)
MAX_CODE_LINES = 1015
MAX_LINES = 1370  # +20 with the code lines above; +10 for those refutations; +20 the chord test


def _code_lines(path: Path) -> int:
    """Lines that are neither blank, comments, nor docstrings."""
    src = path.read_text()
    tree = ast.parse(src)
    doc = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and \
                isinstance(getattr(body[0], "value", None), ast.Constant) and \
                isinstance(body[0].value.value, str):
            doc.update(range(body[0].lineno, body[0].end_lineno + 1))
    return sum(1 for i, line in enumerate(src.splitlines(), 1)
               if line.strip() and not line.strip().startswith("#") and i not in doc)


def test_checker_size() -> None:
    files = sorted(CHECKER.glob("*.py"))
    code = sum(_code_lines(f) for f in files)
    total = sum(len(f.read_text().splitlines()) for f in files)
    print(f"checker: {code} code lines, {total} lines in all")  # recorded in proofs/README.md
    assert code <= MAX_CODE_LINES, code
    assert total <= MAX_LINES, total


def test_checker_imports_only_the_standard_library() -> None:
    for f in CHECKER.glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level > 0:  # relative: inside certify/checker only
                    continue
                names = [node.module or ""]
            else:
                continue
            for name in names:
                assert name in ALLOWED, f"{f.name} imports {name}"


def test_checker_runs_alone_with_numerics_blocked(tmp_path: Path) -> None:
    from test_certificate_roundtrip import ROOT, certificate

    pkg = tmp_path / "lonechecker"
    shutil.copytree(CHECKER, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    cert = tmp_path / "cert.json"
    cert.write_text(certificate(str(ROOT / "examples" / "paper_as_printed.json")))
    code = (
        "import sys\n"
        "for m in ('flint', 'numpy', 'mpmath', 'scipy', 'sympy', 'certify'):\n"
        "    sys.modules[m] = None\n"
        "from lonechecker.verify import verify_bytes\n"
        f"o = verify_bytes(open({str(cert)!r}, 'rb').read())\n"
        "print(o.status)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "accepted", out.stderr
