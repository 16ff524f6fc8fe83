"""Hypothesis example counts come from the active profile, never from a literal in a test.

The profiles ``ci`` and ``soak`` are registered in tests/conftest.py; a test that wants fewer
examples than the default states its ``ci`` count through ``tests.reference.profile.examples``
(exactly that count under ``ci``, proportionally more under ``soak``).  A literal
``max_examples=20``, or arithmetic on a literal, would keep ``soak`` from raising that test.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parents[1]
#: the modules that define the profiles themselves (the only places a count is a literal)
PROFILE_MODULES = frozenset({"conftest.py", "reference/profile.py"})


def _is_examples_call(node: ast.expr) -> bool:
    """``examples(<int literal>)``: the one allowed form of a count."""
    return (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id == "examples" and len(node.args) == 1 and not node.keywords
            and isinstance(node.args[0], ast.Constant) and type(node.args[0].value) is int)


def hard_coded_counts(source: str, name: str) -> list[str]:
    """``name:line`` of every ``max_examples=`` keyword, or assignment to an attribute
    ``max_examples``, whose value is not ``examples(<int literal>)``."""
    out: list[str] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            out += [f"{name}:{kw.value.lineno}" for kw in node.keywords
                    if kw.arg == "max_examples" and not _is_examples_call(kw.value)]
        elif isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            if any(isinstance(t, ast.Attribute) and t.attr == "max_examples" for t in targets):
                out.append(f"{name}:{node.lineno}")
    return out


def test_no_test_hard_codes_max_examples() -> None:
    found: list[str] = []
    files = sorted(TESTS.rglob("*.py"))
    assert len(files) > 50, "too few test files: wrong root?"
    for path in files:
        rel = path.relative_to(TESTS).as_posix()
        if rel not in PROFILE_MODULES:
            found += hard_coded_counts(path.read_text(encoding="utf-8"), rel)
    assert not found, f"max_examples not from the profile (use examples(n)): {found}"


def test_the_profiles_are_where_the_exemption_says() -> None:
    """The exempt modules really hold the counts (a renamed module must not widen the
    exemption silently)."""
    for rel in PROFILE_MODULES:
        assert "max_examples" in (TESTS / rel).read_text(encoding="utf-8"), rel


@pytest.mark.parametrize("source", [
    "@settings(max_examples=20)\ndef f(): pass",
    "@settings(max_examples=examples(5) * 3)\ndef f(): pass",
    "@settings(max_examples=max(4, settings().max_examples // 5))\ndef f(): pass",
    "settings(deadline=None, max_examples=N)",
    "s = settings()\ns.max_examples = 7",
    "@settings(max_examples=examples(n))\ndef f(): pass",
])
def test_the_scan_flags_a_hard_coded_count(source: str) -> None:
    assert hard_coded_counts(source, "x.py") != []


@pytest.mark.parametrize("source", [
    "@settings(max_examples=examples(20), deadline=None)\ndef f(): pass",
    "@settings(deadline=None)\ndef f(): pass",
    "x = settings().max_examples",
])
def test_the_scan_accepts_a_profile_count(source: str) -> None:
    assert hard_coded_counts(source, "x.py") == []
