"""Exact rational linear algebra for the checker: LDL^T, Routh-Hurwitz, stabilizability."""

from __future__ import annotations

import math
from fractions import Fraction

Mat = list[list[Fraction]]


def matmul(a: Mat, b: Mat) -> Mat:
    bt = list(zip(*b, strict=True))
    return [[sum((x * y for x, y in zip(r, c, strict=True)), Fraction(0)) for c in bt] for r in a]


def tr(a: Mat) -> Mat:
    return [list(r) for r in zip(*a, strict=True)]


def eye(n: int, s: Fraction = Fraction(1)) -> Mat:
    return [[s if i == j else Fraction(0) for j in range(n)] for i in range(n)]


def lin(a: Mat, b: Mat, s: Fraction = Fraction(1)) -> Mat:
    """a + s b."""
    return [[x + s * y for x, y in zip(r, q, strict=True)] for r, q in zip(a, b, strict=True)]


def fro2(a: Mat) -> Fraction:
    """Squared Frobenius norm (an upper bound of the squared 2-norm)."""
    return sum((x * x for r in a for x in r), Fraction(0))


def scaled(m: Mat) -> tuple[list[list[int]], int]:
    """m = mi / d with integers (d the lcm of the denominators)."""
    d = math.lcm(*(x.denominator for r in m for x in r))
    return [[int(x * d) for x in r] for r in m], d


def is_psd(s: Mat) -> bool:
    """True iff the symmetric rational matrix s is positive semidefinite: times its common
    denominator (a positive factor, which keeps the answer) it is an integer matrix for
    :func:`is_psd_int`."""
    n = len(s)
    if any(s[i][j] != s[j][i] for i in range(n) for j in range(n)):
        return False
    return is_psd_int(scaled(s)[0])


def is_psd_int(m: list[list[int]]) -> bool:
    """True iff the symmetric integer matrix m is positive semidefinite, by fraction-free
    elimination: the Schur complement of a positive pivot p, scaled by p (p a_ij - a_ik a_kj)
    and divided by the gcd of its entries, is PSD iff m is; a zero pivot of a PSD matrix has a
    zero row; a negative one refutes.  A completed elimination writes m = L D L^T, D >= 0."""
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
        d = 0
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                d = math.gcd(d, a[i][j])
        if d > 1:
            for i in range(k + 1, n):
                for j in range(k + 1, n):
                    a[i][j] //= d
    return True


def charpoly(a: Mat) -> list[Fraction]:
    """Monic characteristic polynomial, highest degree first (Faddeev-LeVerrier)."""
    n = len(a)
    c = [Fraction(1)]
    m = eye(n, Fraction(0))
    for k in range(1, n + 1):
        m = lin(matmul(a, m), eye(n, c[-1]))
        c.append(-sum((matmul(a, m)[i][i] for i in range(n)), Fraction(0)) / k)
    return c


def hurwitz_poly(c: list[Fraction]) -> bool:
    """Routh array: a real monic polynomial is Hurwitz iff its first column is all positive."""
    w = len(c) + 2
    rows = [c[0::2], c[1::2]]
    rows = [r + [Fraction(0)] * (w - len(r)) for r in rows]
    for _ in range(len(c) - 2):
        r0, r1 = rows[-2], rows[-1]
        if r1[0] <= 0:
            return False
        rows.append([(r1[0] * r0[j + 1] - r0[0] * r1[j + 1]) / r1[0] for j in range(w - 1)]
                    + [Fraction(0)])
    return all(r[0] > 0 for r in rows[: len(c)])


def _rank_basis(vectors: list[list[Fraction]]) -> list[list[Fraction]]:
    """A maximal independent subset (row echelon, exact)."""
    basis: list[list[Fraction]] = []
    echelon: list[tuple[int, list[Fraction]]] = []
    for v in vectors:
        w = list(v)
        for p, e in echelon:
            if w[p]:
                f = w[p] / e[p]
                w = [x - f * y for x, y in zip(w, e, strict=True)]
        piv = next((i for i, x in enumerate(w) if x), None)
        if piv is not None:
            echelon.append((piv, w))
            basis.append(list(v))
    return basis


def solve(a: Mat, b: Mat) -> Mat:
    """a^-1 b by Gauss-Jordan (a invertible)."""
    n = len(a)
    m = [list(r) + list(q) for r, q in zip(a, b, strict=True)]
    for k in range(n):
        p = next(i for i in range(k, n) if m[i][k])
        m[k], m[p] = m[p], m[k]
        m[k] = [x / m[k][k] for x in m[k]]
        for i in range(n):
            if i != k and m[i][k]:
                f = m[i][k]
                m[i] = [x - f * y for x, y in zip(m[i], m[k], strict=True)]
    return [r[n:] for r in m]


def stabilizable(a: Mat, b: list[Fraction]) -> bool:
    """PBH in exact form: the uncontrollable part of (a, b) has a Hurwitz characteristic polynomial.

    The controllable subspace C is spanned by b, ab, a^2 b, ...; completing a basis of C with unit
    vectors gives T with T^-1 a T block upper triangular; its lower-right block acts on R^n / C.
    """
    n = len(a)
    krylov, v = [], [[x] for x in b]
    for _ in range(n):
        krylov.append([r[0] for r in v])
        v = matmul(a, v)
    cb = _rank_basis(krylov)
    r = len(cb)
    if r == n:
        return True
    units = [[Fraction(int(i == j)) for i in range(n)] for j in range(n)]
    full = _rank_basis(cb + units)
    t = tr(full)
    au = matmul(solve(t, matmul(a, t)), eye(n))
    return hurwitz_poly(charpoly([row[r:] for row in au[r:]]))
