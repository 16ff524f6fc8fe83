"""Plant documents (``certify/plant@1`` as a dict): quantizers, designs, initial conditions.

A *document* is the JSON object a user would write; :func:`plant_from_doc` reads it with
certify's own reader (so every generated plant passed the same validation as a file), and
:func:`doc_json` gives the bytes that ``certify validate`` / ``certify check`` read back.
Every number is written as an exact string (``"3/4"``), never through a float.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from certify.spec.plant import Plant
from certify.spec.reader import FORMAT, parse_plant_bytes
from certify.strategies.source import Source
from certify.strategies.systems import System

__all__ = ["Doc", "q", "magnitude", "draw_quantizer", "draw_design", "draw_X0", "draw_u0",
           "draw_initial", "make_doc", "plant_from_doc", "plant_from_text", "doc_json",
           "DESIGN_KEYS", "MAG_MIN_EXP", "MAG_MAX_EXP", "with_initial"]

Doc = dict[str, Any]
DESIGN_KEYS = ("lambda", "sigma", "M_sigma", "epsilon", "nu")
#: initial conditions range over |X0|, sup|u0| in [1e-12, 1e6]
MAG_MIN_EXP, MAG_MAX_EXP = -12, 6


def q(x: Fraction | int) -> str:
    """The exact text of a rational ("3/4", "-2")."""
    return str(Fraction(x))


def magnitude(src: Source, lo_exp: int = MAG_MIN_EXP, hi_exp: int = MAG_MAX_EXP) -> Fraction:
    """A short positive rational m 10^e, m in {1, ..., 99}/10, e in [lo_exp, hi_exp]."""
    e = src.integer(lo_exp, hi_exp)
    m = Fraction(src.integer(10, 99), 10)
    return m * Fraction(10) ** e


def draw_quantizer(src: Source, mode: str | None = None, *,
                   uniform_only: bool = False) -> Doc:
    """Both modes; uniform (either floor, optionally with a layer) or abstract (M, Delta,
    M_hat). Delta is a placeholder 10^-k here; certified plants set it from the threshold."""
    mode = mode if mode is not None else src.choice(("state", "input"))
    M = Fraction(src.integer(1, 20), 2)
    Delta = M * Fraction(src.integer(1, 9), 10 ** src.integer(2, 14))
    kind = "uniform" if uniform_only else src.choice(("uniform", "uniform", "abstract"))
    out: Doc = {"mode": mode, "type": kind, "M": q(M), "Delta": q(Delta)}
    if kind == "abstract":
        out["M_hat"] = q(M * Fraction(src.integer(1, 9), 10))
    else:
        out["floor"] = src.choice(("standard", "paper"))
        if src.integer(0, 4) == 0:
            out["layer"] = q(Delta * Fraction(src.integer(1, 9), 10))
    return out


def draw_design(src: Source, *, auto_share: int = 1) -> Doc:
    """lambda, sigma, M_sigma, epsilon, nu each "auto" or a short rational (``auto_share`` in
    0..4: how often "auto"; 4 = always), and mu0, tau short rationals."""
    out: Doc = {}
    for k in DESIGN_KEYS:
        if src.integer(0, 3) < auto_share:
            out[k] = "auto"
        elif k == "lambda":
            out[k] = q(Fraction(src.integer(1, 400)))
        elif k == "M_sigma":
            out[k] = q(Fraction(src.integer(10, 60), 10))
        else:
            out[k] = q(Fraction(src.integer(1, 20), 10))
    out["mu0"] = q(Fraction(10) ** src.integer(-2, 2))
    out["tau"] = q(Fraction(src.integer(1, 20), 10))
    return out


def draw_X0(src: Source, n: int, size: Fraction | None = None) -> list[str]:
    """A vector whose largest entry has magnitude ``size`` (drawn in [1e-12, 1e6] if None);
    the other entries are that size times a short rational in [-1, 1]."""
    size = magnitude(src) if size is None else size
    lead = src.integer(0, n - 1)
    out = []
    for i in range(n):
        f = Fraction(src.choice((1, -1))) if i == lead else Fraction(src.integer(-10, 10), 10)
        out.append(q(size * f))
    return out


def draw_u0(src: Source, D: Fraction, size: Fraction | None = None) -> Any:
    """u0 as a number, piecewise-linear samples on [0, D], or an expression in x (certify's
    own grammar: a sin(b x) + c), with sup |u0| about ``size``."""
    size = magnitude(src) if size is None else size
    kind = src.choice(("zero", "constant", "samples", "expression"))
    if kind == "zero":
        return "0"
    if kind == "constant":
        return q(size * src.choice((1, -1)))
    if kind == "samples":
        k = src.integer(2, 6)
        xs = [D * Fraction(i, k - 1) for i in range(k)]
        us = [size * Fraction(src.integer(-10, 10), 10) for _ in range(k)]
        return {"x": [q(x) for x in xs], "u": [q(u) for u in us]}
    a = size * Fraction(src.integer(1, 10), 10)
    c = size * Fraction(src.integer(-5, 5), 10)
    b = Fraction(src.integer(1, 12), 2)
    return f"({q(a)})*sin(({q(b)})*x) + ({q(c)})"


def draw_initial(src: Source, n: int, D: Fraction) -> Doc:
    """X0 and u0 with independent magnitudes in [1e-12, 1e6]."""
    return {"X0": draw_X0(src, n), "u0": draw_u0(src, D)}


def make_doc(system: System, D: Fraction, quantizer: Doc, design: Doc, initial: Doc,
             name: str = "generated") -> Doc:
    return {
        "format": FORMAT, "name": name,
        "A": [[q(x) for x in row] for row in system.A], "B": [q(x) for x in system.B],
        "K": [q(x) for x in system.K], "D": q(D),
        "quantizer": dict(quantizer), "design": dict(design), "initial": dict(initial),
    }


def doc_json(doc: Doc) -> bytes:
    """The deterministic file text of a document (sorted keys)."""
    return (json.dumps(doc, sort_keys=True, indent=1) + "\n").encode("utf-8")


def plant_from_doc(doc: Doc, source: str = "generated.json") -> Plant:
    """Read a document with certify's reader (raises SpecError exactly as for a file)."""
    return plant_from_text(doc_json(doc), source)


def plant_from_text(text: bytes, source: str = "generated.json") -> Plant:
    """:func:`plant_from_doc` of a document already written by :func:`doc_json`."""
    return parse_plant_bytes(text, source)


def with_initial(doc: Doc, X0: Sequence[str], u0: Any) -> Doc:
    """A copy of ``doc`` with other initial data."""
    out: Doc = json.loads(json.dumps(doc))
    out["initial"] = {"X0": list(X0), "u0": u0}
    return out
