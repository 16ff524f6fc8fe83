"""certify.strategies: exact helpers and the rng path (fast; no check runs)."""

from __future__ import annotations

from fractions import Fraction

import pytest

from certify.hypotheses.structural import decide_hurwitz
from certify.numeric.exact import closed_loop
from certify.numeric.truth import Truth
from certify.strategies import (
    Gain,
    certified_delta,
    delta_ratio_upper,
    draw_system,
    plant_from_doc,
    rng_source,
    scale_initial,
    transform_doc,
)
from certify.strategies import linalg as la
from certify.strategies.docs import draw_design, draw_initial, draw_quantizer, make_doc
from certify.strategies.systems import char_poly


def test_cayley_of_a_skew_matrix_is_exactly_orthogonal() -> None:
    S = [[Fraction(0), Fraction(1, 2), Fraction(-1)], [Fraction(-1, 2), Fraction(0), Fraction(1)],
         [Fraction(1), Fraction(-1), Fraction(0)]]
    Q = la.cayley(S)
    assert la.is_orthogonal(Q) and la.identity(3) != Q
    assert not la.is_orthogonal([[Fraction(1), Fraction(1)], [Fraction(0), Fraction(1)]])


def test_placement_gives_exactly_the_drawn_poles_and_is_hurwitz() -> None:
    for i in range(40):
        s = draw_system(rng_source(11, i), allow_lqr=False)
        assert s.gain is Gain.PLACEMENT
        assert decide_hurwitz(closed_loop(s.A, s.B, s.K)).truth is Truth.TRUE
        import sympy

        Acl = sympy.Matrix([[sympy.Rational(str(x)) for x in r]
                            for r in closed_loop(s.A, s.B, s.K)])
        lam = sympy.symbols("s")
        got = sympy.Poly(Acl.charpoly(lam).as_expr(), lam).all_coeffs()
        pairs = []
        for p in s.poles:
            if p.imag >= 0:
                pairs.append((Fraction(p.real).limit_denominator(4),
                              Fraction(p.imag).limit_denominator(4)))
        assert [Fraction(str(c)) for c in got] == char_poly(pairs)


def test_the_rng_path_is_a_pure_function_of_seed_and_index() -> None:
    a = [draw_system(rng_source(5, i)) for i in range(5)]
    b = [draw_system(rng_source(5, i)) for i in reversed(range(5))][::-1]
    assert a == b
    assert draw_system(rng_source(5, 0)) != draw_system(rng_source(6, 0))


def test_certified_delta_is_below_the_threshold_rigorously() -> None:
    assert delta_ratio_upper("state", 4) == Fraction(3, 2) + Fraction(1, 2 * 10**6)
    for n in range(1, 7):
        r = delta_ratio_upper("state", n)
        assert (2 * r - 1) ** 2 >= n  # r >= (sqrt(n) + 1) / 2, exactly
        thr, M = Fraction(3, 10**9), Fraction(2)
        for f in (Fraction(1, 2), Fraction(999, 1000)):
            D = certified_delta(thr, M, "state", n, f)
            assert D * r / M <= f * thr and len(str(D.numerator)) <= 3


def test_transform_and_scale_keep_documents_valid() -> None:
    src = rng_source(3, 1)
    s = draw_system(src, 3)
    D = Fraction(1, 2)
    doc = make_doc(s, D, draw_quantizer(src), draw_design(src), draw_initial(src, 3, D))
    Q = la.cayley([[Fraction(0), Fraction(1), Fraction(0)], [Fraction(-1), Fraction(0),
                   Fraction(1, 2)], [Fraction(0), Fraction(-1, 2), Fraction(0)]])
    t = plant_from_doc(transform_doc(doc, Q))
    assert t.n == 3
    c = plant_from_doc(scale_initial(doc, Fraction(4)))
    assert c.design.mu0 == 4 * plant_from_doc(doc).design.mu0
    with pytest.raises(ValueError):
        transform_doc(doc, [[Fraction(2), Fraction(0), Fraction(0)], [Fraction(0), Fraction(1),
                            Fraction(0)], [Fraction(0), Fraction(0), Fraction(1)]])
