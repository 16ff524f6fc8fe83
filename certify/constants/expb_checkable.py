"""Eq. (expABK) evidence in the independent checker's form, produced by the deciding step.

:func:`certify.constants.exp_bound.prove_exp_bound` decides with its own sweep
(proofs/exp-bound-evidence.md); this module turns that decision into what
:mod:`certify.checker.expbound` re-checks, and runs the checker's own test on it before the
decision may stand (as :mod:`certify.constants.expb_mirror`: the same integer algorithm on
python-flint's exact matrices, whose answer is the checker's).  Nothing here can make a claim
true: a proposal that the checker's test rejects is dropped, and the caller then leaves the
hypothesis undecided.

* S <= bound: a partition of [0, T] for the checker's chord test plus the sweep's
  Lyapunov tail (sized in floats, then proved by ``expbound.proved``), one Lyapunov matrix
  for all t (imaginary-axis spectra), or the exact dissipative test.
* S >= value: a rational time t and vector v (``expbound.refuted``).
* S = inf exactly: a Jordan chain p(G)^2 v = 0 != p(G) v at a simple imaginary-axis root pair.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from flint import fmpq, fmpq_mat, fmpq_poly

from certify.checker.exact import Mat
from certify.constants import expb_mirror as checker_test
from certify.constants.expb_lyapunov import (
    Tail,
    estimate_balanced_lyapunov,
    estimate_plain_lyapunov,
)
from certify.constants.expb_numbers import frac
from certify.constants.expb_spectrum import nullspace
from certify.evidence import JordanChain, LyapunovProof, PartitionProof, Witness
from certify.numeric.float_expm import estimate_expm
from certify.numeric.norm_evidence import prove_norm2

__all__ = ["MAX_PIECES", "rational_matrix", "jordan_chain", "witness", "partition_proof",
           "lyapunov_proof"]

#: most pieces of a partition the generator sizes (the checker accepts up to 10^6 per segment)
MAX_PIECES = 20000


def rational_matrix(F: fmpq_mat) -> Mat:
    return [[frac(F[i, j]) for j in range(F.ncols())] for i in range(F.nrows())]


def _tuple(m: Mat) -> tuple[tuple[Fraction, ...], ...]:
    return tuple(tuple(r) for r in m)


def _chain(N: fmpq_mat) -> tuple[Fraction, ...] | None:
    """An integer v with N^2 v = 0 and N v != 0, or None."""
    n = N.nrows()
    for b in nullspace(N * N):
        col = fmpq_mat(n, 1, b)
        if (N * col).entries() != [0] * n:
            den = 1
            for x in b:
                den = den * int(x.q) // math.gcd(den, int(x.q))
            return tuple(Fraction(int(x.p) * den // int(x.q)) for x in b)
    return None


def jordan_chain(F: fmpq_mat) -> JordanChain | None:
    """A Jordan chain of length 2 at 0 or at a root pair +-i sqrt(c), c > 0 rational."""
    m = F.minpoly()
    n = F.nrows()
    ident = fmpq_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])
    for f, e in m.factor()[1]:
        p = fmpq_poly(f)
        c = [frac(x) for x in p.coeffs()]  # lowest degree first
        if e < 2:
            continue
        if len(c) == 2 and c[0] == 0:
            v = _chain(F)
            if v is not None:
                return JordanChain(None, v)
        if len(c) == 3 and c[1] == 0 and c[0] * c[2] > 0:
            q = c[0] / c[2]
            v = _chain(F * F + ident * fmpq(q.numerator, q.denominator))
            if v is not None:
                return JordanChain(q, v)
    return None


def witness(G: Mat, t: Fraction, v: tuple[Fraction, ...], value: Fraction) -> Witness | None:
    """|e^{Gt} v| >= w |v| for the largest w in value (1 - 10^-k) the checker's test proves."""
    if not any(v) or value <= 0:
        return None
    for rel in (Fraction(0), Fraction(1, 10**15), Fraction(1, 10**12), Fraction(1, 10**9),
                Fraction(1, 10**6), Fraction(1, 10**3)):
        w = value * (1 - rel)
        if checker_test.refuted(G, w, t, list(v), strict=False):
            return Witness(t, v, w)
    return None


def _fnorm(m: np.ndarray) -> float:
    """Float value of the checker's 2-norm bound min(Frobenius, sqrt(|m|_1 |m|_inf))."""
    hold = math.sqrt(np.abs(m).sum(axis=1).max() * np.abs(m).sum(axis=0).max())
    return min(float(np.linalg.norm(m)), hold)


def _sizing(G: Mat, M: Fraction, proof: PartitionProof, safety: float,
            budget: int) -> list[int] | None:
    """Float sizing of the checker's test (expbound.proved): the step exponents j (h = 2^-j,
    j < 0 allowed) up to the first t_k where a tail test passes (the 2-norm one at any t_k, the
    P-norm one as the end of the partition), or None when ``budget`` pieces do not reach it."""
    n = len(G)
    Gf = np.array([[float(x) for x in r] for r in G])
    Pif = np.array([[float(x) for x in r] for r in proof.Pi])
    Pf = np.array([[float(x) for x in r] for r in proof.P])
    # sizing for min(M, 2^64) is safe for a larger M (a smaller bound is harder to prove) and
    # keeps binary64 finite for a huge user M_sigma (the checker's test uses the exact M)
    Mf = float(min(M, Fraction(1 << 64)))
    g = float(checker_test.norm_bound(G)) * (1 + 1e-12)
    kappa = math.sqrt(float(proof.c_hi / proof.c_lo)) * (1 + 1e-12)
    pin, E, G2 = float(proof.pi_norm), np.eye(n), Gf @ Gf
    K = (pin + kappa * _fnorm(np.eye(n) - Pif)) * (1 + 1e-9)
    # the tail tests ask for a little room below M - |Pi| (the checker adds its radius)
    room = (Mf - pin) * (1 - 1 / 32)
    p_goal = float(proof.c_lo) * room * room * (1 - 1e-6)
    jmin = -8 + (math.ceil(math.log2(g)) if g > 0 else -56)  # |G h| <= 2^8
    j, hs = jmin, list[int]()
    cache: dict[int, np.ndarray] = {}
    for _ in range(budget):
        D = E - Pif
        if pin + kappa * _fnorm(D) * (1 + 1e-9) + 1e-15 < Mf - (Mf - pin) / 32 \
                or np.linalg.eigvalsh(D.T @ Pf @ D)[-1] < p_goal:
            return hs
        j, e_now, gn = max(j - 1, jmin), float(np.linalg.norm(E, 2)), _fnorm(G2 @ E)
        while True:
            h = 2.0**-j
            ku = K if g * h > 64 else min(K, math.exp(g * h))
            m = (Mf - h * h / 8 * ku * gn * (1 + 1e-9)) * (1 - safety)
            if j not in cache:
                cache[j] = estimate_expm(Gf * h)
            En = cache[j] @ E
            if e_now <= m and np.all(np.isfinite(En)) and float(np.linalg.norm(En, 2)) <= m:
                break
            j += 1
            if j >= 60:
                return None
        E = En
        hs.append(j)
    return None


def _segments(hs: list[int]) -> tuple[tuple[Fraction, int], ...]:
    segs: list[list[int]] = []
    for j in hs:
        if segs and segs[-1][0] == j:
            segs[-1][1] += 1
        else:
            segs.append([j, 1])
    return tuple((Fraction(2) ** -j, c) for j, c in segs)


def partition_proof(F: fmpq_mat, tail: Tail, M: Fraction, budget: int = MAX_PIECES,
                    memo: dict[object, object] | None = None) -> PartitionProof | None:
    """A partition proof of S <= M accepted by the checker's test, or None.

    The chord test's remainder |G^2 E| decays with e^{Ft} - Pi, so the pieces grow like
    log(1 / (M - S)) in every case (S attained or only approached as t -> oo): no estimate
    of S or of the horizon is needed to size them or to give up early.
    ``memo`` (one run's, for this F): the tail proposal and the checker's answers already
    computed, keyed by their exact inputs.
    """
    memo = {} if memo is None else memo
    G = rational_matrix(F)
    Gt = _tuple(G)  # in the keys too: a memo shared by mistake cannot answer for another F
    key = ("checker_tail", Gt, _tuple(rational_matrix(tail.Pi_q)))
    if key not in memo:
        memo[key] = _checker_tail(F, tail.Pi_q)
    base = memo[key]
    if not isinstance(base, PartitionProof):
        return None
    for safety in (1e-9, 1e-6):
        hs = _sizing(G, M, base, safety, budget)
        if hs is None:
            continue
        proof = PartitionProof(base.Pi, base.pi_norm, base.P, base.c_lo, base.c_hi,
                               _segments(hs))
        answer = ("proved", Gt, M, proof)  # the same evidence: the same answer
        if answer not in memo:
            memo[answer] = checker_test.proved(G, M, _as_checker(proof))
        if memo[answer]:
            return proof
    return None


def _checker_tail(F: fmpq_mat, Pi: fmpq_mat) -> PartitionProof | None:
    """The tail part of a partition proof, tight for the checker: a Lyapunov P of F - Pi scaled
    to c_hi ~ 1 with c_lo within 1e-9 of its smallest eigenvalue (the sweep's own P has 2^-10
    of slack, too much for the checker's tail test near the supremum), and |Pi| <= pi_norm from
    the norm evidence.  Only a proposal: the checker's test (run by the caller) decides."""
    n = F.nrows()
    Piq = _tuple(rational_matrix(Pi))
    Gh = np.array([[float(x) for x in r] for r in rational_matrix(F - Pi)])
    cands = [c for c in (estimate_balanced_lyapunov(Gh), estimate_plain_lyapunov(Gh))
             if c is not None]
    if not cands:
        return None
    Pf, w = min(cands, key=lambda c: float(c[1][-1] / c[1][0]))  # the smallest kappa
    Pf = Pf / w[-1]
    P = tuple(tuple(_dyadic(float(Pf[min(i, j), max(i, j)]), 60) for j in range(n))
              for i in range(n))
    pn = Fraction(0) if not any(x for r in Piq for x in r) else prove_norm2(Piq)[1].upper
    return PartitionProof(Piq, pn, P, _dyadic(float(w[0] / w[-1]) * (1 - 1e-9), 80),
                          _dyadic(1 + 1e-9, 40), ())


def _dyadic(x: float, bits: int) -> Fraction:
    return Fraction(round(Fraction(x) * (1 << bits)), 1 << bits)


def _as_checker(p: PartitionProof) -> dict[str, object]:
    return {"Pi": [list(r) for r in p.Pi], "P": [list(r) for r in p.P], "pi_norm": p.pi_norm,
            "c_lo": p.c_lo, "c_hi": p.c_hi, "segments": list(p.segments)}


def lyapunov_proof(F: fmpq_mat, osc: dict[str, object]) -> tuple[LyapunovProof, Fraction] | None:
    """The sweep's one-P bound for all t (imaginary-axis spectra) as the checker's evidence."""
    P = tuple(tuple(Fraction(str(x)) for x in r) for r in osc["P"])  # type: ignore[attr-defined]
    c_lo, c_hi, bound = (Fraction(str(osc[k])) for k in ("c_lo", "c_hi", "bound"))
    if not checker_test.lyapunov(rational_matrix(F), [list(r) for r in P], c_lo, c_hi, bound):
        return None
    return LyapunovProof(P, c_lo, c_hi), bound
