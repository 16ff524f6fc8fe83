"""Rigorous |M|_2 (certify.numeric.norms): containment of a 200-digit mpmath SVD and tightness."""

from __future__ import annotations

import random
from fractions import Fraction

import mpmath
import pytest
from flint import arb, arb_mat, ctx
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.numeric.balls import lower_q, upper_q
from certify.numeric.norms import arb_mat_q, enclose_norm2, upper_norm2
from tests.reference.profile import examples

Matrix = tuple[tuple[Fraction, ...], ...]


def _ref_norm(M: Matrix) -> Fraction:
    """Largest singular value by mpmath's SVD at 200 digits (independent of flint)."""
    with mpmath.workdps(200):
        mm = mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in M])
        s = mpmath.svd_r(mm, compute_uv=False)
        top = max(s[i] for i in range(len(s)))
        return Fraction(mpmath.nstr(top, 190, min_fixed=-mpmath.inf, max_fixed=mpmath.inf))


def assert_tight_enclosure(M: Matrix, prec: int = 128,
                           max_rel: Fraction = Fraction(1, 10**30)) -> None:
    with ctx.workprec(prec):
        b = enclose_norm2(arb_mat_q(M))
        # endpoints are rounded at the current precision: read them inside the scope
        lo, hi = lower_q(b), upper_q(b)
    ref = _ref_norm(M)
    # the reference has 190 correct digits: a margin of 1e-180 relative keeps it honest
    slack = abs(ref) * Fraction(1, 10**180)
    assert lo <= ref + slack and ref - slack <= hi, (M, lo, ref, hi)
    if ref == 0:
        assert hi == 0
    else:
        assert (hi - lo) / ref < max_rel, (M, float((hi - lo) / ref))


def _q(rows: list[list[int | Fraction]]) -> Matrix:
    return tuple(tuple(Fraction(x) for x in r) for r in rows)


def test_paper_A_is_golden_ratio() -> None:
    with ctx.workprec(128):
        b = enclose_norm2(arb_mat_q(_q([[-1, 1], [0, 1]])))
        phi = (1 + arb(5).sqrt()) / 2
        assert b.overlaps(phi)
        assert b.rad() / b.mid() < arb(10) ** -30
    assert_tight_enclosure(_q([[-1, 1], [0, 1]]))


def test_paper_A_plus_BK() -> None:
    assert_tight_enclosure(_q([[-1, 1], [0, -2]]))


@pytest.mark.parametrize(
    "M",
    [
        _q([[1, 0, 0], [0, 1, 0], [0, 0, 1]]),  # identity: triple singular value
        _q([[0, 0], [0, 0]]),  # zero matrix
        _q([[Fraction(3, 5), Fraction(-4, 5)], [Fraction(4, 5), Fraction(3, 5)]]),  # rotation
        _q([[0, 1, 0], [0, 0, 1], [1, 0, 0]]),  # permutation
        _q([[2, 0], [0, -2]]),  # repeated with a sign
        _q([[1], [2], [2]]),  # column vector: Euclidean norm 3
        _q([[1, 2, 2]]),  # row vector
        _q([[Fraction(1, 3)]]),
        _q([[1, 2, 3], [4, 5, 6]]),  # rectangular
        _q([[1, 10**6], [0, 1]]),  # badly conditioned
    ],
)
def test_special_matrices(M: Matrix) -> None:
    assert_tight_enclosure(M)


def test_vectors_exact_value() -> None:
    with ctx.workprec(128):
        assert enclose_norm2(arb_mat_q(_q([[1], [2], [2]]))).overlaps(arb(3))
        b = enclose_norm2(arb_mat_q(_q([[1, 1]])))
        assert b.overlaps(arb(2).sqrt())


def test_32x32_random_tight() -> None:
    rng = random.Random(20261213)
    n = 32
    M = tuple(
        tuple(Fraction(rng.randint(-100, 100), rng.randint(1, 50)) for _ in range(n))
        for _ in range(n)
    )
    assert_tight_enclosure(M)


def test_ball_input_contains_every_member() -> None:
    # a ball matrix [1 +/- 1e-10]*I: every member has norm in [1 - 1e-10, 1 + 1e-10]
    with ctx.workprec(128):
        r = arb(1) / 10**10
        M = arb_mat(2, 2, [arb(1).union(arb(1) + r), 0, 0, arb(1) - r])
        b = enclose_norm2(M)
        assert b.contains(arb(1)) and b.contains(arb(1) + r)
        assert b.rad() < r * 2


def test_lower_precision_still_contains() -> None:
    assert_tight_enclosure(_q([[-1, 1], [0, 1]]), prec=53, max_rel=Fraction(1, 10**14))


def test_upper_norm2_is_an_upper_bound() -> None:
    M = _q([[-1, 1], [0, 1]])
    with ctx.workprec(128):
        u = upper_q(upper_norm2(arb_mat_q(M)))
        assert lower_q(upper_norm2(arb_mat_q(M))) <= 0  # one-sided: the lower end carries nothing
    assert u >= _ref_norm(M)


def test_empty_matrix_rejected() -> None:
    with pytest.raises(ValueError, match="empty"):
        enclose_norm2(arb_mat(0, 0))


_entry = st.fractions(min_value=-20, max_value=20, max_denominator=30)


@st.composite
def _rational_matrices(draw: st.DrawFn) -> Matrix:
    r = draw(st.integers(1, 6))
    c = draw(st.integers(1, 6))
    return tuple(tuple(draw(_entry) for _ in range(c)) for _ in range(r))


# determinism and deadlines come from the tests/conftest.py profile
@settings(max_examples=examples(60))
@given(_rational_matrices())
def test_random_rational_matrices(M: Matrix) -> None:
    assert_tight_enclosure(M)


# ------------------------------------------------------------------ tightening with precision


def _mp_norm(M: Matrix, dps: int) -> mpmath.mpf:
    with mpmath.workdps(dps):
        mm = mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in M])
        s = mpmath.svd_r(mm, compute_uv=False)
        return max(s[i] for i in range(len(s)))


@pytest.mark.parametrize("prec", [512, 1024, 4096])
def test_enclosure_tightens_with_precision(prec: int) -> None:
    # Ogita-Aishima refinement squares the error per step: the step count grows with the
    # precision, so the relative width stays ~2^-prec (it once stopped near 1e-130 from 512 bits)
    rnd = random.Random(7)
    M = tuple(tuple(Fraction(rnd.randint(-9, 9), rnd.randint(1, 7)) for _ in range(5))
              for _ in range(5))
    with ctx.workprec(prec):
        b = enclose_norm2(arb_mat_q(M))
        lo, hi = lower_q(b), upper_q(b)
    assert 0 < lo <= hi
    # 16 bits of slack for the Gershgorin radius and the outward rounding
    assert (hi - lo) / hi < Fraction(1, 2 ** (prec - 16))
    dps = prec * 3 // 10 + 40  # > prec bits of reference
    with mpmath.workdps(dps):
        ref = _mp_norm(M, dps)
        # the reference is good to ~dps digits: compare with 10^-(dps - 10) relative slack
        slack = ref * mpmath.mpf(10) ** (-(dps - 10))
        lo_mp = mpmath.mpf(lo.numerator) / lo.denominator
        hi_mp = mpmath.mpf(hi.numerator) / hi.denominator
        assert lo_mp <= ref + slack and ref - slack <= hi_mp


def test_margin_of_1e_200_is_decided_at_4096_bits() -> None:
    from certify.numeric.balls import lt
    from certify.numeric.truth import Truth

    M = ((Fraction(-1), Fraction(1)), (Fraction(0), Fraction(1)))  # |M| = golden ratio
    with mpmath.workdps(400):
        phi = (1 + mpmath.sqrt(5)) / 2
        above = Fraction(mpmath.nstr(phi + mpmath.mpf(10) ** -200, 390, min_fixed=-mpmath.inf,
                                     max_fixed=mpmath.inf))
    with ctx.workprec(4096):
        b = enclose_norm2(arb_mat_q(M))
        assert lt(b, arb(above.numerator) / above.denominator) is Truth.TRUE
    with ctx.workprec(512):  # 2^-512 ~ 1e-154 relative cannot resolve 1e-200: undecided
        b = enclose_norm2(arb_mat_q(M))
        assert lt(b, arb(above.numerator) / above.denominator) is Truth.UNKNOWN


# ------------------------------------------------------------------ the checker's norm evidence


@pytest.mark.parametrize("M", [
    ((Fraction(-1), Fraction(1)), (Fraction(0), Fraction(1))),  # golden ratio
    ((Fraction(2), Fraction(0)), (Fraction(0), Fraction(1))),  # exactly 2, e1 exact
    ((Fraction(0), Fraction(0)), (Fraction(0), Fraction(0))),
    tuple(tuple(Fraction((3 * i + 5 * j) % 7 - 3, 1 + (i + j) % 3) for j in range(5))
          for i in range(5)),
])
def test_norm_evidence_is_what_the_checker_accepts(M: Matrix) -> None:
    from certify.checker.verify import _norm2  # the checker's own test of the hint
    from certify.numeric.norm_evidence import prove_norm2

    lower, ev = prove_norm2(M)
    hint = {"upper": str(ev.upper), "vector": [str(x) for x in ev.vector]}
    iv = _norm2([list(r) for r in M], hint, "norm")
    assert iv.v == (lower, ev.upper)  # the recorded lower end is exactly the checker's
    ref = _ref_norm(M)
    slack = abs(ref) * Fraction(1, 10**180)  # 190 correct reference digits
    assert lower <= ref + slack and ref - slack <= ev.upper
    assert ev.upper - lower <= abs(ref) * Fraction(1, 10**60) + slack  # tight to ~256 bits
    if M[0][0] == 2:
        assert ev.upper == 2 and ev.vector == (Fraction(1), Fraction(0))


def _loop_frobenius(M: arb_mat) -> arb:
    s = arb(0)
    for i in range(M.nrows()):
        for j in range(M.ncols()):
            s += M[i, j] * M[i, j]
    return s.nonnegative_part().sqrt()


def _loop_holder(M: arb_mat) -> arb:
    r, c = M.nrows(), M.ncols()
    rows, cols = [arb(0)] * r, [arb(0)] * c
    for i in range(r):
        for j in range(c):
            rows[i] += abs(M[i, j])
            cols[j] += abs(M[i, j])
    n_inf, n_1 = rows[0], cols[0]
    for x in rows[1:]:
        n_inf = n_inf.max(x)
    for x in cols[1:]:
        n_1 = n_1.max(x)
    return (n_1 * n_inf).sqrt()


@pytest.mark.parametrize("shape", [(1, 1), (1, 5), (5, 1), (3, 4), (32, 32)])
def test_bulk_norm_bounds_are_the_entry_loops(shape: tuple[int, int]) -> None:
    """frobenius_upper / holder_upper sum over arb_mat.entries() in C-level maps: the same
    additions in the same order as the entry-by-entry loops, so the same balls exactly."""
    from certify.numeric.norms import frobenius_upper, holder_upper

    rng = random.Random(5)
    r, c = shape
    with ctx.workprec(128):
        M = arb_mat(r, c, [arb(rng.uniform(-3, 3)) for _ in range(r * c)]) / 3  # balls
        for got, ref in ((frobenius_upper(M), _loop_frobenius(M)),
                         (holder_upper(M), _loop_holder(M))):
            assert got.mid() == ref.mid() and got.rad() == ref.rad()
