"""The longest function over certify/ (kernels included): no function over LIMIT lines.

LIMIT = 80 is the style's "functions <= ~80 lines": one screen, one idea, and for the numba
kernels the size at which a time loop still reads as one step of the scheme (the shared parts
live in certify/simulate/{schedule,law_step,window,recording,sliding}.py).  A line is any line
from ``def`` to the end of the body (docstring and comments included), so the number printed is
what a reader scrolls through.  ``KNOWN`` pins the functions that were already longer when the
limit was set: each may only shrink (a change that grows one, or a new long function, fails);
remove an entry when its function is split.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

LIMIT = 80
ROOT = Path(__file__).resolve().parents[2] / "certify"

# "path::qualified name": its length when the limit was set (may only shrink)
KNOWN: dict[str, int] = {}


def function_lengths() -> list[tuple[int, str]]:
    """(lines, "path::qualified name") of every function and method under certify/."""
    out: list[tuple[int, str]] = []
    for path in sorted(ROOT.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        rel = path.relative_to(ROOT).as_posix()

        def visit(node: ast.AST, prefix: str) -> None:
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    name = prefix + child.name
                    end = child.end_lineno if child.end_lineno is not None else child.lineno
                    out.append((end - child.lineno + 1, f"{rel}::{name}"))
                    visit(child, name + ".")
                elif isinstance(child, ast.ClassDef):
                    visit(child, prefix + child.name + ".")

        visit(tree, "")
    return out


def test_longest_function_within_limit(capsys: pytest.CaptureFixture[str]) -> None:
    lengths = sorted(function_lengths(), reverse=True)
    assert lengths, "no functions found: wrong root?"
    with capsys.disabled():
        print(f"\nlongest function over certify/: {lengths[0][1]} ({lengths[0][0]} lines;"
              f" limit {LIMIT})")
    too_long = [(n, name) for n, name in lengths
                if n > max(LIMIT, KNOWN.get(name, 0))]
    assert not too_long, f"functions over {LIMIT} lines (split them): {too_long}"


def test_known_exceptions_still_exist() -> None:
    """An entry of KNOWN whose function is gone or now short must be removed (no stale slack)."""
    lengths = dict((name, n) for n, name in function_lengths())
    stale = [name for name in KNOWN if lengths.get(name, 0) <= LIMIT]
    assert not stale, f"remove from KNOWN (split or gone): {stale}"


def test_simulator_kernels_within_limit() -> None:
    """The numba kernels themselves (formerly functions of 257, 220 and 137 lines)."""
    kern = [(n, name) for n, name in function_lengths()
            if name.startswith("simulate/") and n > LIMIT]
    assert not kern, kern
