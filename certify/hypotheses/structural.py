"""Structural hypotheses decided exactly: (A, B) stabilizable, A + BK Hurwitz.

Theorems 1 and 2 assume "(A, B) stabilizable" and Lemmas 2/4 "K such that A + BK is Hurwitz".
Both are decided in exact rational arithmetic (Kalman decomposition, Routh-Hurwitz), never
from floating-point eigenvalues.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from flint import fmpq, fmpq_mat

from certify.numeric.exact import is_hurwitz, qcol, qmat
from certify.numeric.truth import Truth
from certify.record import Record

__all__ = ["StructuralDecision", "decide_hurwitz", "decide_stabilizable"]


class StructuralDecision(Record):
    truth: Truth
    detail: str


def decide_hurwitz(Acl: Sequence[Sequence[Fraction]]) -> StructuralDecision:
    """A + BK Hurwitz, by the exact Routh-Hurwitz test on its characteristic polynomial."""
    ok, why = is_hurwitz(qmat(Acl))
    if ok:
        return StructuralDecision(Truth.TRUE, f"A+BK is Hurwitz (exact Routh-Hurwitz: {why})")
    return StructuralDecision(Truth.FALSE, f"A+BK is not Hurwitz (exact Routh-Hurwitz: {why})")


def decide_stabilizable(A: Sequence[Sequence[Fraction]],
                        B: Sequence[Fraction]) -> StructuralDecision:
    """(A, B) stabilizable: the uncontrollable part of the Kalman decomposition is Hurwitz.

    The controllable subspace is spanned by [B, AB, ..., A^{n-1}B]; we pick independent columns
    exactly, complete them with unit vectors to a basis T, and test the lower-right block of
    T^{-1} A T (the uncontrollable dynamics) with the exact Routh-Hurwitz test.
    """
    n = len(A)
    Aq = qmat(A)
    col = qcol(B)
    krylov = [col]
    for _ in range(n - 1):
        krylov.append(Aq * krylov[-1])
    if _rank(krylov, n) == n:  # the greedy pick below would keep every column: one rank test
        return StructuralDecision(Truth.TRUE, "(A, B) is controllable (exact rank test), "
                                              "hence stabilizable")
    basis: list[fmpq_mat] = []
    v = col
    for _ in range(n):
        trial = basis + [v]
        if _rank(trial, n) == len(trial):
            basis = trial
        v = Aq * v
    r = len(basis)
    if r == n:
        return StructuralDecision(Truth.TRUE, "(A, B) is controllable (exact rank test), "
                                              "hence stabilizable")
    for i in range(n):
        e = fmpq_mat(n, 1, [fmpq(1) if k == i else fmpq(0) for k in range(n)])
        trial = basis + [e]
        if _rank(trial, n) == len(trial):
            basis = trial
    T = fmpq_mat(n, n, [basis[j][i, 0] for i in range(n) for j in range(n)])
    At = T.inv() * Aq * T
    m = n - r
    A22 = fmpq_mat(m, m, [At[r + i, r + j] for i in range(m) for j in range(m)])
    ok, why = is_hurwitz(A22)
    if ok:
        return StructuralDecision(Truth.TRUE, f"(A, B) has {m} uncontrollable mode(s), all "
                                              f"stable (exact Routh-Hurwitz: {why})")
    return StructuralDecision(Truth.FALSE, f"(A, B) has an uncontrollable mode that is not "
                                           f"asymptotically stable (exact: {why})")


def _rank(cols: list[fmpq_mat], n: int) -> int:
    M = fmpq_mat(n, len(cols), [cols[j][i, 0] for i in range(n) for j in range(len(cols))])
    return int(M.rank())
