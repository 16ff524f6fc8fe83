"""Lyapunov evidence for eq. (expABK): the tail certificate of F - Pi (projector + P), the
one-P bound for semisimple imaginary-axis spectra, and the dissipative case."""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
from flint import arb, arb_mat, fmpq, fmpq_mat, fmpq_poly

from certify.constants.expb_numbers import (
    FloatMat,
    dyadic,
    float_matrix,
    frac,
    identity,
    mat_str,
    short_up,
)
from certify.constants.expb_spectrum import nullspace, pivot_columns, poly_at
from certify.numeric.balls import ball
from certify.numeric.float_lyap import estimate_lyapunov
from certify.numeric.norms import enclose_norm2
from certify.numeric.psd import prove_pd, psd_exact
from certify.record import Record

__all__ = ["Tail", "prove_tail", "oscillatory_bound", "dissipative", "estimate_plain_lyapunov",
           "estimate_balanced_lyapunov"]


def dissipative(F: fmpq_mat) -> bool:
    """-(F + F^T) is PSD exactly: |e^{Ft}| <= 1 for all t >= 0."""
    return psd_exact(-(F + F.transpose()))


def _positive(Pf: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    Pf = (Pf + Pf.T) / 2
    w = np.linalg.eigvalsh(Pf)
    if not (np.all(np.isfinite(w)) and w[0] > 0):
        return None
    return Pf, w


def estimate_plain_lyapunov(Gh: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """P with Gh^T P + P Gh = -I (float guess)."""
    try:
        with warnings.catch_warnings():  # a float guess only
            warnings.simplefilter("ignore", RuntimeWarning)
            return _positive(estimate_lyapunov(Gh.T, -np.eye(len(Gh))))
    except (np.linalg.LinAlgError, ValueError):
        return None


def estimate_balanced_lyapunov(Gh: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """P = Re(V^-H D V^-1) from the eigenvectors V of Gh and a positive diagonal D chosen by a
    coordinate search to make sqrt(cond P) small: Gh^T P + P Gh = Re(V^-H 2 Re(Lambda) D V^-1)
    <= 0.  With -I the slowest mode dominates P (kappa ~ 1/sqrt(decay)), which pushes the
    checker's tail test far out (e.g. t ~ 1500 instead of ~ 200).  A float guess only: a
    defective or ill-conditioned Gh just gives None or a poor P, and the checker's test
    decides."""
    n = len(Gh)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            _, V = np.linalg.eig(Gh)
            V = V / np.linalg.norm(V, axis=0)
            if not np.isfinite(np.linalg.cond(V)) or np.linalg.cond(V) > 1e8:
                return None
            Vi = np.linalg.inv(V)
    except np.linalg.LinAlgError:
        return None

    def cond(ld: np.ndarray) -> float:
        p = _positive((Vi.conj().T @ np.diag(np.exp(ld)) @ Vi).real)
        return math.inf if p is None else float(p[1][-1] / p[1][0])

    ld, step = np.zeros(n), 1.0
    best = cond(ld)
    while step > 1e-3 and math.isfinite(best):
        trials = [(cond(t), t) for i in range(n) for s in (step, -step)
                  for t in [ld + s * np.eye(n)[i]]]
        c, t = min(trials, key=lambda x: x[0])
        if c < best:
            best, ld = c, t
        else:
            step /= 2
    return _positive((Vi.conj().T @ np.diag(np.exp(ld)) @ Vi).real)


class Tail(Record):
    Pi: arb_mat
    Pi_q: fmpq_mat
    pi_up: Fraction  # >= |Pi|_2
    kappa: arb  # exact point >= sqrt(c_hi / c_lo)
    evidence: dict[str, object]
    P_q: fmpq_mat  # -(Fh^T P + P Fh) > 0, c_lo I < P < c_hi I (Fh = F - Pi)
    c_lo: Fraction
    c_hi: Fraction


def prove_tail(F: fmpq_mat, Pi: fmpq_mat, infl: Fraction) -> Tail | None:
    """A rational Lyapunov certificate for Fh = F - Pi, checked by ball Cholesky.  Float guesses,
    the smaller sqrt(c_hi / c_lo) first (it lets the tail test pass earlier): the balanced P
    (eigenvectors) and the plain one (Fh^T P + P Fh = -I)."""
    Fhf = float_matrix(F - Pi)
    cands = [c for c in (estimate_balanced_lyapunov(Fhf), estimate_plain_lyapunov(Fhf))
             if c is not None]
    for Pf, ev in sorted(cands, key=lambda c: float(c[1][-1] / c[1][0])):
        tail = _certified_tail(F, Pi, Pf / ev[-1], float(ev[0] / ev[-1]), infl)
        if tail is not None:
            return tail
    return None


def _certified_tail(F: fmpq_mat, Pi: fmpq_mat, Pf: FloatMat, lo: float,
                    infl: Fraction) -> Tail | None:
    """Pf (float, largest eigenvalue 1, smallest lo) rounded to dyadics and proved."""
    n = F.nrows()
    Fh = F - Pi
    hi = 1.0
    for bits in (40, 64):
        Pq = fmpq_mat(n, n, [fmpq(*dyadic(x, bits).as_integer_ratio()) for x in Pf.ravel()])
        Pq = (Pq + Pq.transpose()) * fmpq(1, 2)
        c_lo = dyadic(lo * (1 - 2.0**-10), bits + 10)
        c_hi = dyadic(hi * (1 + 2.0**-10), 20)
        cl, ch = fmpq(c_lo.numerator, c_lo.denominator), fmpq(c_hi.numerator, c_hi.denominator)
        lyap = -(Fh.transpose() * Pq + Pq * Fh)
        if c_lo > 0 and all(prove_pd(arb_mat(M)) for M in
                            (lyap, Pq - identity(n) * cl, identity(n) * ch - Pq)):
            Pi_a = arb_mat(Pi)
            pi_up = Fraction(0) if Pi == fmpq_mat(n, n) else short_up(enclose_norm2(Pi_a), infl)
            kappa = arb((ball(c_hi) / ball(c_lo)).sqrt().upper())
            ev_tail: dict[str, object] = {
                "projector": None if pi_up == 0 else mat_str(Pi),
                "projector_norm": str(pi_up),
                "P": mat_str(Pq), "c_lo": str(c_lo), "c_hi": str(c_hi),
            }
            return Tail(Pi_a, Pi, pi_up, kappa, ev_tail, Pq, c_lo, c_hi)
    return None


def oscillatory_bound(F: fmpq_mat) -> tuple[Fraction, dict[str, object]] | None:
    """sup_t |e^{Ft}| <= sqrt(c_hi/c_lo) from a rational P > 0 with F^T P + P F <= 0 (loose).

    With the exact spectral splitting W^{-1} F W = diag(Acc, Ass) (Acc: the imaginary-axis
    eigenvalues, semisimple; Ass Hurwitz), P = W^{-T} diag(Pcc, Pss) W^{-1} where
    Acc^T Pcc + Pcc Acc = 0 exactly and Ass^T Pss + Pss Ass < 0.
    """
    n = F.nrows()
    m = F.minpoly()
    x = fmpq_poly([0, 1])
    k = 0
    while frac(m.coeffs()[k]) == 0:
        k += 1
    m1 = m
    for _ in range(k):
        m1 = m1 // x
    h = m1.gcd(fmpq_poly([c * (-1) ** i for i, c in enumerate(m1.coeffs())]))
    center, rest = h * x**k, m1 // h
    g, _, b = center.xgcd(rest)
    Pc = poly_at(b, F) * poly_at(rest, F) * (1 / g.coeffs()[0])
    Ps = identity(n) - Pc
    cc, cs = pivot_columns(Pc), pivot_columns(Ps)
    c = len(cc)
    if c + len(cs) != n:
        return None
    W = fmpq_mat(n, n, [(Pc[i, cc[j]] if j < c else Ps[i, cs[j - c]])
                        for i in range(n) for j in range(n)])
    Winv = W.inv()
    Ab = Winv * F * W
    Acc = fmpq_mat(c, c, [Ab[i, j] for i in range(c) for j in range(c)])
    Ass = fmpq_mat(n - c, n - c, [Ab[i, j] for i in range(c, n) for j in range(c, n)])
    # the symmetric Pcc with Acc^T Pcc + Pcc Acc = 0: an exact rational subspace
    idx = [(i, j) for i in range(c) for j in range(i, c)]
    L = fmpq_mat(c * c, len(idx))
    for col, (i, j) in enumerate(idx):
        E = fmpq_mat(c, c)
        E[i, j] = E[j, i] = 1
        Z = Acc.transpose() * E + E * Acc
        for r in range(c * c):
            L[r, col] = Z[r // c, r % c]
    basis = nullspace(L)
    lam, V = np.linalg.eig(float_matrix(Acc))
    Vi = np.linalg.inv(V)
    P0 = np.real(Vi.conj().T @ Vi)
    Nf = np.array([[float(frac(v[r])) for v in basis] for r in range(len(idx))])
    target = np.array([P0[i, j] for i, j in idx])
    coef, *_ = np.linalg.lstsq(Nf, target, rcond=None)
    vec = [sum((fmpq(*dyadic(float(a), 40).as_integer_ratio()) * v[r]
                for a, v in zip(coef, basis, strict=True)), fmpq(0)) for r in range(len(idx))]
    Pcc = fmpq_mat(c, c)
    for (i, j), val in zip(idx, vec, strict=True):
        Pcc[i, j] = Pcc[j, i] = val
    blocks = [Pcc]
    if n > c:
        Pf = estimate_lyapunov(float_matrix(Ass).T, -np.eye(n - c))
        Pss = fmpq_mat(n - c, n - c, [fmpq(*dyadic(float(v), 40).as_integer_ratio())
                                      for v in ((Pf + Pf.T) / 2).ravel()])
        if not prove_pd(arb_mat(-(Ass.transpose() * Pss + Pss * Ass))):
            return None
        blocks.append(Pss)
    D = fmpq_mat(n, n)
    off = 0
    for Bk in blocks:
        if not prove_pd(arb_mat(Bk)):
            return None
        for i in range(Bk.nrows()):
            for j in range(Bk.nrows()):
                D[off + i, off + j] = Bk[i, j]
        off += Bk.nrows()
    P = Winv.transpose() * D * Winv
    ev = np.linalg.eigvalsh(float_matrix(P))
    c_lo, c_hi = dyadic(float(ev[0]) * (1 - 1e-9), 80), dyadic(float(ev[-1]) * (1 + 1e-9), 80)
    lo, hi = fmpq(c_lo.numerator, c_lo.denominator), fmpq(c_hi.numerator, c_hi.denominator)
    if not (c_lo > 0 and prove_pd(arb_mat(P - identity(n) * lo))
            and prove_pd(arb_mat(identity(n) * hi - P))):
        return None
    bound = short_up((ball(c_hi) / ball(c_lo)).sqrt())
    return bound, {"W": mat_str(W), "Pcc": mat_str(Pcc), "P": mat_str(P),
                   "Pss": mat_str(blocks[1]) if n > c else None,
                   "c_lo": str(c_lo), "c_hi": str(c_hi), "bound": str(bound)}
