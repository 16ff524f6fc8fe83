"""M_sigma of eq. expABK: certified sup of |e^{(A+BK+sigma I)t}| against independent references.

References: closed forms, and mpmath (expm + SVD at 200 digits, never flint) with dense
evaluation and golden-section maximisation.  A small pure-Fraction verifier replays the evidence
of the paper's example, following proofs/exp-bound-evidence.md.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction
from math import isqrt

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.constants.exp_bound import (
    ExpSupKind,
    auto_M_sigma,
    enclose_exp_sup,
    estimate_exp_sup,
    prove_exp_bound,
)
from certify.numeric.truth import Truth
from tests.reference.profile import examples

Matrix = tuple[tuple[Fraction, ...], ...]
PAPER_ACL: Matrix = ((Fraction(-1), Fraction(1)), (Fraction(0), Fraction(-2)))
SQRT2 = Fraction(mpmath.nstr(mpmath.sqrt(mpmath.mpf(2)), 60, min_fixed=-60, max_fixed=60))
# SQRT2 has 60 correct digits; comparisons below are at the 1e-7 level (or exact slack 1e-50)
EPS50 = Fraction(1, 10**50)


def _q(rows: list[list[int | Fraction]]) -> Matrix:
    return tuple(tuple(Fraction(x) for x in r) for r in rows)


# ------------------------------------------------------------------ paper example


def test_paper_example_is_asymptotic_sqrt2() -> None:
    sup = enclose_exp_sup(PAPER_ACL, Fraction(1))
    assert sup.kind is ExpSupKind.ASYMPTOTIC
    assert sup.witness_t is None
    assert sup.upper is not None
    assert sup.lower <= SQRT2 + EPS50 and sup.upper >= SQRT2 - EPS50
    # the brief's tightness requirement: within 1e-6 relative of the true value sqrt(2)
    assert sup.upper / SQRT2 - 1 < Fraction(1, 10**6)
    json.dumps(sup.evidence)  # the evidence is JSON-serialisable


def test_paper_M_sigma_half_fails_at_t0() -> None:
    chk = prove_exp_bound(PAPER_ACL, Fraction(1), Fraction(1, 2))
    assert chk.truth is Truth.FALSE
    assert chk.witness_t == 0
    assert "t = 0" in chk.detail


def test_paper_M_sigma_three_halves_holds() -> None:
    chk = prove_exp_bound(PAPER_ACL, Fraction(1), Fraction(3, 2))
    assert chk.truth is Truth.TRUE
    assert chk.margin_lower is not None and chk.margin_lower > 0
    assert _verify_evidence(PAPER_ACL, Fraction(1), Fraction(3, 2), chk.evidence)


def test_paper_just_below_sqrt2_fails_by_the_limit() -> None:
    chk = prove_exp_bound(PAPER_ACL, Fraction(1), Fraction(14142, 10000))
    assert chk.truth is Truth.FALSE
    assert chk.witness_t is None  # the limit Pi is the witness
    assert chk.margin_upper is not None and chk.margin_upper < 0


def test_paper_auto_M_sigma() -> None:
    res = auto_M_sigma(PAPER_ACL, Fraction(1))
    assert res is not None
    M, sup = res
    # sqrt(2) is approached only as t -> oo: 1e-5 of headroom (auto_M_sigma), plus the rounding
    # up to 12 significant digits
    assert M >= SQRT2 and Fraction(11, 10**6) > M / SQRT2 - 1
    assert sup.upper is not None and sup.upper <= M
    assert len(str(M.numerator)) <= 13  # a short rational (<= 12 significant digits)
    assert prove_exp_bound(PAPER_ACL, Fraction(1), M).truth is Truth.TRUE


def test_paper_estimate() -> None:
    # float estimate: only close (1e-9 relative is a loose bound for double rounding)
    assert abs(estimate_exp_sup(PAPER_ACL, Fraction(1)) - math.sqrt(2)) < 1e-9


# ------------------------------------------------------------------ other structured cases


@pytest.mark.parametrize(
    ("Acl", "sigma"),
    [
        (_q([[-1, 0], [0, -2]]), Fraction(1, 2)),  # diagonal
        (_q([[-1, 2], [-2, -1]]), Fraction(1, 2)),  # normal (rotation with decay)
        (_q([[-3]]), Fraction(1)),
        (_q([[-3]]), Fraction(3)),  # F = 0: e^{Ft} = 1
        (_q([[0, 0], [0, 0]]), Fraction(0)),
    ],
)
def test_normal_F_has_S_one_at_t0(Acl: Matrix, sigma: Fraction) -> None:
    sup = enclose_exp_sup(Acl, sigma)
    assert sup.kind in (ExpSupKind.ATTAINED, ExpSupKind.ASYMPTOTIC)
    assert sup.lower == 1
    assert sup.upper is not None and 1 <= sup.upper <= 1 + Fraction(1, 10**6)


def _mp_norm(X: mpmath.matrix) -> mpmath.mpf:
    s = mpmath.svd_r(X, compute_uv=False)
    return max(s[i] for i in range(len(s)))


def _mp_sup(F: Matrix, T: float, grid: int) -> tuple[mpmath.mpf, mpmath.mpf]:
    """(sup, argmax) of |expm(F t)| on [0, T]: dense grid, then golden section (mpmath only)."""
    Fm = mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in r] for r in F])

    def f(t: mpmath.mpf) -> mpmath.mpf:
        return _mp_norm(mpmath.expm(Fm * t))

    ts = [mpmath.mpf(T) * k / grid for k in range(grid + 1)]
    vals = [f(t) for t in ts]
    k = max(range(len(vals)), key=lambda i: vals[i])
    lo, hi = ts[max(k - 1, 0)], ts[min(k + 1, grid)]
    g = (mpmath.sqrt(5) - 1) / 2
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    fa, fb = f(a), f(b)
    for _ in range(120):
        if fa > fb:
            hi, b, fb = b, a, fa
            a = hi - g * (hi - lo)
            fa = f(a)
        else:
            lo, a, fa = a, b, fb
            b = lo + g * (hi - lo)
            fb = f(b)
    t = (lo + hi) / 2
    return max(f(t), vals[k]), t


def test_jordan_block_interior_maximum_vs_mpmath() -> None:
    # F = [[-1, 4], [0, -1]]: |e^{Ft}| = e^{-t} (2t + sqrt(4t^2 + 1)), maximum at t = sqrt(3)/2
    Acl = _q([[-1, 4], [0, -1]])
    with mpmath.workdps(200):
        ref, t_ref = _mp_sup(Acl, 6.0, 60)
        closed = mpmath.exp(-mpmath.sqrt(3) / 2) * (2 + mpmath.sqrt(3))
        # golden section to ~1e-26 in t leaves ~1e-52 in the value (a quadratic peak)
        assert abs(ref - closed) < mpmath.mpf(10) ** -50
        assert abs(t_ref - mpmath.sqrt(3) / 2) < mpmath.mpf(10) ** -25
        R = Fraction(mpmath.nstr(ref, 120, min_fixed=-200, max_fixed=200))
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.kind is ExpSupKind.ATTAINED
    assert sup.upper is not None
    assert sup.lower <= R * (1 + EPS50) and sup.upper >= R
    assert sup.upper / R - 1 < Fraction(1, 10**6)
    assert sup.witness_t is not None and abs(float(sup.witness_t) - math.sqrt(3) / 2) < 1e-6


def test_jordan_with_sigma_and_3x3_nonnormal_vs_mpmath() -> None:
    Acl = _q([[-2, 3, 0], [0, -2, 5], [0, 0, -3]])
    sigma = Fraction(1)
    F = tuple(tuple(x + (sigma if i == j else 0) for j, x in enumerate(r))
              for i, r in enumerate(Acl))
    with mpmath.workdps(40):
        ref, _ = _mp_sup(F, 12.0, 120)
        R = Fraction(mpmath.nstr(ref, 35, min_fixed=-60, max_fixed=60))
    sup = enclose_exp_sup(Acl, sigma)
    assert sup.upper is not None
    # 35 reference digits: slack 1e-30 relative
    assert sup.lower <= R * (1 + Fraction(1, 10**30)) and R * (1 - Fraction(1, 10**30)) <= sup.upper
    assert sup.upper / R - 1 < Fraction(1, 10**6)


def test_unstable_is_unbounded_with_witness() -> None:
    Acl = _q([[1, 0], [0, -1]])
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.kind is ExpSupKind.UNBOUNDED and sup.upper is None
    chk = prove_exp_bound(Acl, Fraction(0), Fraction(1000))
    assert chk.truth is Truth.FALSE
    assert chk.witness_t is not None
    # independent check of the witness: |e^{Ft}| = e^t
    assert math.exp(float(chk.witness_t)) > 1000


def test_sigma_too_large_is_unbounded() -> None:
    # paper A+BK with sigma = 3/2 > decay rate 1: F has eigenvalue 1/2
    chk = prove_exp_bound(PAPER_ACL, Fraction(3, 2), Fraction(10))
    assert chk.truth is Truth.FALSE and chk.witness_t is not None


def test_non_semisimple_zero_is_unbounded() -> None:
    Acl = _q([[0, 1], [0, 0]])
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.kind is ExpSupKind.UNBOUNDED
    assert "semisimple" in sup.reason
    chk = prove_exp_bound(Acl, Fraction(0), Fraction(50))
    assert chk.truth is Truth.FALSE
    assert chk.witness_t is not None and float(chk.witness_t) > 49  # |e^{Ft}| <= 1 + t


def test_plus_minus_pair_is_unbounded() -> None:
    # eigenvalues +1, -1: gcd(m(x), m(-x)) catches the pair, which is not on the imaginary axis
    sup = enclose_exp_sup(_q([[0, 1], [1, 0]]), Fraction(0))
    assert sup.kind is ExpSupKind.UNBOUNDED


def test_oscillatory_is_unresolved_with_a_valid_loose_bound() -> None:
    # a non-normal rotation (eigenvalues +-2i) coupled to a decaying mode: bounded, not convergent
    Acl = _q([[0, 4, 0], [-1, 0, 0], [1, 2, -1]])
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.kind is ExpSupKind.UNRESOLVED
    assert "not within 1e-07 because" in sup.reason
    assert sup.upper is not None and 2 < sup.lower < sup.upper < 3  # valid, loose
    assert prove_exp_bound(Acl, Fraction(0), Fraction(3)).truth is Truth.TRUE
    assert prove_exp_bound(Acl, Fraction(0), Fraction(2)).truth is Truth.FALSE
    assert prove_exp_bound(Acl, Fraction(0), (sup.lower + sup.upper) / 2).truth is Truth.UNKNOWN


def test_rotation_plus_decay_is_dissipative() -> None:
    # e^{Ft} = diag(rotation(t), e^{-t}): S = 1 exactly (F + F^T <= 0)
    Acl = _q([[0, 1, 0], [-1, 0, 0], [0, 0, -1]])
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.kind is ExpSupKind.ATTAINED and sup.lower == 1 and sup.upper == 1


@pytest.mark.parametrize(
    "A",
    [
        [[0, 4, 0], [-1, 0, 0], [1, 2, -1]],  # non-normal rotation coupled to a decaying mode
        [[0, 1, 1], [-1, 0, 2], [0, 0, -1]],
        [[0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 2], [0, 0, -2, 0]],  # two frequencies
        [[0, 1, 0], [-1, 0, 0], [0, 0, 0]],  # rotation and a zero eigenvalue
    ],
)
def test_oscillatory_upper_bounds_a_dense_mpmath_scan(A: list[list[int]]) -> None:
    Acl = _q(A)
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.kind in (ExpSupKind.UNRESOLVED, ExpSupKind.ATTAINED) and sup.upper is not None
    # |e^{Ft}| is almost periodic: a scan over [0, 30] is a lower estimate of S (not a proof);
    # the certified upper bound must dominate it and the certified lower bound must not
    with mpmath.workdps(20):
        Fm = mpmath.matrix(A)
        scan = max(_mp_norm(mpmath.expm(Fm * (mpmath.mpf(k) / 4))) for k in range(121))
    assert Fraction(mpmath.nstr(scan, 15, min_fixed=-30, max_fixed=30)) <= sup.upper
    assert sup.lower >= 1


def test_semisimple_zero_with_finite_maximum_above_limit() -> None:
    # F = diag(0) + non-normal stable block: max attained at finite t, above |Pi| = 1
    Acl = _q([[0, 0, 0], [0, -1, 6], [0, 0, -1]])
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.kind is ExpSupKind.ATTAINED
    with mpmath.workdps(40):
        ref, _ = _mp_sup(_q([[-1, 6], [0, -1]]), 6.0, 60)  # the 2x2 block dominates (> 1)
        R = Fraction(mpmath.nstr(ref, 35, min_fixed=-60, max_fixed=60))
    assert sup.upper is not None
    assert sup.lower <= R * (1 + Fraction(1, 10**30)) and sup.upper >= R
    assert sup.upper / R - 1 < Fraction(1, 10**6)


def test_dissipative_F_proves_M_sigma_one_exactly() -> None:
    # F = diag(-1/2, -3/2) + a small skew part: F + F^T <= 0, so S = 1 exactly
    Acl = _q([[-1, 1], [-1, -2]])
    sup = enclose_exp_sup(Acl, Fraction(1, 2))
    assert sup.lower == 1 and sup.upper == 1 and sup.witness_t == 0
    assert prove_exp_bound(Acl, Fraction(1, 2), Fraction(1)).truth is Truth.TRUE
    res = auto_M_sigma(Acl, Fraction(1, 2))
    assert res is not None and 1 < res[0] <= 1 + Fraction(1, 10**7)  # 1e-8 checker headroom
    # the paper's A+BK with sigma = 1/2 is dissipative too (F + F^T = [[-1, 1], [1, -3]] < 0)
    sup2 = enclose_exp_sup(PAPER_ACL, Fraction(1, 2))
    assert sup2.lower == 1 and sup2.upper == 1


def test_skew_symmetric_F_is_tight_at_one() -> None:
    # e^{Ft} orthogonal for all t: S = 1, and the Lyapunov bound (P = I) is tight
    sup = enclose_exp_sup(_q([[0, 2], [-2, 0]]), Fraction(0))
    assert sup.kind is ExpSupKind.ATTAINED and sup.lower == 1
    assert sup.upper is not None and sup.upper - 1 < Fraction(1, 10**7)


def test_bad_shape_rejected() -> None:
    with pytest.raises(ValueError, match="square"):
        enclose_exp_sup(((Fraction(1), Fraction(2)),), Fraction(0))


# ------------------------------------------------------------------ reference evidence verifier
# A deliberately tiny, pure-Fraction replay of proofs/exp-bound-evidence.md (no flint, no float).


def _mm(X: list[list[Fraction]], Y: list[list[Fraction]]) -> list[list[Fraction]]:
    return [[sum((X[i][k] * Y[k][j] for k in range(len(Y))), Fraction(0))
             for j in range(len(Y[0]))] for i in range(len(X))]


def _sqrt_up(q: Fraction) -> Fraction:
    return Fraction(isqrt(q.numerator * 4**100 // q.denominator) + 1, 2**100)


def _fro_up(X: list[list[Fraction]]) -> Fraction:
    return _sqrt_up(sum((x * x for r in X for x in r), Fraction(0)))


def _exp_up(x: Fraction) -> Fraction:
    assert 0 <= x <= 2
    term, s = Fraction(1), Fraction(1)
    for j in range(1, 31):
        term = term * x / j
        s += term
    return s / (1 - term * x / 31)  # e^x <= S_30 / (1 - x^31/31!)


def _pd(S: list[list[Fraction]]) -> bool:
    """Exact LDL^T: all pivots > 0."""
    A = [r[:] for r in S]
    n = len(A)
    for j in range(n):
        if A[j][j] <= 0:
            return False
        for i in range(j + 1, n):
            f = A[i][j] / A[j][j]
            for k in range(j, n):
                A[i][k] -= f * A[j][k]
    return True


def _norm_le(X: list[list[Fraction]], c: Fraction) -> bool:
    """|X|_2 < c, by c^2 I - X^T X positive definite."""
    W = _mm([list(r) for r in zip(*X, strict=True)], X)
    return c > 0 and _pd([[(c * c if i == j else 0) - W[i][j] for j in range(len(W))]
                          for i in range(len(W))])


def _psd(S: list[list[Fraction]]) -> bool:
    """Exact LDL^T allowing zero pivots (then the row must vanish)."""
    A = [r[:] for r in S]
    n = len(A)
    for j in range(n):
        if A[j][j] < 0 or (A[j][j] == 0 and any(A[j][k] for k in range(j + 1, n))):
            return False
        if A[j][j] == 0:
            continue
        for i in range(j + 1, n):
            f = A[i][j] / A[j][j]
            for k in range(j, n):
                A[i][k] -= f * A[j][k]
    return True


def _verify_evidence(Acl: Matrix, sigma: Fraction, M: Fraction, ev: dict[str, object]) -> bool:
    n = len(Acl)
    Id = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    F = [[Acl[i][j] + sigma * Id[i][j] for j in range(n)] for i in range(n)]
    if ev.get("dissipative"):
        assert _psd([[-(F[i][j] + F[j][i]) for j in range(n)] for i in range(n)])
        assert M >= 1
        return True
    F2 = _mm(F, F)
    nF2 = _fro_up(F2)
    nu = Fraction(str(ev["nu"]))
    assert _norm_le(F, nu)
    nu = Fraction(math.ceil(nu * 2**30), 2**30)  # a shorter bound >= nu keeps Fractions small
    ts = [Fraction(x) for x in ev["partition"]]  # type: ignore[attr-defined]
    g = [Fraction(x) for x in ev["g"]]  # type: ignore[attr-defined]
    d = [Fraction(x) for x in ev["d"]]  # type: ignore[attr-defined]
    assert ts[0] == 0 and all(a < b for a, b in zip(ts, ts[1:], strict=False))
    K = Fraction(str(ev["K"]))
    G, eps, acc, m, grid = [r[:] for r in Id], Fraction(0), Fraction(0), 24, Fraction(1, 2**90)
    step_cache: dict[Fraction, tuple[list[list[Fraction]], Fraction, int]] = {}
    for k, t in enumerate(ts):
        assert _norm_le(G, g[k] - eps)
        assert _fro_up(_mm(F2, G)) + nF2 * eps <= d[k]
        if k == len(ts) - 1:
            break
        h = ts[k + 1] - t
        if h not in step_cache:
            # e^{Fh} = (e^{F h/2^s})^{2^s}: a Taylor polynomial T of degree m for h/2^s (x <= 1)
            # with remainder rem, applied 2^s times
            s_ = 0
            while h * nu / 2**s_ > 1:
                s_ += 1
            hs = h / 2**s_
            x = hs * nu
            T, term = [r[:] for r in Id], [r[:] for r in Id]
            for j in range(1, m + 1):
                term = [[v * hs / j for v in r] for r in _mm(F, term)]
                T = [[T[i][c] + term[i][c] for c in range(n)] for i in range(n)]
            rem = x ** (m + 1) / math.factorial(m + 1) / (1 - x / (m + 2))
            step_cache[h] = (T, rem, 2**s_)
        T, rem, reps = step_cache[h]
        for _ in range(reps):
            Gn = _mm(T, G)
            G = [[Fraction(round(v / grid)) * grid for v in r] for r in Gn]
            # e^{Ft} - G = sum of the local errors (e^{F hs} - T) G_i + rounding_i, each carried
            # forward by some e^{F tau} with |e^{F tau}| <= K: eps = K * (sum of local errors),
            # with |G_i| <= |e^{F t_i}| + eps <= K + eps
            acc += rem * (K + eps) + n * grid  # rounding <= n grid / 2 in the Frobenius norm
            acc = Fraction(math.ceil(acc * 2**100), 2**100)
            eps = K * acc
        fac = K if h * nu > 2 else min(_exp_up(h * nu), K)
        piece = max(g[k], g[k + 1]) + h * h / 8 * fac * d[k]
        assert piece <= M, (k, piece, M)
    tail = ev["tail"]
    assert isinstance(tail, dict)
    pn = Fraction(tail["projector_norm"])
    Pi = ([[Fraction(0)] * n for _ in range(n)] if tail["projector"] is None
          else [[Fraction(v) for v in r] for r in tail["projector"]])
    zero = [[Fraction(0)] * n for _ in range(n)]
    assert _mm(F, Pi) == zero and _mm(Pi, F) == zero and _mm(Pi, Pi) == Pi
    if tail["projector"] is not None:
        assert _norm_le(Pi, pn)
    P = [[Fraction(v) for v in r] for r in tail["P"]]
    c_lo, c_hi = Fraction(tail["c_lo"]), Fraction(tail["c_hi"])
    Fh = [[F[i][j] - Pi[i][j] for j in range(n)] for i in range(n)]
    FhT = [list(r) for r in zip(*Fh, strict=True)]
    L1, L2 = _mm(FhT, P), _mm(P, Fh)
    assert [list(r) for r in zip(*P, strict=True)] == P
    assert _pd([[-(L1[i][j] + L2[i][j]) for j in range(n)] for i in range(n)])
    assert _pd([[P[i][j] - c_lo * Id[i][j] for j in range(n)] for i in range(n)])
    assert _pd([[c_hi * Id[i][j] - P[i][j] for j in range(n)] for i in range(n)])
    # K >= |Pi| + kappa |I - Pi|_2 (the remainder factor's bound of sup_u |e^{Fu}|)
    ImP = [[Id[i][j] - Pi[i][j] for j in range(n)] for i in range(n)]
    nImP = K - pn  # needs K - pn >= kappa |I - Pi|: (K - pn)^2 c_lo >= c_hi |I - Pi|^2
    assert nImP > 0
    c_ip = _sqrt_up(nImP * nImP * c_lo / c_hi)
    assert _norm_le(ImP, c_ip) or all(v == 0 for r in ImP for v in r)
    e = Fraction(tail["e"])
    assert _fro_up([[G[i][j] - Pi[i][j] for j in range(n)] for i in range(n)]) + eps <= e
    assert pn <= M and (M - pn) ** 2 * c_lo >= e * e * c_hi
    return True


def test_reference_verifier_rejects_a_too_small_M() -> None:
    chk = prove_exp_bound(PAPER_ACL, Fraction(1), Fraction(3, 2))
    with pytest.raises(AssertionError):
        _verify_evidence(PAPER_ACL, Fraction(1), SQRT2 - Fraction(1, 10**3), chk.evidence)


def test_reference_verifier_jordan() -> None:
    Acl = _q([[-1, 4], [0, -1]])
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.upper is not None
    assert _verify_evidence(Acl, Fraction(0), sup.upper, sup.evidence)


@st.composite
def _small_stable(draw: st.DrawFn) -> Matrix:
    """Upper triangular (eigenvalues on the diagonal, drawn < 0) times a unit lower similarity."""
    n = draw(st.integers(1, 3))
    U = [[Fraction(0)] * n for _ in range(n)]
    for i in range(n):
        U[i][i] = -draw(st.fractions(Fraction(1, 2), 3, max_denominator=4))
        for j in range(i + 1, n):
            U[i][j] = draw(st.fractions(-4, 4, max_denominator=2))
    L = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    Li = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    for i in range(1, n):
        L[i][0] = draw(st.fractions(-1, 1, max_denominator=2))
        Li[i][0] = -L[i][0]  # (I + l e_0^T)^{-1} = I - l e_0^T
    F = _mm(_mm(L, U), Li)
    return tuple(tuple(r) for r in F)


@settings(max_examples=examples(12))
@given(_small_stable())
def test_reference_verifier_accepts_the_evidence(Acl: Matrix) -> None:
    sup = enclose_exp_sup(Acl, Fraction(0))
    assert sup.upper is not None
    assert _verify_evidence(Acl, Fraction(0), sup.upper, sup.evidence)


def test_unbounded_witness_survives_precision_loss() -> None:
    # found by the certificate soak: closed-loop poles -3 +- 2i and a double -1/2 with
    # sigma = 1/2, so F = A + BK + sigma I has a non-semisimple 0 (|e^{Ft}| ~ t) next to fast
    # modes; doubling t toward |e^{Ft}| > 1e6 made e^{Ft} lose all precision (a non-finite
    # ball, then NaN in the SVD), which crashed certify check with a traceback
    from certify.check import run_check
    from certify.spec.reader import parse_plant_bytes

    doc = {"format": "certify/plant@1", "name": "double pole on the shifted axis",
           "A": [["0", "1", "0", "0"], ["0", "0", "1", "0"], ["0", "0", "0", "1"],
                 ["-4/3", "0", "-3/2", "1"]], "B": ["0", "0", "0", "1"],
           "K": ["-23/12", "-29/2", "-71/4", "-8"], "D": "1",
           "quantizer": {"mode": "input", "M": "2", "Delta": "1e-12", "type": "uniform"},
           "design": {"lambda": "200", "sigma": "1/2", "M_sigma": "25", "epsilon": "1/10",
                      "nu": "1/10", "mu0": "1", "tau": "1"},
           "initial": {"X0": ["2/3", "0", "2", "1/2"], "u0": "0"}}
    r = run_check(parse_plant_bytes(json.dumps(doc).encode(), "g.json"))
    eb = r.check("exp_bound")
    assert eb.verdict is Truth.FALSE and "not semisimple" in eb.detail


def test_estimate_of_an_overflowing_loop_is_infinite_not_a_crash() -> None:
    # the float powers of e^{Fh} overflow to inf - inf = nan for this Hurwitz (triangular) F:
    # the SVD of a nan matrix does not converge; the estimate says "unbounded" (inf) instead
    # (found by a campaign-style draw at n = 32; steering only, the proof decides)
    from certify.constants.expb_estimate import estimate_norm2, estimate_sup

    F = np.array([[-1.0, 1e300, -1e300], [0.0, -1.0, 1e300], [0.0, 0.0, -1.0]])
    with np.errstate(all="ignore"):
        assert estimate_sup(F) == (math.inf, math.inf)
    assert estimate_norm2(np.array([[math.nan, 0.0, 0.0]] * 3)) == math.inf
