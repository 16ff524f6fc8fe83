"""The checker's one PSD test (certify/checker/exact.py: is_psd over the rationals, through
the fraction-free is_psd_int) against an independent exact criterion: a symmetric matrix is
positive semidefinite iff every principal minor is >= 0 (Sylvester's criterion for PSD)."""

from __future__ import annotations

import math
from fractions import Fraction
from itertools import combinations

from hypothesis import given, settings
from hypothesis import strategies as st

from certify.checker.exact import is_psd, is_psd_int
from tests.reference.profile import examples


def _det(m: list[list[Fraction]]) -> Fraction:
    """Exact determinant by Gaussian elimination with row swaps."""
    a = [list(r) for r in m]
    n, det = len(a), Fraction(1)
    for k in range(n):
        piv = next((i for i in range(k, n) if a[i][k] != 0), None)
        if piv is None:
            return Fraction(0)
        if piv != k:
            a[k], a[piv] = a[piv], a[k]
            det = -det
        det *= a[k][k]
        for i in range(k + 1, n):
            f = a[i][k] / a[k][k]
            for j in range(k, n):
                a[i][j] -= f * a[k][j]
    return det


def _psd_by_minors(m: list[list[Fraction]]) -> bool:
    n = len(m)
    return all(_det([[m[i][j] for j in idx] for i in idx]) >= 0
               for r in range(1, n + 1) for idx in combinations(range(n), r))


_q = st.fractions(min_value=-4, max_value=4, max_denominator=6)


@st.composite
def symmetric(draw: st.DrawFn) -> list[list[Fraction]]:
    """B B^T - c I with B of any rank (singular PSD matrices are the boundary case), or an
    arbitrary symmetric matrix."""
    n = draw(st.integers(1, 4))
    if draw(st.booleans()):
        k = draw(st.integers(0, n))
        b = [[draw(_q) for _ in range(k)] for _ in range(n)]
        c = draw(st.sampled_from([Fraction(0), Fraction(0), Fraction(1, 7), Fraction(1)]))
        return [[sum((b[i][t] * b[j][t] for t in range(k)), Fraction(0)) - (c if i == j else 0)
                 for j in range(n)] for i in range(n)]
    m = [[Fraction(0)] * n for _ in range(n)]
    for i in range(n):
        for j in range(i, n):
            m[i][j] = m[j][i] = draw(_q)
    return m


@settings(max_examples=examples(200))
@given(symmetric())
def test_is_psd_agrees_with_the_principal_minors(m: list[list[Fraction]]) -> None:
    assert is_psd(m) == _psd_by_minors(m)


@settings(max_examples=examples(100))
@given(symmetric(), st.integers(1, 10**6))
def test_the_integer_form_agrees_on_scaled_matrices(m: list[list[Fraction]], k: int) -> None:
    """k m has integer entries when k is a multiple of every denominator; a positive scale
    keeps the answer."""
    den = 1
    for r in m:
        for x in r:
            den = math.lcm(den, x.denominator)
    mi = [[int(x * den * k) for x in r] for r in m]
    assert is_psd_int(mi) == _psd_by_minors(m)


def test_asymmetric_is_refused() -> None:
    assert not is_psd([[Fraction(1), Fraction(1, 2)], [Fraction(0), Fraction(1)]])
