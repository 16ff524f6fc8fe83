"""Eq. expABK with semisimple nonzero imaginary-axis eigenvalues: a valid (usually loose)
Lyapunov bound.  Part of certify.constants.exp_bound."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from flint import arb_mat, fmpq, fmpq_mat, fmpq_poly
from numpy.typing import NDArray

from certify.constants._expb_float import _float
from certify.constants._expb_spectrum import _columns, _ident, _nullspace, _poly_at, _q
from certify.constants._expb_sweep import _dyadic, _mat_str, _prove_pd, _up
from certify.numeric.balls import ball
from certify.numeric.float_lyap import estimate_lyapunov

FloatMat = NDArray[np.float64]


def _oscillatory_bound(F: fmpq_mat) -> tuple[Fraction, dict[str, object]] | None:
    """sup_t |e^{Ft}| <= sqrt(c_hi/c_lo) from a rational P > 0 with F^T P + P F <= 0 (loose).

    With the exact spectral splitting W^{-1} F W = diag(Acc, Ass) (Acc: the imaginary-axis
    eigenvalues, semisimple; Ass Hurwitz), P = W^{-T} diag(Pcc, Pss) W^{-1} where
    Acc^T Pcc + Pcc Acc = 0 exactly and Ass^T Pss + Pss Ass < 0.
    """
    n = F.nrows()
    m = F.minpoly()
    x = fmpq_poly([0, 1])
    k = 0
    while _q(m.coeffs()[k]) == 0:
        k += 1
    m1 = m
    for _ in range(k):
        m1 = m1 // x
    h = m1.gcd(fmpq_poly([c * (-1) ** i for i, c in enumerate(m1.coeffs())]))
    center, rest = h * x**k, m1 // h
    g, _, b = center.xgcd(rest)
    Pc = _poly_at(b, F) * _poly_at(rest, F) * (1 / g.coeffs()[0])
    Ps = _ident(n) - Pc
    cc, cs = _columns(Pc), _columns(Ps)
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
    basis = _nullspace(L)
    lam, V = np.linalg.eig(_float(Acc))
    Vi = np.linalg.inv(V)
    P0 = np.real(Vi.conj().T @ Vi)
    Nf = np.array([[float(_q(v[r])) for v in basis] for r in range(len(idx))])
    target = np.array([P0[i, j] for i, j in idx])
    coef, *_ = np.linalg.lstsq(Nf, target, rcond=None)
    vec = [sum((fmpq(*_dyadic(float(a), 40).as_integer_ratio()) * v[r]
                for a, v in zip(coef, basis, strict=True)), fmpq(0)) for r in range(len(idx))]
    Pcc = fmpq_mat(c, c)
    for (i, j), val in zip(idx, vec, strict=True):
        Pcc[i, j] = Pcc[j, i] = val
    blocks = [Pcc]
    if n > c:
        Pf = estimate_lyapunov(_float(Ass).T, -np.eye(n - c))
        Pss = fmpq_mat(n - c, n - c, [fmpq(*_dyadic(float(v), 40).as_integer_ratio())
                                      for v in ((Pf + Pf.T) / 2).ravel()])
        if not _prove_pd(arb_mat(-(Ass.transpose() * Pss + Pss * Ass))):
            return None
        blocks.append(Pss)
    D = fmpq_mat(n, n)
    off = 0
    for Bk in blocks:
        if not _prove_pd(arb_mat(Bk)):
            return None
        for i in range(Bk.nrows()):
            for j in range(Bk.nrows()):
                D[off + i, off + j] = Bk[i, j]
        off += Bk.nrows()
    P = Winv.transpose() * D * Winv
    ev = np.linalg.eigvalsh(_float(P))
    c_lo, c_hi = _dyadic(float(ev[0]) * (1 - 1e-9), 80), _dyadic(float(ev[-1]) * (1 + 1e-9), 80)
    lo, hi = fmpq(c_lo.numerator, c_lo.denominator), fmpq(c_hi.numerator, c_hi.denominator)
    if not (c_lo > 0 and _prove_pd(arb_mat(P - _ident(n) * lo))
            and _prove_pd(arb_mat(_ident(n) * hi - P))):
        return None
    bound = _up((ball(c_hi) / ball(c_lo)).sqrt())
    return bound, {"W": _mat_str(W), "Pcc": _mat_str(Pcc), "P": _mat_str(P),
                   "Pss": _mat_str(blocks[1]) if n > c else None,
                   "c_lo": str(c_lo), "c_hi": str(c_hi), "bound": str(bound)}


# ---------------------------------------------------------------- public API
