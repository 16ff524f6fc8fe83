"""sup |u0| over [0, D] for a u0 expression, re-derived by the checker (standard library only).

The grammar is the plant format's (docs/plant-format.md: numbers, x, pi, e, + - * /, ^ or **
with an integer exponent, parentheses, sin cos tan exp log sqrt abs min max), parsed here again:
the checker never uses the generator's parser.  The certificate's ``hints.u0_sup`` proposes the
pieces 0 = x_0 < ... < x_m = D and a point ``at``; the checker evaluates the expression in
interval arithmetic on every piece (upper bound: the largest |u0| bound) and at ``at`` (lower
bound).  Any operation it cannot bound (division by an interval containing 0, log or sqrt
reaching below their domain, a possible pole of tan, a value beyond 2^65536) makes the whole
re-derivation fail.

sin and cos: k = round(q / (pi/2)), r = q - k pi/2 with pi from Machin's formula, then Taylor
series at |r| <= 0.8 in fixed point (floored terms: each < 3 ulps low, tail < the last term);
on an interval the endpoint values plus +-1 at every extremum (k + 1/2) pi (sin) or k pi (cos)
that the interval may contain.  tan is monotone between poles.
"""

from __future__ import annotations

import functools
import math
import re
from fractions import Fraction
from typing import Any

from . import rational as R  # noqa: N812 - R is the interval library, as in the docs
from .rational import I, rdn, rup

_W = R.BITS + 40
_BIG = Fraction(2) ** 65536  # as certify.spec.limits.MAX_MAGNITUDE_BITS
_FUNCS = {"sin": 1, "cos": 1, "tan": 1, "exp": 1, "log": 1, "sqrt": 1, "abs": 1, "min": 0,
          "max": 0}
_TOK = re.compile(r"\s*(?:((?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)|([A-Za-z_]\w*)"
                  r"|(\*\*|[-+*/^(),]))", re.ASCII)
#: ("num", Fraction) | ("x",) | (op, *children) | ("pow", child, n) | ("call", f, *args)
Node = tuple[Any, ...]


def _atan_inv(m: int) -> tuple[int, int]:
    """atan(1/m) 2^W as [lo, hi] integers: alternating series, each floored term < 2 ulps low."""
    one = 1 << _W
    p, s, i = one // m, 0, 0
    while p > 0:
        s += (p // (2 * i + 1)) * (-1) ** i
        p //= m * m
        i += 1
    return s - 2 * i - 2, s + 2 * i + 2


_a5, _a239 = _atan_inv(5), _atan_inv(239)
PI = I(Fraction(16 * _a5[0] - 4 * _a239[1], 1 << _W), Fraction(16 * _a5[1] - 4 * _a239[0],
                                                                1 << _W))


def _series(r: Fraction, start: int) -> tuple[Fraction, Fraction]:
    """sin (start 1) or cos (start 0) of a rational |r| <= 1 as an enclosure."""
    if r < 0:  # on non-negative integers the floors below go to 0 (sin is odd, cos even)
        lo, hi = _series(-r, start)
        return (-hi, -lo) if start else (lo, hi)
    one = 1 << _W
    X = r.numerator * one // r.denominator  # 0 <= r 2^W - X < 1
    t = X if start else one
    s, i = 0, 0
    while t != 0:
        s += t if i % 2 == 0 else -t
        k = 2 * i + 1 + start
        t = t * X * X // (k * (k + 1) << (2 * _W))
        i += 1
    err = 3 * i + 6  # floors (< 3 ulps per term), the tail, and |X - r 2^W| <= 1 (|d/dr| <= 1)
    return rdn(Fraction(s - err, one)), rup(Fraction(s + err, one))


@functools.lru_cache(maxsize=8192)  # neighbouring pieces share their endpoints
def _sin_cos_pt(q: Fraction) -> tuple[I, I]:
    if q == 0:  # exact, as the generator's Arb gives it (cos x at x = 0 is often the sup)
        return I(0), I(1)
    k = round(q / ((PI.v[0] + PI.v[1]) / 4))
    r = I(q) - PI * I(Fraction(k, 2))
    mid, w = (r.v[0] + r.v[1]) / 2, (r.v[1] - r.v[0]) / 2
    if abs(mid) > 1 or w > 1:
        return I(-1, 1), I(-1, 1)
    (s0, s1), (c0, c1) = _series(mid, 1), _series(mid, 0)
    s = I(max(s0 - w, Fraction(-1)), min(s1 + w, Fraction(1)))
    c = I(max(c0 - w, Fraction(-1)), min(c1 + w, Fraction(1)))
    return [(s, c), (c, -s), (-s, -c), (-c, s)][k % 4]


def _crit(a: I, off: Fraction) -> list[int]:
    """Every k with (k + off) pi possibly in [a.lo, a.hi]."""
    ends = [a.v[j] / PI.v[i] for j in (0, 1) for i in (0, 1)]
    lo, hi = math.floor(min(ends) - off) - 1, math.ceil(max(ends) - off) + 1
    out = []
    for k in range(lo, hi + 1):
        c = PI * I(k + off)
        if c.v[1] >= a.v[0] and c.v[0] <= a.v[1]:
            out.append(k)
    return out


def _trig(f: str, a: I) -> I:
    if a.v[1] - a.v[0] >= 2 * PI.v[0]:
        if f == "tan":
            raise ValueError("tan over a period")
        return I(-1, 1)
    j = {"sin": 0, "cos": 1}.get(f, 0)
    if f == "tan":
        if _crit(a, Fraction(1, 2)):
            raise ValueError("tan: a pole may lie in the piece")
        (s0, c0), (s1, c1) = _sin_cos_pt(a.v[0]), _sin_cos_pt(a.v[1])
        return I((s0 / c0).v[0], (s1 / c1).v[1])
    ends = [_sin_cos_pt(x)[j] for x in a.v]
    lo, hi = min(e.v[0] for e in ends), max(e.v[1] for e in ends)
    for k in _crit(a, Fraction(1, 2) if f == "sin" else Fraction(0)):
        lo, hi = (min(lo, Fraction(-1)), hi) if k % 2 else (lo, max(hi, Fraction(1)))
    return I(max(lo, Fraction(-1)), min(hi, Fraction(1)))


def _pow(a: I, n: int) -> I:
    if n == 0:
        return I(1)
    if n < 0:
        return I(1) / _pow(a, -n)
    lo, hi = a.v
    if n % 2 == 0 and lo < 0 < hi:
        return I(0, rup(max(-lo, hi) ** n))
    p = sorted((lo**n, hi**n))
    return I(rdn(p[0]), rup(p[1]))


def _call(f: str, a: list[I]) -> I:
    if f in ("min", "max"):
        pick = min if f == "min" else max
        return I(pick(x.v[0] for x in a), pick(x.v[1] for x in a))
    x = a[0]
    if f == "abs":
        lo, hi = x.v
        return x if lo >= 0 else -x if hi <= 0 else I(0, max(-lo, hi))
    if f == "exp":
        if x.v[1] > 50000:  # as certify.spec.u0eval: beyond 2^65536
            raise ValueError("exp overflow")
        return R.exp(x)
    if f == "log":
        return R.log(x)
    if f == "sqrt":
        return R.sqrt(x)
    return _trig(f, x)


def evaluate(node: Node, x: I) -> I:
    """An enclosure of u0 over x (raises ValueError / ZeroDivisionError when it cannot)."""
    op = node[0]
    if op == "num":
        return I(node[1])
    if op == "x":
        return x
    if op == "pi":
        return PI
    if op == "e":
        return R.exp(I(1))
    if op == "call":
        r = _call(node[1], [evaluate(c, x) for c in node[2:]])
    elif op == "pow":
        r = _pow(evaluate(node[1], x), node[2])
    elif op == "neg":
        r = -evaluate(node[1], x)
    else:
        u, v = evaluate(node[1], x), evaluate(node[2], x)
        r = u + v if op == "+" else u - v if op == "-" else u * v if op == "*" else u / v
    if not -_BIG <= r.v[0] <= r.v[1] <= _BIG:
        raise ValueError("magnitude beyond 2^65536")
    return r


def _tokens(text: str) -> list[tuple[str | None, str | None, str | None]]:
    """(number, name, operator) per token, ending in the operator "$"."""
    toks: list[tuple[str | None, str | None, str | None]] = []
    pos = 0
    while pos < len(text.rstrip()):
        m = _TOK.match(text, pos)
        if m is None:
            raise ValueError("u0: not in the grammar")
        toks.append((m.group(1), m.group(2), m.group(3)))
        pos = m.end()
    return toks + [(None, None, "$")]


def parse(text: str) -> Node:
    """The tree of a u0 expression; ValueError if ``text`` is not in the grammar."""
    toks, i = _tokens(text), 0

    def peek(*ops: str) -> bool:
        return toks[i][2] in ops

    def take() -> tuple[str | None, str | None, str | None]:
        nonlocal i
        i += 1
        return toks[i - 1]

    def expr() -> Node:
        left = term()
        while peek("+", "-"):
            left = (take()[2], left, term())
        return left

    def term() -> Node:
        left = unary()
        while peek("*", "/"):
            left = (take()[2], left, unary())
        return left

    def unary() -> Node:
        if peek("+", "-"):
            sign = take()[2]
            return ("neg", unary()) if sign == "-" else unary()
        base = primary()
        if not peek("^", "**"):
            return base
        take()
        paren = peek("(")
        if paren:
            take()
        sgn = -1 if peek("-") else 1
        if peek("+", "-"):
            take()
        num = take()[0]
        if num is None or not num.isdigit() or int(num) > 100 or (paren and take()[2] != ")"):
            raise ValueError("u0: an integer exponent of magnitude at most 100")
        if peek("^", "**"):
            raise ValueError("u0: no exponent towers")
        return ("pow", base, sgn * int(num))

    def primary() -> Node:
        num, name, op = take()
        if num is not None:
            mant, _, ex = num.lower().partition("e")
            return ("num", Fraction(mant if mant[-1] != "." else mant + "0")
                    * Fraction(10) ** int(ex or 0))
        if op == "(":
            inner = expr()
            if take()[2] != ")":
                raise ValueError("u0: unbalanced parentheses")
            return inner
        if name in _FUNCS and peek("("):
            take()
            args = [expr()]
            while peek(","):
                take()
                args.append(expr())
            if take()[2] != ")" or (len(args) != 1 if _FUNCS[name] else len(args) < 2):
                raise ValueError(f"u0: bad call of {name}")
            return ("call", name, *args)
        if name in ("x", "pi", "e"):
            return (name,)
        raise ValueError("u0: not in the grammar")

    root = expr()
    if not peek("$"):
        raise ValueError("u0: trailing text")
    return root


def sup_abs(text: str, D: Fraction, breaks: list[Fraction], at: Fraction) -> I:
    """[|u0(at)| lower, max over the pieces of the |u0| upper bound]: encloses sup_{[0,D]} |u0|."""
    if not breaks or breaks[0] != 0 or breaks[-1] != D or not 0 <= at <= D or any(
            b <= a for a, b in zip(breaks, breaks[1:], strict=False)):
        raise ValueError("hints/u0_sup: the pieces do not cover [0, D]")
    try:
        root = parse(text)
        v = evaluate(root, I(at))
    except RecursionError:  # nesting far beyond the generator's limit of 64
        raise ValueError("u0: nested too deeply") from None
    lo = max(v.v[0], -v.v[1], Fraction(0))
    hi = Fraction(0)
    for a, b in zip(breaks, breaks[1:], strict=False):
        w = evaluate(root, I(a, b))
        hi = max(hi, -w.v[0], w.v[1])
    return I(lo, hi)
