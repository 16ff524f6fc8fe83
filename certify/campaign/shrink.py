"""Shrink a violating plant document to a minimal reproducer (greedy delta debugging).

The predicate is "the same claim is still ``violated``" (by ``certify validate``'s own rule,
lhs - rhs above the simulation's error estimate).  Reductions are tried in this order, each
accepted as soon as the predicate still holds, and the passes repeat until none applies or the
evaluation budget is spent:

1. **fewer states**: delete state i (row and column i of A, entry i of B, K and X0);
2. **simpler initial data**: u0 -> 0, then u0 -> a constant, X0 entries -> 0;
3. **shorter rationals**: every number of A, B, K, D, X0, u0 and of the design and quantizer
   rounded to 1, then 2, then 3 significant digits (never to more digits than it has);
4. **smaller horizon**: the simulated horizon cut to just past the claim's worst time, then
   halved (a horizon of the search is passed to ``certify validate --horizon``).

Each step keeps the document valid (certify's reader decides; an invalid candidate is simply
rejected), so the result is a plant file that ``certify validate`` reads and that reproduces
the violation.  Greedy, not exhaustive: the result is 1-minimal only for the reductions above.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.campaign.evaluate import Evaluation, evaluate_doc
from certify.strategies import docs as dk

__all__ = ["Shrunk", "shrink", "DEFAULT_BUDGET", "round_sig"]

DEFAULT_BUDGET = 24


@dataclass(frozen=True)
class Shrunk:
    doc: dk.Doc
    horizon: float | None  # the horizon that reproduces it (certify validate --horizon)
    evaluations: int
    steps: tuple[str, ...]  # the reductions that were accepted


def round_sig(x: Fraction, digits: int) -> Fraction:
    """x rounded to ``digits`` significant decimal digits (0 stays 0)."""
    if x == 0:
        return x
    e = math.floor(math.log10(abs(x.numerator)) - math.log10(x.denominator)) - digits + 1
    scale = Fraction(10) ** e
    return round(x / scale) * scale


def _copy(doc: dk.Doc) -> dk.Doc:
    out: dk.Doc = json.loads(json.dumps(doc))
    return out


def _drop_state(doc: dk.Doc, i: int) -> dk.Doc:
    out = _copy(doc)
    out["A"] = [[x for j, x in enumerate(r) if j != i] for k, r in enumerate(out["A"]) if k != i]
    for key in ("B", "K"):
        out[key] = [x for j, x in enumerate(out[key]) if j != i]
    out["initial"]["X0"] = [x for j, x in enumerate(out["initial"]["X0"]) if j != i]
    return out


def _number_paths(doc: dk.Doc) -> Iterator[tuple[Any, Any]]:
    """(container, key) of every exact number in the document."""
    for r in doc["A"]:
        yield from ((r, j) for j in range(len(r)))
    for key in ("B", "K"):
        yield from ((doc[key], j) for j in range(len(doc[key])))
    yield doc, "D"
    yield from ((doc["initial"]["X0"], j) for j in range(len(doc["initial"]["X0"])))
    u0 = doc["initial"]["u0"]
    if isinstance(u0, dict):
        yield from ((u0["u"], j) for j in range(len(u0["u"])))
    elif _is_number(u0):
        yield doc["initial"], "u0"
    for k, v in doc["design"].items():
        if _is_number(v):
            yield doc["design"], k
    for k in ("M", "Delta", "layer", "M_hat"):
        if k in doc["quantizer"]:
            yield doc["quantizer"], k


def _is_number(v: Any) -> bool:
    try:
        Fraction(str(v))
    except (ValueError, ZeroDivisionError):
        return False
    return True


def _candidates(doc: dk.Doc) -> Iterator[tuple[str, dk.Doc]]:
    n = len(doc["A"])
    if n > 1:
        for i in range(n):
            yield f"drop state {i}", _drop_state(doc, i)
    ini = doc["initial"]
    if ini["u0"] != "0":
        c = _copy(doc)
        c["initial"]["u0"] = "0"
        yield "u0 = 0", c
        if not _is_number(ini["u0"]):
            c = _copy(doc)
            c["initial"]["u0"] = "1"
            yield "u0 = 1", c
    for j, x in enumerate(ini["X0"]):
        if Fraction(str(x)) != 0:
            c = _copy(doc)
            c["initial"]["X0"][j] = "0"
            yield f"X0[{j}] = 0", c
    for digits in (1, 2, 3):
        for idx, (cont, key) in enumerate(list(_number_paths(doc))):
            x = Fraction(str(cont[key]))
            r = round_sig(x, digits)
            if r != x and (r != 0 or x == 0):
                c = _copy(doc)
                ccont, ckey = list(_number_paths(c))[idx]
                ccont[ckey] = dk.q(r)
                yield f"number {idx} to {digits} digits", c


def _memo_evaluate() -> Callable[[dk.Doc, Any, bytes], Evaluation]:
    """``evaluate_doc`` of a document and its text (``dk.doc_json``, written once by the
    caller) that checks each distinct document once: the horizon steps validate the same
    document again (the check is a function of the document alone)."""
    checks: dict[bytes, Any] = {}

    def ev(d: dk.Doc, o: Any, text: bytes) -> Evaluation:
        out = evaluate_doc(d, checks.get(text), o, text)
        if out.result is not None:
            checks[text] = out.result
        return out

    return ev


def shrink(doc: dk.Doc, claim_id: str, *, budget: int = DEFAULT_BUDGET,
           options: Callable[[float | None], Any] | None = None,
           evaluate: Callable[[dk.Doc, Any], Evaluation] | None = None) -> Shrunk:
    """The smallest document found (within ``budget`` evaluations) that still violates
    ``claim_id``; ``doc`` itself must violate it.  ``options(horizon)`` gives the validation
    options of an evaluation (default: validate's defaults with that horizon)."""
    from certify.validate import ValidationOptions

    memo = _memo_evaluate()
    opts = options if options is not None else (lambda h: ValidationOptions(horizon=h))
    used = 0
    steps: list[str] = []
    last_horizon: list[float] = []  # horizon of the last evaluation that violated
    seen: dict[tuple[bytes, float | None], Evaluation] = {}

    def violates(d: dk.Doc, horizon: float | None) -> Evaluation | None:
        nonlocal used
        used += 1
        text = dk.doc_json(d)  # the document's one serialization: key, memo and reader
        key = (text, horizon)
        if key not in seen:  # the accepted candidate is evaluated again as "best"
            seen[key] = (evaluate(d, opts(horizon)) if evaluate is not None
                         else memo(d, opts(horizon), text))
        ev = seen[key]
        if ev.report is None:
            return None
        hit = any(c.id == claim_id and c.status.value == "violated" for c in ev.report.claims)
        if hit:
            last_horizon.append(float(ev.report.horizon))
        return ev if hit else None

    best, horizon = doc, None
    progress = True
    while progress and used < budget:
        progress = False
        for what, cand in _candidates(best):
            if used >= budget:
                break
            if violates(cand, horizon) is not None:
                best, progress = cand, True
                steps.append(what)
                break
    ev = violates(best, horizon) if used < budget else None
    while ev is not None and used < budget:
        worst = next((c.worst_t for c in ev.report.claims if c.id == claim_id), None)
        h = float(ev.report.horizon)
        past = max(float(worst) * 1.25, float(ev.report.dt) * 4) if worst is not None else h
        target = min(h / 2, past)
        nxt = violates(best, target) if target < h else None
        if nxt is None:
            break
        horizon, ev = target, nxt
        steps.append(f"horizon {target:.6g}")
    used_h = horizon if horizon is not None else (last_horizon[-1] if last_horizon else None)
    return Shrunk(best, used_h, used, tuple(steps))
