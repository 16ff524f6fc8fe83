"""Rigorous evaluation of u0 and a rigorous bound of ||u0||_inf over [0, D].

``norm_initial`` of the certificate is |X0| + ||u0||_inf; the sup is taken over [0, D]
(docs/conventions.md, "Norms").  A grid maximum proves nothing (a narrow spike between grid
points is missed), so the bound is computed by interval evaluation over a subdivision of [0, D]:

- Intervals are pairs (lo, hi) of *exact* Arb points; each operation rounds its endpoints
  outward (``.lower()`` / ``.upper()``).  Endpoint intervals keep signs that midpoint-radius
  balls lose (``[0, h] * [1 - h, 1]`` stays >= 0, so ``sqrt(x*(1-x))`` is provably defined).
- An operation whose argument enclosure lies wholly outside its domain proves u0 undefined
  there (:class:`_UndefinedError`); one whose enclosure straddles the domain's edge, a pole, or
  overflows is *undecided* on that piece (:class:`_UndecidedError`) and the piece is bisected.  A
  piece of width D / 2^MAX_BISECTIONS still undecided is rejected as undefined, unbounded or
  singular: ``1/x``, ``log(x)``, ``tan(x)`` across pi/2 are input errors on [0, D].
- Pieces are refined best-first (largest upper bound of |u0| first); point values at piece
  midpoints give a lower bound.  The result [L, U] encloses sup |u0| for any budget.

Known conservative case: ``sqrt(D - x)`` with a non-dyadic D (e.g. 1/3) is rejected, since the
rounded D and the rounded right end of [0, D] cannot be shown to leave D - x >= 0.
"""

from __future__ import annotations

import heapq
import json
from dataclasses import dataclass
from fractions import Fraction
from functools import reduce

from flint import arb, ctx, fmpq

from certify.errors import SpecError
from certify.spec.exprtree import Expr, Node
from certify.spec.limits import (
    MAX_BISECTIONS,
    MAX_MAGNITUDE_BITS,
    MAX_SUP_EVALS,
    MAX_SUP_WORK,
)
from certify.spec.plant import U0, U0Constant, U0Expression, U0Samples

__all__ = ["enclose_at", "enclose_sup_abs", "enclose_u0_sup", "validate", "sup_evidence",
           "SupEvidence"]

_VALIDATE_PREC = 64
#: exp(y) is refused above this argument: exp(50000) > 2^72000 > 2^MAX_MAGNITUDE_BITS.
_EXP_ARG_MAX = 50_000


class _UndefinedError(Exception):
    """u0 is undefined at every point of the piece (its argument is outside the domain)."""


class _UndecidedError(Exception):
    """Interval evaluation cannot bound u0 on the piece (domain edge, pole, overflow)."""

    def __init__(self, why: str = "undefined, unbounded or singular") -> None:
        super().__init__(why)
        self.why = why


_OVERFLOW = "values too large to bound (|u0| must stay below 2^65536)"


@dataclass(frozen=True, slots=True)
class _Iv:
    lo: arb  # exact point
    hi: arb  # exact point


def _point_q(q: Fraction) -> _Iv:
    b = arb(fmpq(q.numerator, q.denominator))
    return _Iv(b.lower(), b.upper())


def _from_ball(b: arb) -> _Iv:
    if not b.is_finite():
        raise _UndecidedError
    return _Iv(b.lower(), b.upper())


def _hull(*balls: arb) -> _Iv:
    for b in balls:
        if not b.is_finite():
            raise _UndecidedError
    lo = reduce(lambda a, b: a.min(b), (b.lower() for b in balls))
    hi = reduce(lambda a, b: a.max(b), (b.upper() for b in balls))
    return _Iv(lo, hi)


def _check(iv: _Iv, big: arb) -> _Iv:
    if not (iv.lo.is_finite() and iv.hi.is_finite()):
        raise _UndecidedError
    if iv.hi > big or iv.lo < -big:
        raise _UndecidedError(_OVERFLOW)
    return iv


def _mul(a: _Iv, b: _Iv) -> _Iv:
    return _hull(a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi)


def _recip(b: _Iv) -> _Iv:
    if b.lo > 0 or b.hi < 0:
        return _hull(1 / b.lo, 1 / b.hi)
    raise _UndecidedError  # contains 0: unbounded (or undefined) on this piece or undecided


def _pow(a: _Iv, n: int) -> _Iv:
    if n == 0:
        return _Iv(arb(1), arb(1))
    if n < 0:
        return _recip(_pow(a, -n))
    if n % 2 == 1 or a.lo >= 0:
        return _hull(a.lo**n, a.hi**n)
    if a.hi <= 0:
        return _hull(a.hi**n, a.lo**n)
    m = (-a.lo).max(a.hi)
    return _Iv(arb(0), (m**n).upper())


def _sin_cos(a: _Iv, f: str) -> _Iv:
    ball = a.lo.union(a.hi)
    b = ball.sin() if f == "sin" else ball.cos()
    if not b.is_finite():
        raise _UndecidedError
    one = arb(1)
    return _Iv(b.lower().max(-one), b.upper().min(one))


def _call(f: str, args: list[_Iv]) -> _Iv:
    if f == "min":
        return _Iv(reduce(lambda p, q: p.min(q), (a.lo for a in args)),
                   reduce(lambda p, q: p.min(q), (a.hi for a in args)))
    if f == "max":
        return _Iv(reduce(lambda p, q: p.max(q), (a.lo for a in args)),
                   reduce(lambda p, q: p.max(q), (a.hi for a in args)))
    a = args[0]
    if f in ("sin", "cos"):
        return _sin_cos(a, f)
    if f == "abs":
        if a.lo >= 0:
            return a
        if a.hi <= 0:
            return _Iv(-a.hi, -a.lo)
        return _Iv(arb(0), (-a.lo).max(a.hi))
    if f == "exp":
        if a.hi > _EXP_ARG_MAX:
            raise _UndecidedError(_OVERFLOW)
        return _hull(a.lo.exp(), a.hi.exp())
    if f == "sqrt":
        if a.hi < 0:
            raise _UndefinedError
        if a.lo < 0:
            raise _UndecidedError
        return _hull(a.lo.sqrt(), a.hi.sqrt())
    if f == "log":
        if a.hi <= 0:
            raise _UndefinedError
        if a.lo <= 0:
            raise _UndecidedError
        return _hull(a.lo.log(), a.hi.log())
    if f == "tan":
        return _from_ball(a.lo.union(a.hi).tan())
    raise AssertionError(f"unknown function {f}")  # the parser admits only FUNCTIONS


def _eval(node: Node, x: _Iv, big: arb) -> _Iv:
    op = node.op
    if op == "x":
        return x
    if op == "num":
        assert node.value is not None  # invariant of the parser
        return _point_q(node.value)
    if op == "pi":
        return _from_ball(arb.pi())
    if op == "e":
        return _from_ball(arb.const_e())
    args = [_eval(c, x, big) for c in node.args]
    if op == "neg":
        r = _Iv(-args[0].hi, -args[0].lo)
    elif op == "+":
        r = _hull(args[0].lo + args[1].lo, args[0].hi + args[1].hi)
    elif op == "-":
        r = _hull(args[0].lo - args[1].hi, args[0].hi - args[1].lo)
    elif op == "*":
        r = _mul(args[0], args[1])
    elif op == "/":
        r = _mul(args[0], _recip(args[1]))
    elif op == "pow":
        r = _pow(args[0], node.power)
    else:
        r = _call(node.func, args)
    return _check(r, big)


def _big() -> arb:
    return arb(2) ** MAX_MAGNITUDE_BITS


def _x(a: Fraction, b: Fraction) -> _Iv:
    return _Iv(_point_q(a).lo, _point_q(b).hi)


def _abs_upper(iv: _Iv) -> arb:
    return (-iv.lo).max(iv.hi)


def _abs_lower(iv: _Iv) -> arb:
    if iv.lo >= 0:
        return iv.lo
    if iv.hi <= 0:
        return -iv.hi
    return arb(0)


def _reject(expr: Expr, D: Fraction, why: str, where: Fraction | None) -> SpecError:
    shown = expr.text if len(expr.text) <= 50 else expr.text[:47] + "..."
    at = ""
    if where is not None:
        with ctx.workprec(64):
            at = " near x = " + arb(fmpq(where.numerator, where.denominator)).str(
                6, radius=False)
    return SpecError(expr.source, expr.pointer, json.dumps(shown, ensure_ascii=True),
                     f"an expression defined and bounded on [0, D] = [0, {D}]: {why}{at}")


def _size(node: Node) -> int:
    return 1 + sum(_size(c) for c in node.args)


@dataclass(frozen=True)
class SupEvidence:
    """What :func:`sup_evidence` found: ``breaks`` 0 = x_0 < ... < x_m = D, the pieces on whose
    interval evaluation the upper bound rests, and ``at``, the point whose value gave the lower
    bound (the certificate's ``hints.u0_sup``, re-checked by :mod:`certify.checker.u0expr`)."""

    lower: arb
    upper: arb
    breaks: tuple[Fraction, ...]
    at: Fraction


def _sup(expr: Expr, D: Fraction, prec: int, rel_tol: Fraction | None,
         max_evals: int) -> tuple[arb, arb]:
    """(L, U) with L <= sup_{[0, D]} |u0| <= U; rel_tol None: stop once every piece is bounded."""
    ev = _sup_evidence(expr, D, prec, rel_tol, max_evals)
    return ev.lower, ev.upper


def _sup_evidence(expr: Expr, D: Fraction, prec: int, rel_tol: Fraction | None,
                  max_evals: int) -> SupEvidence:
    max_evals = max(16, min(max_evals, MAX_SUP_WORK // _size(expr.root)))
    with ctx.workprec(prec):
        big = _big()
        evals = 0

        def point(q: Fraction) -> arb | None:
            nonlocal evals
            evals += 1
            try:
                return _abs_lower(_eval(expr.root, _point_q(q), big))
            except _UndefinedError:
                raise _reject(expr, D, "undefined", q) from None
            except _UndecidedError:
                return None

        lower = arb(0)
        at = Fraction(0)
        for q in (Fraction(0), D):
            v = point(q)
            if v is not None and v > lower:
                lower, at = v, q
        # heap of (priority, tie, a, b, depth, upper); undecided pieces first (priority 0).
        heap: list[tuple[int, float, int, Fraction, Fraction, int, arb | None, str]] = []
        tie = 0

        def push(a: Fraction, b: Fraction, depth: int) -> None:
            nonlocal evals, tie
            evals += 1
            why = ""
            tie += 1
            try:
                up: arb | None = _abs_upper(_eval(expr.root, _x(a, b), big))
            except _UndefinedError:
                raise _reject(expr, D, "undefined", (a + b) / 2) from None
            except _UndecidedError as exc:
                up = None
                why = exc.why
            # priority by the float value of the bound only orders the work; it decides nothing
            key = float("inf") if up is None else float(up.mid())
            heapq.heappush(heap, (0 if up is None else 1, -key, tie, a, b, depth, up, why))

        push(Fraction(0), D, 0)
        while True:
            kind, _, _, a, b, depth, up, why = heap[0]
            if kind == 1:
                assert up is not None
                if rel_tol is None:
                    break
                if up <= lower * (1 + arb(fmpq(rel_tol.numerator, rel_tol.denominator))):
                    break
                if evals >= max_evals or depth >= MAX_BISECTIONS:
                    break
            else:
                if depth >= MAX_BISECTIONS:
                    raise _reject(expr, D, why, (a + b) / 2)
                if evals >= max_evals:
                    raise _reject(expr, D, f"{why}: cannot bound it within {max_evals} "
                                  "interval evaluations", (a + b) / 2)
            heapq.heappop(heap)
            m = (a + b) / 2
            v = point(m)
            if v is not None and v > lower:
                lower, at = v, m
            push(a, m, depth + 1)
            push(m, b, depth + 1)
        upper = reduce(lambda p, q: p.max(q), (h[6] for h in heap if h[6] is not None))
        breaks = tuple(sorted(h[3] for h in heap)) + (D,)
        return SupEvidence(lower, upper, breaks, at)


def validate(expr: Expr, D: Fraction) -> None:
    """Raise SpecError unless u0 is provably defined and bounded on [0, D]."""
    _sup(expr, D, _VALIDATE_PREC, None, MAX_SUP_EVALS)


def enclose_sup_abs(expr: Expr, D: Fraction, prec: int, *,
                    rel_tol: Fraction = Fraction(1, 2**20),
                    max_evals: int = MAX_SUP_EVALS) -> arb:
    """enclose: a ball containing sup_{x in [0, D]} |u0(x)| (rigorous for any budget).

    Its upper end is a rigorous upper bound of ||u0||_inf (norm_initial's second term); the
    width is about ``rel_tol`` relative unless the evaluation budget ran out first.
    """
    lo, up = _sup(expr, D, prec, rel_tol, max_evals)
    with ctx.workprec(prec):  # a sup of |.| is >= 0: the union's rounding may dip below it
        return lo.union(up).nonnegative_part()


def sup_evidence(expr: Expr, D: Fraction, prec: int) -> SupEvidence:
    """The pieces and the point behind :func:`enclose_sup_abs` at ``prec`` (same defaults, so
    the same deterministic subdivision)."""
    return _sup_evidence(expr, D, prec, Fraction(1, 2**20), MAX_SUP_EVALS)


def enclose_at(expr: Expr | Node, x: arb) -> arb:
    """enclose: u0(x) for every point of the ball ``x``; a NaN ball where u0 cannot be bounded."""
    root = expr.root if isinstance(expr, Expr) else expr
    if not x.is_finite():
        return arb.nan()
    try:
        iv = _eval(root, _Iv(x.lower(), x.upper()), _big())
    except (_UndefinedError, _UndecidedError):
        return arb.nan()
    return iv.lo.union(iv.hi)


def enclose_u0_sup(u0: U0, D: Fraction, prec: int) -> arb:
    """enclose: ||u0||_inf over [0, D] for any u0 of a plant file.

    A constant is exact; piecewise-linear samples attain their sup at a sample, so the exact
    max |u_i| is the value; an expression goes through :func:`enclose_sup_abs`.
    """
    with ctx.workprec(prec):
        if isinstance(u0, U0Constant):
            v = abs(u0.value)
            return arb(fmpq(v.numerator, v.denominator))
        if isinstance(u0, U0Samples):
            v = max(abs(u) for u in u0.u)  # exact Fractions: Python's max is exact here
            return arb(fmpq(v.numerator, v.denominator))
    if isinstance(u0, U0Expression) and isinstance(u0.tree, Expr):
        return enclose_sup_abs(u0.tree, D, prec)
    raise TypeError(f"not a u0: {type(u0).__name__}")
