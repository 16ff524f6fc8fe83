"""The checker's evidence for an induced 2-norm: an exact upper bound c with c^2 I - M^T M PSD,
and a rational vector v (|M v| / |v| is the lower bound), proved here before it is recorded.

Computed once per matrix by :func:`certify.constants.enclose.enclose_norms` from the same
refined eigenvectors as :func:`certify.numeric.norms.enclose_norm2`, at ``EVIDENCE_PREC`` bits
(the certificate writes at most 34 digits and the checker computes with ~330 bits).
"""

from __future__ import annotations

from fractions import Fraction

from flint import arb, arb_mat, ctx, fmpq_mat

from certify.checker.rational import isqrt_iv, iv
from certify.evidence import NormEvidence
from certify.numeric.balls import lower_q, round_decimal, upper_q
from certify.numeric.exact import qmat
from certify.numeric.norms import enclose_with_vector
from certify.numeric.psd import prove_pd, psd_exact
from certify.spec.plant import Matrix

__all__ = ["EVIDENCE_PREC", "prove_norm2"]

EVIDENCE_PREC = 256
_VEC_BITS = 300


def _gram_gap(M: fmpq_mat, c: Fraction) -> fmpq_mat:
    n = M.ncols()
    ident = fmpq_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])
    return ident * qmat(((c * c,),))[0, 0] - M.transpose() * M


def _upper_proved(M: fmpq_mat, c: Fraction) -> bool:
    gap = _gram_gap(M, c)
    with ctx.workprec(2 * EVIDENCE_PREC):
        if prove_pd(arb_mat(gap)):  # PD implies the checker's exact LDL^T succeeds
            return True
    return psd_exact(gap)


def _short_in(lo: Fraction, hi: Fraction) -> list[Fraction]:
    """Short decimals in [lo, hi] (an exact norm such as 2 is recorded as 2)."""
    mid = (lo + hi) / 2
    top = round_decimal(mid, 1, up=False)[2]  # floor(log10 mid), exactly (mid may be 1e399)
    out = []
    for k in range(1, 21):
        e = top - k + 1
        cand = Fraction(round(mid / Fraction(10) ** e)) * Fraction(10) ** e
        if lo <= cand <= hi:
            out.append(cand)
            break
    return out


def _vector(q: list[arb], M: fmpq_mat, c: Fraction) -> tuple[Fraction, ...]:
    mids = [_exact(x) for x in q]
    big = max(mids, key=abs)
    if big == 0:
        return (Fraction(1),) + (Fraction(0),) * (len(q) - 1)
    best = [Fraction(round(x / big * (1 << _VEC_BITS)), 1 << _VEC_BITS) for x in mids]
    c2 = qmat(((c * c,),))
    for k in range(12):  # an exact rational singular vector, when there is one
        vc = [Fraction(round(x * 10**k), 10**k) for x in best]
        if any(vc):
            vq = qmat(tuple((x,) for x in vc))
            mv = M * vq
            # |M v|^2 == c^2 |v|^2, exactly (fmpq: the sums of squares as 1 x 1 products)
            if mv.transpose() * mv == c2 * (vq.transpose() * vq):
                return tuple(vc)
    return tuple(best)


def _exact(x: arb) -> Fraction:
    return lower_q(x.mid())  # the midpoint of an Arb ball is an exact dyadic


def prove_norm2(A: Matrix) -> tuple[Fraction, NormEvidence]:
    """The evidence for |A|_2 and the lower end it proves (<= what the checker derives from it);
    its upper end is ``evidence.upper``."""
    n = len(A[0])
    if all(x == 0 for r in A for x in r):
        return Fraction(0), NormEvidence(Fraction(0), (Fraction(1),) + (Fraction(0),) * (n - 1))
    Mq = qmat(A)
    with ctx.workprec(EVIDENCE_PREC):
        b, q = enclose_with_vector(arb_mat(Mq))
        lo, hi = lower_q(b), upper_q(b)
    c = next((x for x in _short_in(lo, hi) if psd_exact(_gram_gap(Mq, x))), hi)
    while not _upper_proved(Mq, c):  # hi is an upper bound of |A|; rounding can only be the cause
        c += c / (1 << 200)
    v = _vector(q, Mq, c) if q is not None else (Fraction(1),) + (Fraction(0),) * (n - 1)
    mv = Mq * qmat(tuple((x,) for x in v))
    f2 = sum((Fraction(int(mv[i, 0].p), int(mv[i, 0].q)) ** 2 for i in range(mv.nrows())),
             Fraction(0))
    # the lower end exactly as the checker derives it from v (its own square root, rounded down)
    lower = isqrt_iv(iv(f2 / sum((x * x for x in v), Fraction(0))))[0]
    return min(lower, c), NormEvidence(c, v)
