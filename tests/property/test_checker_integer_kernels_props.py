"""The checker's integer kernels (certify/checker/exact.py, expbound.py) give exactly what the
Fraction formulas they replaced give: the same rationals (matmul, charpoly, scaled, norm_bound)
and the same PSD answer (Bareiss on the upper triangle against the full fraction-free
elimination with gcd reduction).  The references below are the checker's previous code:
Fraction sums of products, Faddeev-LeVerrier on Fractions, elimination on the whole matrix."""

from __future__ import annotations

import math
from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from certify.checker import exact
from certify.checker import expbound as checker
from certify.checker import rational as R  # noqa: N812 - as in the checker
from tests.reference.profile import examples

Mat = list[list[Fraction]]

_q = st.builds(Fraction, st.integers(-60, 60), st.sampled_from([1, 2, 3, 7, 16, 1024, 3**20]))


def _ref_matmul(a: Mat, b: Mat) -> Mat:
    bt = list(zip(*b, strict=True))
    return [[sum((x * y for x, y in zip(r, c, strict=True)), Fraction(0)) for c in bt] for r in a]


def _ref_norm_bound(m: Mat) -> Fraction:
    r = max(sum((abs(x) for x in row), Fraction(0)) for row in m)
    c = max(sum((abs(x) for x in col), Fraction(0)) for col in zip(*m, strict=True))
    return R.sqrt_up(min(exact.fro2(m), r * c))


def _ref_charpoly(a: Mat) -> list[Fraction]:
    n = len(a)
    c = [Fraction(1)]
    m = exact.eye(n, Fraction(0))
    for k in range(1, n + 1):
        m = exact.lin(_ref_matmul(a, m), exact.eye(n, c[-1]))
        c.append(-sum((_ref_matmul(a, m)[i][i] for i in range(n)), Fraction(0)) / k)
    return c


def _ref_is_psd_int(m: list[list[int]]) -> bool:
    """The full-matrix elimination with gcd reduction (the checker's previous is_psd_int)."""
    n = len(m)
    a = [list(r) for r in m]
    for k in range(n):
        p = a[k][k]
        if p < 0:
            return False
        if p == 0:
            if any(a[k][j] for j in range(k + 1, n)):
                return False
            continue
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                a[i][j] = p * a[i][j] - a[i][k] * a[k][j]
        d = math.gcd(*(a[i][j] for i in range(k + 1, n) for j in range(k + 1, n)))
        if d > 1:
            for i in range(k + 1, n):
                for j in range(k + 1, n):
                    a[i][j] //= d
    return True


def _ref_step(G: Mat, h: Fraction) -> tuple[list[list[int]], int]:
    """The Taylor step on T_j (the checker now carries T_j^T, whose rows of X^T are sparse)."""
    n, one = len(G), checker.ONE
    g = checker.norm_bound(G) * h
    Gi, dG = exact.scaled(G)
    den, Xi = dG * h.denominator, [[x * h.numerator for x in r] for r in Gi]
    term = [[one * int(i == k) for k in range(n)] for i in range(n)]
    total = [list(r) for r in term]
    fact, j, rem = 1, 0, Fraction(1)
    while rem * one > 1:
        j += 1
        fact *= j
        term = [[x // (den * j) for x in r] for r in _ref_imul(term, Xi)]
        total = [[x + y for x, y in zip(r, q, strict=True)] for r, q in zip(total, term,
                                                                              strict=True)]
        rem = g ** (j + 1) / (fact * (j + 1)) / (1 - g / (j + 2))
    return total, math.ceil(rem * one) + 3 * n * j + n


def _ref_expm(G: Mat, t: Fraction) -> tuple[list[list[int]], int]:
    n, j, nb = len(G), 0, checker.norm_bound(G)
    while nb * t / (1 << j) > Fraction(1, 2):
        j += 1
    e = _ref_step(G, t / (1 << j)) if t else ([[checker.ONE * int(i == k) for k in range(n)]
                                               for i in range(n)], 0)
    for _ in range(j):
        e = checker._mul(e, e)
    return e


def _ref_imul(a: list[list[int]], b: list[list[int]]) -> list[list[int]]:
    return [[sum(x * y for x, y in zip(r, c, strict=True)) for c in zip(*b, strict=True)]
            for r in a]


@st.composite
def matrix_pairs(draw: st.DrawFn) -> tuple[Mat, Mat]:
    """a (r x k) and b (k x c), vectors (c = 1) included."""
    r, k, c = draw(st.integers(1, 5)), draw(st.integers(1, 5)), draw(st.integers(1, 5))
    a = [[draw(_q) for _ in range(k)] for _ in range(r)]
    return a, [[draw(_q) for _ in range(c)] for _ in range(k)]


@st.composite
def symmetric_ints(draw: st.DrawFn) -> list[list[int]]:
    """B B^T + c I (often singular, often just below or above the PSD boundary), with zero
    rows and columns sometimes, entries up to 2^bits (PD_BITS-sized ones included)."""
    n = draw(st.integers(1, 7))
    k = draw(st.integers(0, n))
    bits = draw(st.sampled_from([2, 8, checker.PD_BITS // 2, 70]))
    b = [[draw(st.integers(-(2**bits), 2**bits)) for _ in range(k)] for _ in range(n)]
    c = draw(st.integers(-3, 3)) * draw(st.sampled_from([0, 1, 2**bits]))
    m = [[sum(b[i][t] * b[j][t] for t in range(k)) + (c if i == j else 0) for j in range(n)]
         for i in range(n)]
    for z in draw(st.lists(st.integers(0, n - 1), max_size=2)):
        for j in range(n):
            m[z][j] = m[j][z] = 0
    return m


@settings(max_examples=examples(100))
@given(matrix_pairs())
def test_matmul_and_scaling_are_the_fraction_formulas(ab: tuple[Mat, Mat]) -> None:
    a, b = ab
    assert exact.matmul(a, b) == _ref_matmul(a, b)
    assert checker.norm_bound(a) == _ref_norm_bound(a)
    mi, d = exact.scaled(a)
    assert d == math.lcm(*(x.denominator for r in a for x in r))
    assert mi == [[int(x * d) for x in r] for r in a]
    assert exact.imul(mi, exact.scaled(b)[0]) == _ref_imul(mi, exact.scaled(b)[0])


@settings(max_examples=examples(60))
@given(st.integers(1, 6).flatmap(lambda n: st.lists(st.lists(_q, min_size=n, max_size=n),
                                                       min_size=n, max_size=n)))
def test_charpoly_is_faddeev_leverrier_on_fractions(a: Mat) -> None:
    assert exact.charpoly(a) == _ref_charpoly(a)


@settings(max_examples=examples(40))
@given(st.integers(1, 5).flatmap(lambda n: st.lists(st.lists(_q, min_size=n, max_size=n),
                                                       min_size=n, max_size=n)),
       st.integers(0, 10))
def test_the_taylor_step_gives_the_same_integers(G: Mat, k: int) -> None:
    h = Fraction(1, 2**k)
    if checker.norm_bound(G) * h <= 1:  # else the step refuses (expm scales t down first)
        assert checker.step(G, h) == _ref_step(G, h)
    assert checker.expm(G, Fraction(k, 3)) == _ref_expm(G, Fraction(k, 3))


@settings(max_examples=examples(200))
@given(symmetric_ints())
def test_psd_is_the_full_elimination(m: list[list[int]]) -> None:
    assert exact.is_psd_int(m) is _ref_is_psd_int(m)
    q = [[Fraction(x, 12) for x in r] for r in m]
    assert exact.is_psd(q) is _ref_is_psd_int(m)  # a positive scale keeps the answer


@settings(max_examples=examples(60))
@given(symmetric_ints(), st.data())
def test_an_asymmetric_matrix_is_not_psd(m: list[list[int]], data: st.DataObject) -> None:
    n = len(m)
    i, j = data.draw(st.integers(0, n - 1)), data.draw(st.integers(0, n - 1))
    m[i][j] += data.draw(st.integers(1, 5))
    if i != j:
        # refused (the previous elimination answered for such a matrix, but no caller passes
        # one: is_psd tested the symmetry first, the partition's matrices are symmetric)
        assert not exact.is_psd_int(m)
        assert not exact.is_psd([[Fraction(x) for x in r] for r in m])
    else:  # still symmetric: a larger diagonal entry, the same answer as the reference
        assert exact.is_psd_int(m) is _ref_is_psd_int(m)
