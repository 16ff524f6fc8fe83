"""Small exact helpers shared by the eq. (expABK) modules: rationals from flint, dyadic
rounding, short upper bounds, norm bounds of ball matrices, matrices as text."""

from __future__ import annotations

from fractions import Fraction
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
from flint import arb, arb_mat, fmpq, fmpq_mat

from certify.numeric.balls import decimal_up, upper_q
from certify.numeric.float_view import safe_float
from certify.numeric.norms import frobenius_upper, holder_upper, sum_squares

if TYPE_CHECKING:
    from numpy.typing import NDArray

__all__ = ["FloatMat", "frac", "float_matrix", "identity", "dyadic", "short_up",
           "mat_str", "frob_up", "holder_up", "split_ball"]

#: a float matrix (estimates); a string, so that numpy.typing is imported only by type checkers
FloatMat: TypeAlias = "NDArray[np.float64]"


def frac(x: fmpq) -> Fraction:
    return Fraction(int(x.p), int(x.q))


def float_matrix(F: fmpq_mat) -> FloatMat:
    """F (square) in floats (estimates only); an entry beyond float range becomes +-inf, never
    an OverflowError (callers test ``np.isfinite`` and give the estimate up).

    Each entry p/q (lowest terms, as FLINT keeps it) is the correctly rounded quotient of
    Python ints, ``float(Fraction(p, q))``: the same floats as ``safe_float(frac(x))`` per entry,
    without the Fraction objects and the per-entry indexing."""
    n = F.nrows()
    e = F.entries()
    try:
        values = [int(x.p) / int(x.q) for x in e]
    except OverflowError:
        values = [safe_float(frac(x)) for x in e]
    return np.array(values, dtype=float).reshape(n, n)


def identity(n: int) -> fmpq_mat:
    return fmpq_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])


def dyadic(x: float, bits: int) -> Fraction:
    return Fraction(round(x * 2.0**bits), 2**bits)


def short_up(x: arb, rel: Fraction = Fraction(0)) -> Fraction:
    """A short rational >= upper(x) * (1 + rel) (20 significant digits)."""
    return Fraction(decimal_up(upper_q(x) * (1 + rel), 20))


def mat_str(M: fmpq_mat) -> list[list[str]]:
    return [[str(frac(M[i, j])) for j in range(M.ncols())] for i in range(M.nrows())]


def frob_up(X: arb_mat) -> arb:
    """An exact point >= |X|_F >= |X|_2 for every matrix in the ball X."""
    return arb(frobenius_upper(X).upper())


def holder_up(X: arb_mat) -> arb:
    """An exact point >= sqrt(|X|_1 |X|_inf) >= |X|_2."""
    return arb(holder_upper(X).upper())


def split_ball(X: arb_mat) -> tuple[arb_mat, arb]:
    """X as (exact midpoint, eps) with |Y - mid|_2 <= eps for every Y in the ball X."""
    radii = list(map(arb, map(arb.rad, X.entries())))
    s = sum_squares(radii)  # 0 + r_0^2 + r_1^2 + ..., in this order, as the loop it replaced
    return X.mid(), arb(s.sqrt().upper())
