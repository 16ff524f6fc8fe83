"""Property tests for M_sigma (eq. expABK): random stable (and semisimple-zero) closed loops.

Cases are built directly, never filtered: eigenvalues drawn in the left half-plane
(real, or complex pairs as real 2x2 blocks; optionally one semisimple 0), and a well-conditioned
rational similarity V = I + E with |E|_inf <= 1/2.  The reference is independent of flint and of
the producer's algorithm: e^{Ft} = V e^{Dt} V^{-1} in closed form, a dense float grid to locate
the maxima, then golden-section refinement in mpmath at 30 digits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import mpmath
import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from certify.constants.exp_bound import ExpSupKind, enclose_exp_sup, prove_exp_bound
from certify.numeric.truth import Truth
from certify.strategies.linalg import inverse, matmul
from tests.reference.profile import examples

Matrix = tuple[tuple[Fraction, ...], ...]
Block = tuple[Fraction, Fraction]  # (a, b): eigenvalue a (b = 0) or the pair a +- i b


@dataclass(frozen=True)
class Case:
    Acl: Matrix
    sigma: Fraction
    V: list[list[Fraction]]
    Vinv: list[list[Fraction]]
    blocks: list[Block]


def _block_diag(blocks: list[Block], n: int) -> list[list[Fraction]]:
    D = [[Fraction(0)] * n for _ in range(n)]
    i = 0
    for a, b in blocks:
        D[i][i] = a
        if b != 0:
            D[i + 1][i + 1] = a
            D[i][i + 1], D[i + 1][i] = b, -b
            i += 2
        else:
            i += 1
    return D


_rate = st.fractions(min_value=Fraction(1, 2), max_value=3, max_denominator=8)
_freq = st.fractions(min_value=Fraction(1, 4), max_value=3, max_denominator=8)


@st.composite
def cases(draw: st.DrawFn) -> Case:
    n = draw(st.integers(1, 6))
    blocks: list[Block] = []
    size = 0
    if draw(st.booleans()):
        blocks.append((Fraction(0), Fraction(0)))  # a semisimple zero eigenvalue: asymptotic
        size = 1
    while size < n:
        if n - size >= 2 and draw(st.booleans()):
            blocks.append((-draw(_rate), draw(_freq)))
            size += 2
        else:
            blocks.append((-draw(_rate), Fraction(0)))
            size += 1
    bound = Fraction(1, 2 * n)  # row sums of |E| < 1/2: V = I + E is well conditioned
    E = [[draw(st.fractions(min_value=-bound, max_value=bound, max_denominator=8 * n))
          for _ in range(n)] for _ in range(n)]
    V = [[E[i][j] + (1 if i == j else 0) for j in range(n)] for i in range(n)]
    Vinv = inverse(V)
    F = matmul(matmul(V, _block_diag(blocks, n)), Vinv)
    sigma = draw(st.sampled_from([Fraction(0), Fraction(1, 4)]))
    Acl = tuple(tuple(F[i][j] - (sigma if i == j else 0) for j in range(n)) for i in range(n))
    return Case(Acl, sigma, V, Vinv, blocks)


def _expD(blocks: list[Block], n: int, t: np.ndarray) -> np.ndarray:
    out = np.zeros((t.size, n, n))
    i = 0
    for a, b in blocks:
        ea = np.exp(float(a) * t)
        if b != 0:
            c, s = np.cos(float(b) * t), np.sin(float(b) * t)
            out[:, i, i], out[:, i, i + 1] = ea * c, ea * s
            out[:, i + 1, i], out[:, i + 1, i + 1] = -ea * s, ea * c
            i += 2
        else:
            out[:, i, i] = ea
            i += 1
    return out


def _mp_value(c: Case, t: mpmath.mpf) -> mpmath.mpf:
    n = len(c.V)
    D = mpmath.zeros(n, n)
    i = 0
    for a, b in c.blocks:
        ea = mpmath.exp(mpmath.mpf(a.numerator) / a.denominator * t)
        if b != 0:
            w = mpmath.mpf(b.numerator) / b.denominator * t
            D[i, i], D[i, i + 1] = ea * mpmath.cos(w), ea * mpmath.sin(w)
            D[i + 1, i], D[i + 1, i + 1] = -ea * mpmath.sin(w), ea * mpmath.cos(w)
            i += 2
        else:
            D[i, i] = ea
            i += 1
    return _mp_norm(_mp(c.V) * D * _mp(c.Vinv))


def _mp(X: list[list[Fraction]]) -> mpmath.matrix:
    return mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in r] for r in X])


def _mp_norm(X: mpmath.matrix) -> mpmath.mpf:
    s = mpmath.svd_r(X, compute_uv=False)
    return max(s[i] for i in range(len(s)))


def reference_sup(c: Case) -> mpmath.mpf:
    """sup_t |V e^{Dt} V^{-1}| (30 digits): float grid to locate, mpmath golden section."""
    n = len(c.V)
    Vf = np.array([[float(x) for x in r] for r in c.V])
    Vif = np.array([[float(x) for x in r] for r in c.Vinv])
    kappa = float(np.linalg.norm(Vf, 2) * np.linalg.norm(Vif, 2))
    decay = min((-float(a) for a, _ in c.blocks if a != 0), default=1.0)
    speed = kappa * max(abs(float(a)) + abs(float(b)) for a, b in c.blocks) + 1e-9
    T = (math.log(kappa) + 32) / decay  # kappa e^{-decay T} < 1e-13: the stable part is gone
    N = min(40000, int(T * speed / 0.01) + 1)
    ts = np.linspace(0.0, T, N + 1)
    G = Vf @ _expD(c.blocks, n, ts) @ Vif
    vals = np.linalg.norm(G, 2, axis=(1, 2))
    best = mpmath.mpf(1)
    zero = [k for k, (a, _) in enumerate(c.blocks) if a == 0]
    if zero:  # the limit Pi = V e_0 e_0^T V^{-1} (the zero block comes first)
        Pi = _mp(c.V)[:, 0] * _mp(c.Vinv)[0, :]
        best = max(best, _mp_norm(Pi))
    peaks = [k for k in range(1, N) if vals[k] >= vals[k - 1] and vals[k] >= vals[k + 1]]
    for k in sorted(peaks, key=lambda k: -vals[k])[:3]:
        lo, hi = mpmath.mpf(ts[k - 1]), mpmath.mpf(ts[k + 1])
        g = (mpmath.sqrt(5) - 1) / 2
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        fa, fb = _mp_value(c, a), _mp_value(c, b)
        for _ in range(70):
            if fa > fb:
                hi, b, fb = b, a, fa
                a = hi - g * (hi - lo)
                fa = _mp_value(c, a)
            else:
                lo, a, fa = a, b, fb
                b = lo + g * (hi - lo)
                fb = _mp_value(c, b)
        best = max(best, fa, fb)
    return best


_jordan_like = Case(
    ((Fraction(-1), Fraction(1)), (Fraction(0), Fraction(-2))), Fraction(1),
    [[Fraction(1), Fraction(1)], [Fraction(0), Fraction(-1)]],
    [[Fraction(1), Fraction(1)], [Fraction(0), Fraction(-1)]],
    [(Fraction(0), Fraction(0)), (Fraction(-1), Fraction(0))],
)  # the paper's A+BK with sigma = 1: F = V diag(0, -1) V^{-1}, S = sqrt(2) as t -> inf


@settings(max_examples=examples(30))
@given(cases())
@example(_jordan_like)
def test_enclosure_contains_reference_and_is_tight(c: Case) -> None:
    sup = enclose_exp_sup(c.Acl, c.sigma)
    assert sup.kind in (ExpSupKind.ATTAINED, ExpSupKind.ASYMPTOTIC), sup.reason
    assert sup.upper is not None
    with mpmath.workdps(30):
        ref = reference_sup(c)
        R = Fraction(mpmath.nstr(ref, 28, min_fixed=-40, max_fixed=40))
    # the reference is accurate to ~1e-20 relative (float grid + 70 golden steps, 30 digits)
    slack = R * Fraction(1, 10**15)
    assert sup.lower <= R + slack, (float(sup.lower), float(R))
    assert sup.upper >= R - slack, (float(sup.upper), float(R))
    # the requested tolerance is 1e-7; 1e-6 is the product requirement
    assert sup.upper <= R * (1 + Fraction(1, 10**6)), (float(sup.upper), float(R))


@settings(max_examples=examples(10))
@given(cases())
def test_prove_exp_bound_agrees_with_the_enclosure(c: Case) -> None:
    sup = enclose_exp_sup(c.Acl, c.sigma)
    assert sup.upper is not None
    assert prove_exp_bound(c.Acl, c.sigma, sup.upper).truth is Truth.TRUE
    below = sup.lower * (1 - Fraction(1, 10**6))
    chk = prove_exp_bound(c.Acl, c.sigma, below)
    assert chk.truth is Truth.FALSE
    assert chk.margin_upper is not None and chk.margin_upper < 0


@settings(max_examples=examples(10))
@given(cases())
@example(_jordan_like)
def test_checker_partition_is_sound_against_the_reference(c: Case) -> None:
    # the independent checker's chord test (long steps, K-propagated errors, P-norm tail):
    # the generator's partition for M = S (1 + 1e-8) is accepted, and the same evidence never
    # proves a bound below the mpmath reference S (the plant's closed form)
    from certify.checker.expbound import proved
    from certify.constants.expb_checkable import partition_proof, rational_matrix
    from certify.constants.expb_spectrum import shifted

    sup = enclose_exp_sup(c.Acl, c.sigma)
    if sup.tail is None or sup.horizon is None or sup.upper is None:
        return  # dissipative or oscillatory: no partition (decided exactly elsewhere)
    with mpmath.workdps(30):
        R = Fraction(mpmath.nstr(reference_sup(c), 28, min_fixed=-40, max_fixed=40))
    F = shifted(c.Acl, c.sigma)
    M = sup.upper * (1 + Fraction(1, 10**8))
    proof = partition_proof(F, sup.tail, M)
    assert proof is not None
    ev = {"Pi": [list(r) for r in proof.Pi], "P": [list(r) for r in proof.P],
          "pi_norm": proof.pi_norm, "c_lo": proof.c_lo, "c_hi": proof.c_hi,
          "segments": list(proof.segments)}
    G = rational_matrix(F)
    assert proved(G, M, ev)
    # the reference is accurate to ~1e-20 relative: 1e-12 below it is false by a wide margin
    assert not proved(G, R * (1 - Fraction(1, 10**12)), ev)
