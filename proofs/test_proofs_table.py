"""The steps table: every pytest-backed step names an existing test, and proofs/README.md shows
the current table (regenerate with `certify proofs --no-run --format md`)."""

from __future__ import annotations

import ast
from pathlib import Path

from certify.cli.proofs_cmd import load_steps, proofs_dir, render

ROOT = Path(__file__).resolve().parents[1]


def test_every_checked_step_names_a_test() -> None:
    d = proofs_dir()
    assert d is not None
    steps = load_steps(d)
    assert len(steps) >= 40
    for _, _, status, where in steps:
        assert status in ("machine-checked", "checked numerically", "checked by certify verify",
                          "prose only")
        if status in ("machine-checked", "checked numerically"):
            path, name = where.split("::")
            tree = ast.parse((ROOT / path).read_text())
            assert name in {f.name for f in tree.body if isinstance(f, ast.FunctionDef)}, where
        elif status == "prose only":
            assert (ROOT / where).is_file(), where


def test_readme_has_the_current_table() -> None:
    d = proofs_dir()
    assert d is not None
    table = render(load_steps(d), None, "md")
    assert table in (ROOT / "proofs" / "README.md").read_text()
