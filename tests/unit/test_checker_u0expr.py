"""The checker's own u0 expressions: parser, interval functions, and sup over the hinted pieces.

Against 100-digit mpmath values, and against the generator (:mod:`certify.spec.u0eval`): the
checker's enclosure of sup |u0| must lie inside the generator's, since the certificate records
the generator's and the checker only accepts what it can re-derive inside it.
"""

from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest
from flint import arb, ctx
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.checker import u0expr
from certify.checker.rational import I
from certify.spec.expr import parse_u0
from certify.spec.u0eval import enclose_at, sup_evidence
from tests.reference.profile import examples

mpmath.mp.dps = 100


def _contains(iv: I, x: mpmath.mpf) -> bool:
    return mpmath.mpf(iv.v[0].numerator) / iv.v[0].denominator <= x <= \
        mpmath.mpf(iv.v[1].numerator) / iv.v[1].denominator


def _width(iv: I) -> float:
    return float(iv.v[1] - iv.v[0])


def _mp(q: Fraction) -> mpmath.mpf:
    return mpmath.mpf(q.numerator) / q.denominator


def test_pi() -> None:
    assert _contains(u0expr.PI, mpmath.pi) and _width(u0expr.PI) < 1e-95


POINTS = [Fraction(0), Fraction(1, 3), Fraction(-7, 5), Fraction(22, 7), Fraction(-355, 113),
          Fraction(10**6 + 1, 7), Fraction(1, 10**30), Fraction(-123456789, 1000), Fraction(3, 2)]


@pytest.mark.parametrize("q", POINTS)
def test_sin_cos_tan_at_points(q: Fraction) -> None:
    s, c = u0expr._sin_cos_pt(q)
    assert _contains(s, mpmath.sin(_mp(q))) and _contains(c, mpmath.cos(_mp(q)))
    # 330-bit arithmetic: far narrower than any recorded decimal (17 digits)
    assert _width(s) < 1e-80 and _width(c) < 1e-80
    t = u0expr._trig("tan", I(q))
    assert _contains(t, mpmath.tan(_mp(q)))


@pytest.mark.parametrize(("f", "a", "b"), [
    ("sin", Fraction(1), Fraction(2)),  # contains pi/2: the max 1
    ("sin", Fraction(4), Fraction(5)),  # contains 3 pi/2: the min -1
    ("sin", Fraction(-1, 10), Fraction(1, 10)),
    ("cos", Fraction(3), Fraction(7, 2)),  # contains pi: the min -1
    ("cos", Fraction(-1), Fraction(1, 2)),  # contains 0: the max 1
    ("cos", Fraction(10**9), Fraction(10**9 + 1)),
    ("tan", Fraction(-3, 2), Fraction(3, 2)),  # monotone between the poles at +-pi/2
])
def test_trig_ranges(f: str, a: Fraction, b: Fraction) -> None:
    got = u0expr._trig(f, I(a, b))
    fn = {"sin": mpmath.sin, "cos": mpmath.cos, "tan": mpmath.tan}[f]
    xs = [_mp(a) + (_mp(b) - _mp(a)) * k / 200 for k in range(201)]
    vals = [fn(x) for x in xs]
    assert all(_contains(got, v) for v in vals)
    # tight: the true range to within the sampling gap (|f'| <= 1 / cos^2, 200 samples)
    true_lo, true_hi = min(vals), max(vals)
    if f != "tan":
        extra = mpmath.mpf(b - a) / 200
        if any(abs(_mp(a) - k * mpmath.pi / 2) < 1e-3 for k in range(-3, 4)):
            extra = mpmath.mpf(1)  # not worth special-casing near extrema at the ends
        assert _mp(got.v[0]) >= true_lo - extra and _mp(got.v[1]) <= true_hi + extra


def test_tan_refuses_a_possible_pole() -> None:
    with pytest.raises(ValueError, match="pole"):
        u0expr._trig("tan", I(Fraction(3, 2), Fraction(8, 5)))  # pi/2 = 1.5707...


TEXTS = ["10*cos(x)", "sin(x)", "x^2 - x", "sqrt(x*(1-x))", "exp(-x)*cos(3*x)", "2*pi", "-10",
         "log(1 + x)", "tan(x)", "min(x, 1 - x)", "max(sin(5*x), -2*x)", "abs(x - 1/3)^3",
         "(x + 1)^-2", "(x+1)**(-2)", "10*exp(-(x - 1/2)^2*400)", "-x^2", "2^-1*x", "e^2*x",
         "1.5e-1 + .5*x - 3.*x^3", "+x - -x", "x/2/3", "2*-x"]


@pytest.mark.parametrize("text", TEXTS)
def test_parser_agrees_with_the_generator(text: str) -> None:
    gen = parse_u0(text, "<t>", "/u0", Fraction(1))
    root = u0expr.parse(text)
    for q in (Fraction(0), Fraction(1, 7), Fraction(1, 2), Fraction(9, 10), Fraction(1)):
        ours = u0expr.evaluate(root, I(q))
        with ctx.workprec(200):
            theirs = enclose_at(gen, arb(q.numerator) / q.denominator)
            lo, hi = theirs.lower(), theirs.upper()
        # both enclose the same true value: they must overlap (a parse that differs does not)
        assert _mp(ours.v[0]) <= mpmath.mpf(hi.str(60, radius=False)) + 1e-50
        assert _mp(ours.v[1]) >= mpmath.mpf(lo.str(60, radius=False)) - 1e-50


@pytest.mark.parametrize("text", ["x^x", "2^0.5", "2^3^4", "sin", "foo(x)", "x(2)", "min(x)",
                                  "sin(x, 1)", "x^101", "(x", "x)", "2x", "x.real", "x @ 2",
                                  ""])
def test_parser_refuses_what_the_grammar_refuses(text: str) -> None:
    with pytest.raises(ValueError):
        u0expr.parse(text)


def test_deep_nesting_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="deep"):
        u0expr.sup_abs("(" * 3000 + "x" + ")" * 3000, Fraction(1), [Fraction(0), Fraction(1)],
                       Fraction(0))


@pytest.mark.parametrize("text", ["1/x", "log(x)", "sqrt(x - 1/2)", "exp(exp(20*x))"])
def test_unboundable_pieces_fail(text: str) -> None:
    with pytest.raises((ValueError, ZeroDivisionError)):
        u0expr.sup_abs(text, Fraction(1), [Fraction(0), Fraction(1, 2), Fraction(1)],
                       Fraction(1))


def test_bad_pieces_fail() -> None:
    for breaks in ([Fraction(0)], [Fraction(0), Fraction(1, 2)], [Fraction(1, 4), Fraction(1)],
                   [Fraction(0), Fraction(1, 2), Fraction(1, 2), Fraction(1)]):
        with pytest.raises(ValueError, match="cover"):
            u0expr.sup_abs("x", Fraction(1), breaks, Fraction(0))
    with pytest.raises(ValueError, match="cover"):
        u0expr.sup_abs("x", Fraction(1), [Fraction(0), Fraction(1)], Fraction(2))


def _check_inside_generator(text: str, D: Fraction) -> None:
    gen = parse_u0(text, "<t>", "/u0", D)
    ev = sup_evidence(gen, D, 128)
    ours = u0expr.sup_abs(text, D, list(ev.breaks), ev.at)
    with ctx.workprec(128):
        L = mpmath.mpf(ev.lower.lower().str(50, radius=False))
        U = mpmath.mpf(ev.upper.upper().str(50, radius=False))
    # the checker is tighter than Arb at 128 bits (330-bit rounding, exact rationals), so its
    # enclosure lies inside the generator's up to 2^-110 relative (printing of the bounds)
    slack = mpmath.mpf(2) ** -110 * max(abs(U), 1)
    assert _mp(ours.v[0]) >= L - slack and _mp(ours.v[1]) <= U + slack, (text, ours.v, L, U)


@pytest.mark.parametrize("text", TEXTS)
def test_checker_sup_inside_the_generators(text: str) -> None:
    _check_inside_generator(text, Fraction(1))


_leaf = st.sampled_from(["x", "pi", "e", "1/3", "2", "0.25", "7"])


def _expr(depth: int) -> st.SearchStrategy[str]:
    if depth == 0:
        return _leaf
    sub = _expr(depth - 1)
    return st.one_of(
        _leaf,
        st.tuples(sub, st.sampled_from(["+", "-", "*"]), sub).map(
            lambda t: f"({t[0]}{t[1]}{t[2]})"),
        st.tuples(st.sampled_from(["sin", "cos", "abs", "exp"]), sub).map(
            lambda t: f"{t[0]}({t[1]})"),
        st.tuples(sub, st.integers(0, 4)).map(lambda t: f"({t[0]})^{t[1]}"),
        st.tuples(sub, sub).map(lambda t: f"max({t[0]}, {t[1]})"),
    )


@settings(max_examples=examples(40), deadline=None)
@given(text=_expr(3), D=st.sampled_from([Fraction(1), Fraction(1, 3), Fraction(5, 2)]))
def test_random_expressions_inside_the_generators(text: str, D: Fraction) -> None:
    try:
        parse_u0(text, "<t>", "/u0", D)
    except ValueError:  # e.g. exp(exp(...)) beyond the magnitude limit: refused as input
        return
    _check_inside_generator(text, D)


def _mp_eval(node: u0expr.Node, x: mpmath.mpf) -> mpmath.mpf:
    """The same tree in 100-digit mpmath (an independent reading of the checker's tree)."""
    op = node[0]
    if op == "num":
        return _mp(node[1])
    if op == "x":
        return x
    if op in ("pi", "e"):
        return mpmath.pi if op == "pi" else mpmath.e
    if op == "neg":
        return -_mp_eval(node[1], x)
    if op == "pow":
        return _mp_eval(node[1], x) ** node[2]
    if op == "call":
        args = [_mp_eval(c, x) for c in node[2:]]
        fn = {"min": min, "max": max, "abs": lambda v: abs(v)}.get(node[1])
        return fn(*args) if fn else getattr(mpmath, node[1])(*args)
    u, v = _mp_eval(node[1], x), _mp_eval(node[2], x)
    return u + v if op == "+" else u - v if op == "-" else u * v if op == "*" else u / v


_pts = st.fractions(min_value=-4, max_value=4, max_denominator=97)


@settings(max_examples=examples(60), deadline=None)
@given(text=_expr(3), a=_pts, w=st.fractions(min_value=0, max_value=3, max_denominator=61))
def test_interval_evaluation_contains_sampled_values(text: str, a: Fraction,
                                                     w: Fraction) -> None:
    root = u0expr.parse(text)
    try:
        got = u0expr.evaluate(root, I(a, a + w))
    except (ValueError, ZeroDivisionError):  # refusing to bound is always sound
        return
    lo, hi = _mp(got.v[0]), _mp(got.v[1])
    for k in range(9):
        x = _mp(a) + _mp(w) * k / 8
        v = _mp_eval(root, x)
        # mpmath rounds x and every operation at 100 digits (x = 17/11 may land just past the
        # piece): 1e-80 relative covers that rounding, amplified through these shallow trees,
        # and is far below any error an enclosure bug makes
        tol = mpmath.mpf(10) ** -80 * (1 + abs(v))
        assert lo - tol <= v <= hi + tol, (text, a, w, k)
