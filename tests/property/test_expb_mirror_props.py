"""The generator's flint mirror of the checker's eq. (expABK) test gives the checker's integers
and the checker's answers (certify/constants/expb_mirror.py; proofs/certificate-format.md).

Every primitive is compared on random inputs (same integers, same radius, same boolean), and
the whole partition test on random and on tampered evidence (same accept / reject)."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from certify.checker import exact
from certify.checker import expbound as checker
from certify.constants import expb_mirror as mirror
from tests.reference.profile import examples

Mat = list[list[Fraction]]

_q = st.builds(Fraction, st.integers(-40, 40), st.sampled_from([1, 2, 3, 4, 5, 8, 16, 1024]))


@st.composite
def rational_matrices(draw: st.DrawFn, max_n: int = 4) -> Mat:
    n = draw(st.integers(1, max_n))
    return [[draw(_q) for _ in range(n)] for _ in range(n)]


@st.composite
def symmetric_ints(draw: st.DrawFn) -> list[list[int]]:
    """Symmetric integer matrices around the PSD boundary: B B^T (often singular), B B^T - c I,
    B B^T + c I, with entries up to 2^bits."""
    n = draw(st.integers(1, 7))
    k = draw(st.integers(1, n))
    bits = draw(st.sampled_from([2, 8, 40, 70]))
    b = [[draw(st.integers(-(2**bits), 2**bits)) for _ in range(k)] for _ in range(n)]
    m = [[sum(b[i][r] * b[j][r] for r in range(k)) for j in range(n)] for i in range(n)]
    c = draw(st.integers(-3, 3)) * draw(st.sampled_from([0, 1, 2**bits]))
    return [[x + (c if i == j else 0) for j, x in enumerate(r)] for i, r in enumerate(m)]


@settings(max_examples=examples(200))
@given(symmetric_ints())
def test_psd_decision_is_the_checkers(m: list[list[int]]) -> None:
    assert mirror.psd_int(m) is exact.is_psd_int(m)


@settings(max_examples=examples(60))
@given(symmetric_ints(), st.integers(0, 2**130))
def test_psd_cut_is_the_checkers(m: list[list[int]], d: int) -> None:
    assert mirror.psd_cut(d, m) is checker._psd_cut(d, m)


@settings(max_examples=examples(60))
@given(rational_matrices(6))
def test_norms_and_scaling_are_the_checkers(G: Mat) -> None:
    assert mirror.norm_bound(G) == checker.norm_bound(G)
    assert mirror.scaled(G) == exact.scaled(G)
    mi, _ = mirror.scaled(G)
    assert mirror.inorm(mi) == checker._inorm(mi)
    assert mirror.imul(mi, mi) == exact.imul(mi, mi)
    for q in (G[0][0], abs(G[-1][0]) + Fraction(1, 3)):
        assert mirror.up64(abs(q)) == checker._up64(abs(q))


@settings(max_examples=examples(40))
@given(rational_matrices(), st.integers(0, 12), st.integers(0, 3))
def test_steps_and_exponentials_give_the_checkers_integers(G: Mat, k: int, r: int) -> None:
    h = Fraction(1, 2**k)
    if checker.norm_bound(G) * h <= 1:
        assert mirror.step(G, h) == checker.step(G, h)
    t = Fraction(r) + h
    e = mirror.expm(G, t)
    assert e == checker.expm(G, t)
    assert mirror.mul(e, e) == checker._mul(e, e)


@settings(max_examples=examples(40))
@given(rational_matrices(3), st.data())
def test_refutations_are_the_checkers(G: Mat, data: st.DataObject) -> None:
    n = len(G)
    v = [data.draw(_q) for _ in range(n)]
    t = data.draw(st.sampled_from([Fraction(0), Fraction(1, 3), Fraction(2), Fraction(5, 2)]))
    M = data.draw(st.builds(Fraction, st.integers(-1, 400), st.just(100)))
    for strict in (True, False):
        assert mirror.refuted(G, M, t, v, strict) is checker.refuted(G, M, t, v, strict)


@settings(max_examples=examples(40))
@given(rational_matrices(3), st.data())
def test_lyapunov_tests_are_the_checkers(G: Mat, data: st.DataObject) -> None:
    n = len(G)
    half = [[data.draw(_q) for _ in range(n)] for _ in range(n)]
    P = [[sum((half[i][r] * half[j][r] for r in range(n)), Fraction(0)) + (i == j)
          for j in range(n)] for i in range(n)]
    c_lo, c_hi, M = (data.draw(st.builds(Fraction, st.integers(1, 200), st.just(16)))
                     for _ in range(3))
    assert mirror.lyapunov(G, P, c_lo, c_hi, M) is checker.lyapunov(G, P, c_lo, c_hi, M)


# ---------------------------------------------------------------- the whole partition test

G2 = [[Fraction(0), Fraction(1)], [Fraction(0), Fraction(-1)]]  # e^{Gt} = Pi + e^-t (I - Pi)
EV2: dict[str, object] = {
    "Pi": [[Fraction(1), Fraction(1)], [Fraction(0), Fraction(0)]],
    "pi_norm": Fraction(14142135623730951, 10**16),
    "P": [[Fraction(1), Fraction(0)], [Fraction(0), Fraction(1)]],
    "c_lo": Fraction(1), "c_hi": Fraction(1)}


@settings(max_examples=examples(40))
@given(st.integers(1, 10), st.integers(0, 600), st.integers(1, 3000),
       st.sampled_from(["none", "P", "c_lo", "pi_norm", "Pi"]))
def test_partition_answers_are_the_checkers(j: int, count: int, m: int, tamper: str) -> None:
    # M from below |I| = 1 to well above S = sqrt 2; pieces from too few to enough
    M = Fraction(m, 1000)
    ev = {**EV2, "segments": [(Fraction(1, 2**j), count)]}
    if tamper == "P":
        ev["P"] = [[Fraction(1), Fraction(1, 1000)], [Fraction(1, 1000), Fraction(1)]]
    elif tamper == "c_lo":
        ev["c_lo"] = Fraction(1) + Fraction(1, 10**9)
    elif tamper == "pi_norm":
        ev["pi_norm"] = Fraction(14142, 10**4)
    elif tamper == "Pi":
        ev["Pi"] = [[Fraction(1), Fraction(0)], [Fraction(0), Fraction(0)]]
    assume(count * Fraction(1, 2**j) < 40)  # the checker's pure-Python run stays short
    assert mirror.proved(G2, M, ev) is checker.proved(G2, M, ev)


@settings(max_examples=examples(40))
@given(st.integers(1, 4), st.data())
def test_p_norm_tail_is_the_checkers(n: int, data: st.DataObject) -> None:
    # E near Pi (the end of a partition), a positive definite P, radius and M drawn
    from flint import fmpz_mat

    Pi = [[data.draw(_q) / 4 for _ in range(n)] for _ in range(n)]
    half = [[data.draw(_q) for _ in range(n)] for _ in range(n)]
    P = [[sum((half[i][r] * half[j][r] for r in range(n)), Fraction(0)) + (i == j)
          for j in range(n)] for i in range(n)]
    Em = [[int(Pi[i][j] * mirror.ONE) + data.draw(st.integers(-(2**120), 2**120))
           for j in range(n)] for i in range(n)]
    rad = data.draw(st.integers(0, 2**100))
    c = (data.draw(st.builds(Fraction, st.integers(0, 40), st.just(8))), Fraction(1, 2),
         Fraction(3))
    M = data.draw(st.builds(Fraction, st.integers(1, 400), st.just(16)))
    assert mirror._tail_p(fmpz_mat(Em), rad, Pi, P, c, M) is \
        checker._tail_p(Em, rad, Pi, P, c, M)
