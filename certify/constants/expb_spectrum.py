"""Exact spectral analysis of F = A + BK + sigma I for eq. (expABK) (fmpq arithmetic):
boundedness of e^{Ft}, the spectral projector, null spaces, Jordan chains."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from flint import fmpq, fmpq_mat, fmpq_poly

from certify.constants.expb_numbers import FloatMat, frac, identity
from certify.numeric.exact import qmat
from certify.numeric.float_view import float_matrix, float_vector
from certify.record import Record
from certify.spec.plant import Matrix

__all__ = ["Spectrum", "shifted", "float_shifted", "classify", "poly_at", "nullspace",
           "pivot_columns"]


def shifted(Acl: Matrix, sigma: Fraction) -> fmpq_mat:
    n = len(Acl)
    if n == 0 or any(len(r) != n for r in Acl):
        raise ValueError(f"A+BK must be a non-empty square matrix, got {len(Acl)} rows")
    return qmat(tuple(tuple(x + (sigma if i == j else 0) for j, x in enumerate(r))
                       for i, r in enumerate(Acl)))


def float_shifted(Acl: Matrix, sigma: Fraction) -> FloatMat:
    """``float_matrix(shifted(Acl, sigma))``, the same floats (each the correctly rounded value
    of its exact entry), without building the fmpq matrix (estimates only)."""
    n = len(Acl)
    if n == 0 or any(len(r) != n for r in Acl):
        raise ValueError(f"A+BK must be a non-empty square matrix, got {len(Acl)} rows")
    F = float_matrix(Acl)
    F[np.diag_indices(n)] = float_vector([Acl[i][i] + sigma for i in range(n)])
    return F


def _coeffs(p: fmpq_poly) -> list[Fraction]:
    """Coefficients, highest degree first."""
    return [frac(c) for c in reversed(p.coeffs())]


def _is_hurwitz(p: fmpq_poly) -> bool:
    """Routh-Hurwitz, exactly: all roots of p in the open left half-plane."""
    c = _coeffs(p)
    if len(c) <= 1:
        return True
    if c[0] < 0:
        c = [-x for x in c]
    if any(x <= 0 for x in c):
        return False
    width = len(c) // 2 + 1
    r0 = (c[0::2] + [Fraction(0)] * width)[:width]
    r1 = (c[1::2] + [Fraction(0)] * width)[:width]
    for _ in range(len(c) - 2):
        if r1[0] <= 0:
            return False
        r2 = [r0[i + 1] - r0[0] * r1[i + 1] / r1[0] for i in range(width - 1)] + [Fraction(0)]
        r0, r1 = r1, r2
    return r1[0] > 0


def _sturm_negative_roots(H: fmpq_poly) -> int:
    """Number of distinct real roots of H in (-inf, 0), by a Sturm sequence (H(0) != 0)."""
    seq = [H, H.derivative()]
    while seq[-1].degree() > 0:
        r = -(seq[-2] % seq[-1])
        if r.is_zero():
            break
        seq.append(r)

    def changes(signs: list[int]) -> int:
        s = [x for x in signs if x != 0]
        return sum(1 for a, b in zip(s, s[1:], strict=False) if a != b)

    at_minf = [(1 if (_coeffs(p)[0] > 0) == (p.degree() % 2 == 0) else -1) for p in seq]
    at_zero = [(lambda v: (v > 0) - (v < 0))(frac(p(0))) for p in seq]
    return changes(at_minf) - changes(at_zero)


class Spectrum(Record):
    bounded: bool
    oscillatory: bool  # nonzero eigenvalues on the imaginary axis (bounded, not convergent)
    projector: fmpq_mat | None  # Pi when the only boundary eigenvalue is a semisimple 0
    reason: str


def classify(F: fmpq_mat) -> Spectrum:
    """Decide boundedness of e^{Ft} exactly from the minimal polynomial m of F."""
    n = F.nrows()
    m = F.minpoly()
    k = 0
    while frac(m.coeffs()[k]) == 0:
        k += 1
    x = fmpq_poly([0, 1])
    m1 = m
    for _ in range(k):
        m1 = m1 // x
    if k >= 2:
        return Spectrum(False, False, None, f"the eigenvalue 0 is not semisimple (x^{k} divides "
                         "the minimal polynomial): |e^{Ft}| grows polynomially")
    mneg = fmpq_poly([c * (-1) ** i for i, c in enumerate(m1.coeffs())])
    h = m1.gcd(mneg)
    rest = m1 // h
    if not _is_hurwitz(rest):
        return Spectrum(False, False, None,
                         "an eigenvalue of A+BK+sigma I has positive real part")
    if h.degree() > 0:
        # h(x) = H(x^2); its roots are all imaginary iff H has only real negative roots
        H = fmpq_poly(h.coeffs()[0::2])
        if h.gcd(h.derivative()).degree() > 0 or _sturm_negative_roots(H) != H.degree():
            why = ("an eigenvalue has positive real part" if _sturm_negative_roots(H) !=
                   H.degree() else "an imaginary-axis eigenvalue is not semisimple")
            return Spectrum(False, False, None, why)
        return Spectrum(True, True, None, "nonzero eigenvalues on the imaginary axis: "
                         "e^{Ft} oscillates without converging")
    if k == 1:
        # Pi = q(F)/q(0), q = m/x: identity on ker F, zero on the other generalised eigenspaces
        Q = fmpq_mat(n, n)
        ident = fmpq_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])
        for c in reversed(m1.coeffs()):
            Q = Q * F + ident * c
        Pi = Q * (1 / m1.coeffs()[0])
        if not ((F * Pi).entries() == [0] * (n * n) and Pi * Pi == Pi):  # exact sanity
            raise ArithmeticError("spectral projector failed its exact identities")
        return Spectrum(True, False, Pi, "0 is a semisimple eigenvalue, the rest is Hurwitz: "
                         "e^{Ft} -> Pi")
    return Spectrum(True, False, fmpq_mat(n, n), "F is Hurwitz")


def poly_at(p: fmpq_poly, F: fmpq_mat) -> fmpq_mat:
    n = F.nrows()
    Q = fmpq_mat(n, n)
    for c in reversed(p.coeffs()):
        Q = Q * F + identity(n) * c
    return Q


def nullspace(M: fmpq_mat) -> list[list[fmpq]]:
    """An exact basis of {x : M x = 0} from the reduced row echelon form."""
    R, rank = M.rref()
    cols = M.ncols()
    pivots: list[int] = []
    for i in range(rank):
        pivots.append(next(j for j in range(cols) if R[i, j] != 0))
    basis = []
    for f in (j for j in range(cols) if j not in pivots):
        v = [fmpq(0)] * cols
        v[f] = fmpq(1)
        for i, pj in enumerate(pivots):
            v[pj] = -R[i, f]
        basis.append(v)
    return basis


def pivot_columns(X: fmpq_mat) -> list[int]:
    R, rank = X.rref()
    return [next(j for j in range(X.ncols()) if R[i, j] != 0) for i in range(rank)]
