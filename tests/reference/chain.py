"""The chain of ``bench/check.py``'s ``chain_plant``, exactly: 2 x 2 non-normal blocks
[[-1 - b/16, 3], [0, -2 - b/16]] coupled by 1/4 into one chain, B = e_n, K = -1/2 e_n^T.
Every entry is a dyadic rational, so the float view is the same matrix."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

__all__ = ["chain_A", "chain_closed", "as_float"]


def chain_A(n: int) -> list[list[Fraction]]:
    """The open-loop A of even size n."""
    A = [[Fraction(0)] * n for _ in range(n)]
    for b in range(n // 2):
        i = 2 * b
        A[i][i], A[i][i + 1] = -1 - Fraction(b, 16), Fraction(3)
        A[i + 1][i + 1] = -2 - Fraction(b, 16)
        if i + 2 < n:
            A[i + 1][i + 2] = Fraction(1, 4)
    return A


def chain_closed(n: int) -> list[list[Fraction]]:
    """A + B K with B K = -1/2 e_n e_n^T."""
    A = chain_A(n)
    A[n - 1][n - 1] -= Fraction(1, 2)
    return A


def as_float(A: list[list[Fraction]]) -> np.ndarray:
    """The float matrix (exact: the entries are dyadic)."""
    return np.array([[float(x) for x in r] for r in A])
