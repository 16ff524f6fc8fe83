"""Stabilizable single-input systems (A, B, K) with exact rational entries, n = 1..6.

Built, never filtered: closed-loop poles are drawn in the open left half-plane (negative reals
and complex pairs), the open-loop system is a controllable canonical (companion) form with a
drawn characteristic polynomial, and the pair is moved to other coordinates by an exact
similarity: the identity, a signed permutation, a rational orthogonal matrix (Cayley transform
of a rational skew matrix) or a well-conditioned unit upper-triangular matrix.

The gain is either the exact pole placement (A + BK has exactly the drawn poles, so it is
Hurwitz) or an LQR gain computed in float and rounded to short rationals; a rounded LQR gain
is an estimate, and whether A + BK is Hurwitz is decided by ``certify check`` like any user's.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from certify.strategies import linalg as la
from certify.strategies.source import Source

__all__ = ["Similarity", "Gain", "System", "draw_poles", "draw_system", "char_poly",
           "MAX_STATES"]

MAX_STATES = 6


class Similarity(enum.Enum):
    IDENTITY = "identity"
    SIGNED_PERMUTATION = "signed-permutation"
    ORTHOGONAL = "orthogonal"  # Cayley transform of a rational skew matrix
    UNITRIANGULAR = "unitriangular"  # I + strictly upper, entries in [-1/2, 1/2]


class Gain(enum.Enum):
    PLACEMENT = "placement"
    LQR = "lqr"


@dataclass(frozen=True)
class System:
    A: la.Mat
    B: la.Vec
    K: la.Vec
    poles: tuple[complex, ...]  # the drawn closed-loop poles (exact for Gain.PLACEMENT)
    similarity: Similarity
    gain: Gain

    @property
    def n(self) -> int:
        return len(self.A)


def draw_poles(src: Source, n: int) -> list[tuple[Fraction, Fraction]]:
    """Closed-loop poles as (real part, imaginary part >= 0); a pair with im > 0 stands for two.
    Real parts in [-3, -1/4] (steps of 1/4), imaginary parts in [1/4, 3]."""
    out: list[tuple[Fraction, Fraction]] = []
    left = n
    while left > 0:
        re = -Fraction(src.integer(1, 12), 4)
        if left >= 2 and src.integer(0, 2) == 0:
            out.append((re, Fraction(src.integer(1, 12), 4)))
            left -= 2
        else:
            out.append((re, Fraction(0)))
            left -= 1
    return out


def char_poly(poles: list[tuple[Fraction, Fraction]]) -> list[Fraction]:
    """Monic characteristic polynomial, highest power first, exact."""
    c = [Fraction(1)]
    for re, im in poles:
        factor = [Fraction(1), -re] if im == 0 else [Fraction(1), -2 * re, re * re + im * im]
        out = [Fraction(0)] * (len(c) + len(factor) - 1)
        for i, a in enumerate(c):
            for j, b in enumerate(factor):
                out[i + j] += a * b
        c = out
    return c


def _similarity(src: Source, n: int) -> tuple[Similarity, la.Mat, la.Mat]:
    kind = src.choice(list(Similarity)) if n > 1 else Similarity.IDENTITY
    if kind is Similarity.SIGNED_PERMUTATION:
        perm = list(range(n))
        for i in range(n - 1, 0, -1):  # Fisher-Yates from the source's integers
            j = src.integer(0, i)
            perm[i], perm[j] = perm[j], perm[i]
        Q = la.signed_permutation(perm, [src.choice((1, -1)) for _ in range(n)])
        return kind, Q, la.transpose(Q)
    if kind is Similarity.ORTHOGONAL:
        S = [[Fraction(0)] * n for _ in range(n)]
        for i in range(n):
            for j in range(i + 1, n):
                S[i][j] = Fraction(src.integer(-2, 2), 2)
                S[j][i] = -S[i][j]
        Q = la.cayley(S)
        return kind, Q, la.transpose(Q)
    if kind is Similarity.UNITRIANGULAR:
        T = la.identity(n)
        for i in range(n):
            for j in range(i + 1, n):
                T[i][j] = Fraction(src.integer(-2, 2), 4)
        return kind, T, la.inverse(T)
    return Similarity.IDENTITY, la.identity(n), la.identity(n)


def _lqr_gain(A: la.Mat, B: la.Vec, r: float) -> la.Vec | None:
    """u = K x minimizing int |x|^2 + r u^2 (float, scipy), rounded to denominators <= 64."""
    from scipy.linalg import solve_continuous_are

    Af = np.array([[float(x) for x in row] for row in A])
    Bf = np.array([[float(x)] for x in B])
    try:
        P = solve_continuous_are(Af, Bf, np.eye(len(A)), np.array([[r]]))
    except (np.linalg.LinAlgError, ValueError):
        return None
    k = -(Bf.T @ P)[0] / r
    if not np.all(np.isfinite(k)):
        return None
    return [Fraction(float(x)).limit_denominator(64) for x in k]


def draw_system(src: Source, n: int | None = None, *, allow_lqr: bool = True) -> System:
    """A controllable (A, B) in exact rationals and a gain K (see the module docstring)."""
    if n is None:
        n = src.integer(1, MAX_STATES)
    poles = draw_poles(src, n)
    want = char_poly(poles)  # s^n + want[1] s^{n-1} + ... + want[n]
    # open loop: companion form with last row -a (a drawn), so char poly s^n + a_1 s^{n-1} + ..
    a = [Fraction(src.integer(-8, 8), 4) for _ in range(n)]
    if n == 1 and a[0] == 0:
        a[0] = Fraction(-1, 4)  # keep A != 0 (A = 0 is a separate, refused case: E5)
    Ac = [[Fraction(int(j == i + 1)) for j in range(n)] for i in range(n - 1)]
    Ac.append([-a[n - 1 - j] for j in range(n)])
    Bc = [Fraction(0)] * (n - 1) + [Fraction(1)]
    # A_c + B_c K_c has last row -want: K_c[j] = a[n-1-j] - want[n-j]
    Kc = [a[n - 1 - j] - want[n - j] for j in range(n)]
    kind, T, Tinv = _similarity(src, n)
    A = la.matmul(la.matmul(T, Ac), Tinv)
    B = la.matvec(T, Bc)
    K = la.vecmat(Kc, Tinv)
    gain = Gain.PLACEMENT
    if allow_lqr and src.integer(0, 3) == 0:
        k = _lqr_gain(A, B, 10.0 ** src.real(-1.0, 1.0))
        if k is not None:
            K, gain = k, Gain.LQR
    roots: list[complex] = []
    for re, im in poles:
        roots.extend([complex(re, im), complex(re, -im)] if im else [complex(re)])
    return System(A, B, K, tuple(roots), kind, gain)
