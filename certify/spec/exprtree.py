"""The tree of a parsed u0 expression and its float evaluation (for the simulator only).

Trees are built only by :func:`certify.spec.expr.parse_u0`; they are plain immutable data and
are never turned back into code.  Rigorous evaluation lives in :mod:`certify.spec.u0eval`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Final

import numpy as np
import numpy.typing as npt

__all__ = ["Node", "Expr", "FUNCTIONS", "CONSTANTS", "VARIABLE", "evaluate_float"]

#: Allowed functions and their number of arguments (None: two or more).
FUNCTIONS: Final[dict[str, int | None]] = {
    "sin": 1, "cos": 1, "tan": 1, "exp": 1, "log": 1, "sqrt": 1, "abs": 1, "min": None,
    "max": None,
}
CONSTANTS: Final = ("pi", "e")
VARIABLE: Final = "x"


@dataclass(frozen=True, slots=True)
class Node:
    """One node.  ``op`` is one of: ``num`` (``value``), ``x``, ``pi``, ``e``, ``neg``, ``+``,
    ``-``, ``*``, ``/``, ``pow`` (``args[0]`` to the integer ``power``), ``call`` (``func``)."""

    op: str
    args: tuple[Node, ...] = ()
    value: Fraction | None = None
    power: int = 0
    func: str = ""
    height: int = 0  # edges on the longest path down to a leaf (a leaf has height 0)


@dataclass(frozen=True)
class Expr:
    """A validated u0 expression: the tree plus where it came from (for later messages)."""

    root: Node
    text: str
    source: str
    pointer: str


FloatArray = npt.NDArray[np.float64]


def _f(node: Node, x: FloatArray) -> Any:
    op = node.op
    if op == "num":
        assert node.value is not None  # invariant of the parser
        return np.full_like(x, float(node.value))
    if op == "x":
        return x
    if op == "pi":
        return np.full_like(x, math.pi)
    if op == "e":
        return np.full_like(x, math.e)
    a = [_f(c, x) for c in node.args]
    if op == "neg":
        return -a[0]
    if op == "+":
        return a[0] + a[1]
    if op == "-":
        return a[0] - a[1]
    if op == "*":
        return a[0] * a[1]
    if op == "/":
        return a[0] / a[1]
    if op == "pow":
        return np.power(a[0], float(node.power))
    f = node.func
    if f == "min":
        return np.minimum.reduce(a)
    if f == "max":
        return np.maximum.reduce(a)
    fn = {"sin": np.sin, "cos": np.cos, "tan": np.tan, "exp": np.exp, "log": np.log,
          "sqrt": np.sqrt, "abs": np.abs}[f]
    return fn(a[0])


def evaluate_float(tree: Expr | Node, x: FloatArray) -> FloatArray:
    """estimate: u0 at the points ``x`` in double precision (simulator use; decides nothing)."""
    root = tree.root if isinstance(tree, Expr) else tree
    xs = np.asarray(x, dtype=np.float64)
    with np.errstate(all="ignore"):
        out = _f(root, xs)
    return np.asarray(np.broadcast_to(out, xs.shape), dtype=np.float64).copy()
