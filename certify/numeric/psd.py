"""Positive (semi)definiteness proofs: ball Cholesky (Arb) and exact LDL^T (rationals)."""

from __future__ import annotations

from fractions import Fraction

from flint import arb, arb_mat, fmpq_mat

__all__ = ["prove_pd", "psd_exact"]


def prove_pd(S: arb_mat) -> bool:
    """True only if every symmetric matrix in the ball S is positive definite (ball Cholesky)."""
    n = S.nrows()
    L = [[arb(0)] * n for _ in range(n)]
    for j in range(n):
        s = S[j, j]
        for k in range(j):
            s -= L[j][k] * L[j][k]
        if not s > 0:  # soundness-guard: ok (False = not proved)
            return False
        L[j][j] = s.sqrt()
        for i in range(j + 1, n):
            v = S[i, j]
            for k in range(j):
                v -= L[i][k] * L[j][k]
            L[i][j] = v / L[j][j]
    return True


def psd_exact(S: fmpq_mat) -> bool:
    """Exact test that the symmetric rational S is PSD (LDL^T, zero pivots allowed)."""
    n = S.nrows()
    A = [[Fraction(int(S[i, j].p), int(S[i, j].q)) for j in range(n)] for i in range(n)]
    if any(A[i][j] != A[j][i] for i in range(n) for j in range(n)):
        return False
    for k in range(n):
        p = A[k][k]
        if p < 0:
            return False
        if p == 0:
            if any(A[k][j] != 0 for j in range(k + 1, n)):
                return False
            continue
        for i in range(k + 1, n):
            f = A[i][k] / p
            if f != 0:
                for j in range(k + 1, n):
                    A[i][j] -= f * A[k][j]
    return True
