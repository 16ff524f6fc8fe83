"""``certify proofs``: run the paper's proof obligations (proofs/) and print the table.

Every step of every lemma and theorem is listed in ``proofs/steps.json`` with how it is checked:
``machine-checked`` (sympy / exact, a pytest in proofs/), ``checked numerically`` (a pytest on
examples), ``checked by certify verify`` (an inequality on the constants of a given plant,
re-derived by the checker for each certificate) or ``prose only`` (argued in proofs/*.md).
The pytest-backed steps are run (one pytest process) unless ``--no-run``.

Exit codes: 0 every run step passed, 1 a step failed, 2 proofs/ not found (an installed copy
without the source tree) or usage error.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["add_parser", "run", "proofs_dir", "load_steps", "render"]

_PYTEST_STATUSES = ("machine-checked", "checked numerically")


def add_parser(sub: Any) -> None:
    p = sub.add_parser("proofs", help="run the proof obligations and print the table")
    p.add_argument("--format", choices=("text", "md"), default="text")
    p.add_argument("--no-run", action="store_true", help="print the table without running")
    p.set_defaults(run=run)


def proofs_dir() -> Path | None:
    from pathlib import Path

    d = Path(__file__).resolve().parents[2] / "proofs"
    return d if (d / "steps.json").is_file() else None


def load_steps(d: Path) -> list[tuple[str, str, str, str]]:
    raw = json.loads((d / "steps.json").read_text(encoding="utf-8"))
    return [(str(a), str(b), str(c), str(e)) for a, b, c, e in raw]


def _run_pytest(d: Path, tests: list[str]) -> dict[str, str]:
    """test id ("proofs/test_<step>.py::name") -> "passed" | "failed"."""
    import subprocess  # here, not at the top: ``certify --help`` imports every command
    import tempfile
    import xml.etree.ElementTree as ET  # noqa: S405 - parses the junit file pytest wrote now

    files = sorted({t.split("::")[0] for t in tests})
    with tempfile.TemporaryDirectory() as tmp:
        xml = os.path.join(tmp, "junit.xml")
        argv = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                "-W", "ignore::DeprecationWarning", f"--junitxml={xml}", *files]
        # fixed argv: this Python running pytest on our own proof files
        subprocess.run(argv, cwd=d.parent, capture_output=True, text=True,  # noqa: S603
                       check=False)
        if not os.path.exists(xml):
            return {}
        out: dict[str, str] = {}
        for case in ET.parse(xml).getroot().iter("testcase"):  # noqa: S314 - our own file
            mod = case.get("classname", "").replace(".", "/")
            key = f"{mod}.py::{case.get('name', '')}"
            bad = any(c.tag in ("failure", "error", "skipped") for c in case)
            out[key] = "failed" if bad else "passed"
        return out


def render(steps: list[tuple[str, str, str, str]], results: dict[str, str] | None,
           fmt: str) -> str:
    head = ["proof", "step", "status", "where"] + (["result"] if results is not None else [])
    rows = []
    for proof, step, status, where in steps:
        row = [proof, step, status, where]
        if results is not None:
            row.append(results.get(where, "not run") if status in _PYTEST_STATUSES else "-")
        rows.append(row)
    if fmt == "md":
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
        return "\n".join(lines) + "\n"
    lines = []
    for r in rows:
        lines.append(f"{r[0]:<11} {r[2]:<26} {r[1]}")
        lines.append(f"{'':<11} {'':<26} -> {r[3]}" + (f"  [{r[4]}]" if len(r) > 4 else ""))
    counts: dict[str, int] = {}
    for s in steps:
        counts[s[2]] = counts.get(s[2], 0) + 1
    lines.append("; ".join(f"{v} {k}" for k, v in sorted(counts.items())))
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    d = proofs_dir()
    if d is None:
        sys.stderr.write("certify proofs: proofs/ not found (run from a source checkout)\n")
        return 2
    steps = load_steps(d)
    results = None
    if not args.no_run:
        from certify.cli.feedback import status

        with status("certify proofs: running the proof obligations"):
            results = _run_pytest(d, [w for _, _, s, w in steps if s in _PYTEST_STATUSES])
    sys.stdout.write(render(steps, results, args.format))
    if results is None:
        return 0
    failed = [w for _, _, s, w in steps if s in _PYTEST_STATUSES and results.get(w) != "passed"]
    if failed:
        sys.stderr.write(f"certify proofs: {len(failed)} step(s) not passed: {failed[0]}\n")
        return 1
    return 0
