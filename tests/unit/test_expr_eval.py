"""Rigorous sup |u0| over [0, D] and the other evaluations of u0 (certify.spec.u0eval)."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import numpy as np
import pytest
from flint import arb, ctx, fmpq
from hypothesis import example, given, settings
from hypothesis import strategies as st

from certify.errors import SpecError
from certify.spec.expr import (
    enclose_at,
    enclose_sup_abs,
    enclose_u0_sup,
    evaluate_float,
    parse_u0,
)
from certify.spec.plant import U0Constant, U0Expression, U0Samples
from tests.reference.profile import examples

mpmath.mp.dps = 60


def q(x: Fraction | int) -> arb:
    """The rational x as a 300-bit ball, nearly a point, for containment checks."""
    x = Fraction(x)
    with ctx.workprec(300):
        return arb(fmpq(x.numerator, x.denominator))


def parse(text: str, D: Fraction = Fraction(1)):  # noqa: ANN201 - test helper
    return parse_u0(text, "plant.json", "/initial/u0", D)


def ref(x: mpmath.mpf) -> arb:
    with ctx.workprec(300):
        return arb(mpmath.nstr(x, 55))


def test_narrow_spike_between_grid_points_is_not_missed() -> None:
    # Peak 1e10 at x0 = 0.3004321, half-width 1e-5: a 1001-point grid sees under 0.1% of it.
    e = parse("1/(1e-10 + (x - 0.3004321)^2)")
    grid = np.linspace(0.0, 1.0, 1001)
    assert np.max(evaluate_float(e, grid)) < 1e7
    s = enclose_sup_abs(e, Fraction(1), 64)
    assert s.contains(q(10**10))
    assert s.rad() < arb(10**10) * arb("1e-5")  # tight: rel_tol 2^-20 was asked


def test_spike_of_the_brief() -> None:
    s = enclose_sup_abs(parse("1/(1e-6 + (x - 0.3)^2)"), Fraction(1), 64)
    assert s.contains(q(10**6))


@pytest.mark.parametrize(("text", "D", "sup"), [
    ("sin(x)", Fraction(1), mpmath.sin(1)),
    ("x^2 - x", Fraction(1), mpmath.mpf(1) / 4),
    ("sqrt(x*(1-x))", Fraction(1), mpmath.mpf(1) / 2),
    ("exp(-x)*cos(3*x)", Fraction(2), mpmath.mpf(1)),
    ("2*pi", Fraction(1, 3), 2 * mpmath.pi),
    ("-10", Fraction(1), mpmath.mpf(10)),
    ("log(1 + x)", Fraction(3), mpmath.log(4)),
    ("tan(x)", Fraction(3, 2), mpmath.tan(mpmath.mpf(3) / 2)),
    ("min(x, 1 - x)", Fraction(1), mpmath.mpf(1) / 2),
    ("max(sin(5*x), -2*x)", Fraction(1), mpmath.mpf(1)),
    ("abs(x - 1/3)^3", Fraction(1), (mpmath.mpf(2) / 3) ** 3),
    ("(x + 1)^-2", Fraction(1), mpmath.mpf(1)),
    ("10*exp(-(x - 1/2)^2*400)", Fraction(1), mpmath.mpf(10)),
])
def test_sup_contains_reference(text: str, D: Fraction, sup: mpmath.mpf) -> None:
    s = enclose_sup_abs(parse(text, D), D, 128)
    assert s.contains(ref(sup)), (text, s, sup)
    # Plain interval evaluation overestimates by O(piece width); within the default budget
    # that leaves a relative width of at most ~1e-4 on these (x^2 - x is the worst).
    assert s.rad() <= abs(ref(sup)) * arb("1e-4") + arb("1e-30")


def test_identically_zero_is_bounded_rigorously() -> None:
    s = enclose_sup_abs(parse("x - x"), Fraction(1), 64)
    assert s.contains(arb(0))
    assert s.upper() < arb("0.01")  # cancellation is only overestimated, never ignored


@pytest.mark.parametrize("budget", [1, 4, 16, 100])
def test_any_budget_gives_an_enclosure(budget: int) -> None:
    s = enclose_sup_abs(parse("1/(1e-6 + (x - 0.3)^2)"), Fraction(1), 64, max_evals=budget)
    assert s.contains(q(10**6))


def _poly_sup(c: tuple[Fraction, Fraction, Fraction], D: Fraction) -> Fraction:
    """Exact sup |c0 + c1 x + c2 x^2| over [0, D]: at an end or at the vertex."""
    cands = [Fraction(0), D]
    if c[2] != 0:
        v = -c[1] / (2 * c[2])
        if 0 <= v <= D:
            cands.append(v)
    return max(abs(c[0] + c[1] * x + c[2] * x * x) for x in cands)


coef = st.fractions(min_value=-20, max_value=20, max_denominator=50)


@settings(max_examples=examples(25))
@given(c=st.tuples(coef, coef, coef),
       D=st.fractions(min_value=Fraction(1, 30), max_value=5, max_denominator=30))
@example(c=(Fraction(0), Fraction(-1), Fraction(1)), D=Fraction(1))
def test_quadratics_contain_exact_sup(c: tuple[Fraction, Fraction, Fraction],
                                      D: Fraction) -> None:
    text = f"({c[0]}) + ({c[1]})*x + ({c[2]})*x^2"
    s = enclose_sup_abs(parse(text, D), D, 96)
    assert s.contains(q(_poly_sup(c, D)))


def test_enclose_at() -> None:
    e = parse("sin(x)")
    with ctx.workprec(128):
        v = enclose_at(e, q(Fraction(1, 10)))
    assert v.contains(ref(mpmath.sin(mpmath.mpf(1) / 10)))
    # outside the domain, or a NaN argument: a NaN ball that decides nothing
    assert not enclose_at(parse("log(x + 1)"), q(-2)).is_finite()
    assert not enclose_at(e, arb("nan")).is_finite()
    assert not enclose_at(parse("1/(x + 1)"), arb("-1 +/- 0.5")).is_finite()


def test_evaluate_float_matches() -> None:
    e = parse("sqrt(x) + x^3 - 2*min(x, 1/2) + max(cos(x), 0, -1)")
    x = np.linspace(0, 1, 11)
    want = np.sqrt(x) + x**3 - 2 * np.minimum(x, 0.5) + np.maximum(np.cos(x), 0)
    np.testing.assert_allclose(evaluate_float(e, x), want, rtol=1e-14)  # doubles, same ops
    assert evaluate_float(parse("3"), x).shape == x.shape


def test_enclose_u0_sup_all_kinds() -> None:
    D = Fraction(1)
    assert enclose_u0_sup(U0Constant(Fraction(-7, 3)), D, 64).contains(q(Fraction(7, 3)))
    samples = U0Samples((Fraction(0), Fraction(1, 2), Fraction(1)),
                        (Fraction(1), Fraction(-5, 2), Fraction(2)))
    s = enclose_u0_sup(samples, D, 64)
    assert s.contains(q(Fraction(5, 2))) and s.rad() == 0 or s.rad() < arb("1e-15")
    e = parse("x^2 - x")
    s = enclose_u0_sup(U0Expression("x^2 - x", e), D, 64)
    assert s.contains(q(Fraction(1, 4)))


def test_huge_D_messages_do_not_overflow() -> None:
    with pytest.raises(SpecError, match="near x"):
        parse("1/(x - 1e300)", Fraction(10) ** 301)
