"""Exact rational linear algebra for the checker: LDL^T, Routh-Hurwitz, stabilizability."""

from __future__ import annotations

import math
from fractions import Fraction

Mat = list[list[Fraction]]


def matmul(a: Mat, b: Mat) -> Mat:
    """a b, as integers over the product of the common denominators (the same rationals)."""
    (ai, da), (bi, db) = scaled(a), scaled(b)
    return [[Fraction(x, da * db) for x in r] for r in imul(ai, bi)]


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
    return [[x.numerator * (d // x.denominator) for x in r] for r in m], d


def imul(a: list[list[int]], b: list[list[int]]) -> list[list[int]]:
    """Product of integer matrices: sums over a row's non-zero entries zipped with columns."""
    bt, out = list(zip(*b, strict=True)), []
    for r in a:
        ks = [k for k, x in enumerate(r) if x]
        if len(ks) == len(r):
            out.append([sum(map(int.__mul__, r, c)) for c in bt])
        else:
            xs = [r[k] for k in ks]
            out.append([sum(map(int.__mul__, xs, map(c.__getitem__, ks))) for c in bt])
    return out


def is_psd(s: Mat) -> bool:
    """True iff the rational s is symmetric and PSD: is_psd_int of s times its denominator."""
    return is_psd_int(scaled(s)[0])


def is_psd_int(m: list[list[int]]) -> bool:
    """True iff the integer matrix m is symmetric and positive semidefinite, by fraction-free
    (Bareiss) elimination on the upper triangle: p a_ij - a_ik a_kj for a positive pivot p,
    divided exactly (Sylvester's identity: the entries are minors of m) by the previous one, is
    a positive multiple of the Schur complement, PSD iff m is; a zero pivot of a PSD matrix has
    a zero row (row and column dropped); a negative one refutes.  Completed: m = L D L^T, D >= 0.
    """
    n = len(m)
    if any(len(r) != n for r in m) or any(m[i][j] != m[j][i] for i in range(n) for j in range(i)):
        return False
    a, last = [r[i:] for i, r in enumerate(m)], 1  # row i: a_ii, a_i(i+1), ...
    while a:
        p, t = a[0][0], a[0][1:]  # t: the pivot row right of the pivot, t[i] = a_0(i+1)
        if p < 0 or (p == 0 and any(t)):
            return False
        if p == 0:
            a = a[1:]
            continue
        a = [[(p * x - t[i] * y) // last for x, y in zip(r, t[i:], strict=True)]
             for i, r in enumerate(a[1:])]
        last = p
    return True


def charpoly(a: Mat) -> list[Fraction]:
    """Monic characteristic polynomial, highest degree first (Faddeev-LeVerrier on ai = d a,
    d the common denominator: M_1 = I, M_k = ai M_(k-1) + e_(k-1) I, e_k = -tr(ai M_k) / k are
    the integer coefficients of ai's polynomial, so a's are e_k / d^k, the same rationals)."""
    (ai, d), n = scaled(a), len(a)
    e, m = [1], [[0] * n for _ in range(n)]
    for k in range(1, n + 1):
        m = imul(ai, m)
        for i in range(n):
            m[i][i] += e[-1]
        cols = zip(*m, strict=True)
        t = -sum(sum(map(int.__mul__, r, c)) for r, c in zip(ai, cols, strict=True))  # tr
        if t % k:  # Newton's identities: never for an integer matrix
            raise ValueError("Faddeev-LeVerrier: a non-integer coefficient")
        e.append(t // k)
    return [Fraction(x, d**k) for k, x in enumerate(e)]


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
