"""Small exact rational linear algebra for the generators: products, inverses, orthogonal
matrices, and the coordinate change of a plant (A, B, K, X0) -> (Q A Q^-1, Q B, K Q^-1, Q X0).

Kept separate from :mod:`certify.numeric.exact` (which serves the rigorous check) because these
are test-data helpers: plain ``Fraction`` lists, readable over fast.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

__all__ = ["Mat", "Vec", "identity", "matmul", "matvec", "vecmat", "transpose", "inverse",
           "cayley", "signed_permutation", "is_orthogonal"]

Mat = list[list[Fraction]]
Vec = list[Fraction]


def identity(n: int) -> Mat:
    return [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]


def matmul(X: Sequence[Sequence[Fraction]], Y: Sequence[Sequence[Fraction]]) -> Mat:
    m = len(Y)
    return [[sum((X[i][k] * Y[k][j] for k in range(m)), Fraction(0))
             for j in range(len(Y[0]))] for i in range(len(X))]


def matvec(X: Sequence[Sequence[Fraction]], v: Sequence[Fraction]) -> Vec:
    return [sum((X[i][k] * v[k] for k in range(len(v))), Fraction(0)) for i in range(len(X))]


def vecmat(v: Sequence[Fraction], X: Sequence[Sequence[Fraction]]) -> Vec:
    """The row vector v X."""
    return [sum((v[k] * X[k][j] for k in range(len(v))), Fraction(0))
            for j in range(len(X[0]))]


def transpose(X: Sequence[Sequence[Fraction]]) -> Mat:
    return [list(r) for r in zip(*X, strict=True)]


def inverse(X: Sequence[Sequence[Fraction]]) -> Mat:
    """Exact inverse by Gauss-Jordan elimination; ValueError if X is singular."""
    n = len(X)
    a = [list(r) + identity(n)[i] for i, r in enumerate(X)]
    for c in range(n):
        piv = next((r for r in range(c, n) if a[r][c] != 0), None)
        if piv is None:
            raise ValueError("singular matrix")
        a[c], a[piv] = a[piv], a[c]
        p = a[c][c]
        a[c] = [x / p for x in a[c]]
        for r in range(n):
            if r != c and a[r][c] != 0:
                f = a[r][c]
                a[r] = [x - f * y for x, y in zip(a[r], a[c], strict=True)]
    return [r[n:] for r in a]


def cayley(S: Sequence[Sequence[Fraction]]) -> Mat:
    """Q = (I - S)(I + S)^-1 for a skew-symmetric rational S: an exact rational orthogonal
    matrix (I + S is invertible because S has purely imaginary eigenvalues)."""
    n = len(S)
    eye = identity(n)
    minus = [[eye[i][j] - S[i][j] for j in range(n)] for i in range(n)]
    plus = [[eye[i][j] + S[i][j] for j in range(n)] for i in range(n)]
    return matmul(minus, inverse(plus))


def signed_permutation(perm: Sequence[int], signs: Sequence[int]) -> Mat:
    """Q with Q[i][perm[i]] = signs[i] (each +1 or -1): (Q x)_i = signs[i] x_{perm[i]}."""
    n = len(perm)
    return [[Fraction(signs[i]) if perm[i] == j else Fraction(0) for j in range(n)]
            for i in range(n)]


def is_orthogonal(Q: Sequence[Sequence[Fraction]]) -> bool:
    return matmul(Q, transpose(Q)) == identity(len(Q))
