"""Rigorous induced 2-norms (largest singular values) of exact and ball matrices.

The convention (docs/conventions.md) fixes |A| as the induced 2-norm for every matrix of
the paper (A, B, K, A+BK, e^{Ft} in eq. expABK, ...).  A rigorous |M| needs both bounds:

* **lower**: ``|M q| / |q|`` for any nonzero vector ``q`` (Arb ball arithmetic, so the lower
  endpoint is below the norm of every matrix in the ball);
* **upper**: with ``G = M^T M`` and an (approximately) orthogonal exact dyadic ``Q``,
  ``x^T G x = y^T H y`` for ``H = Q^T G Q`` and ``y = Q^{-1} x``; since
  ``|x|^2 = y^T (Q^T Q) y >= (1 - e) |y|^2`` with ``e >= |Q^T Q - I|_F`` (< 1),
  ``lambda_max(G) <= max(0, g) / (1 - e)`` where ``g`` is the Gershgorin bound of ``H``.

``Q`` only steers the tightness, never the soundness: it comes from a float ``eigh`` refined
by two Ogita–Aishima steps (quadratically convergent, cluster-safe) at the working precision
plus 64 bits, so that the off-diagonal part of ``H`` and ``e`` are far below the precision and
the enclosure is tight to the working precision (relative width ~ 2^-prec).
"""

from __future__ import annotations

import functools
import itertools
import operator
from collections.abc import Iterable
from fractions import Fraction

import numpy as np
from flint import arb, arb_mat, ctx

from certify.numeric.exact import qmat

__all__ = ["enclose_norm2", "upper_norm2", "frobenius_upper", "holder_upper", "sum_squares",
           "arb_mat_q", "refine_steps", "enclose_with_vector"]

_EXTRA_BITS = 64


def refine_steps(prec: int) -> int:
    """Ogita-Aishima steps for eigenvectors accurate to ``prec`` bits from a float start.

    Each step squares the error (from ~2^-50): k steps reach 50 * 2^k bits, so the count grows
    with the precision and the enclosure keeps tightening (3 steps would stop near 2^-400).
    """
    k = 1
    while 50 * (1 << k) < prec + _EXTRA_BITS:
        k += 1
    return k + 1


def arb_mat_q(M: tuple[tuple[Fraction, ...], ...]) -> arb_mat:
    """An arb_mat enclosing the exact rational matrix M at the current precision."""
    return arb_mat(qmat(M))


def _interval(lo: arb, hi: arb) -> arb:
    """The smallest ball containing the exact points lo.lower() and hi.upper()."""
    return arb(lo.lower()).union(arb(hi.upper()))


def _ball_sum(xs: Iterable[arb]) -> arb:
    """((0 + x_0) + x_1) + ..., in this order: Arb's own additions, folded at C level."""
    total: arb = functools.reduce(operator.add, xs, arb(0))
    return total


def sum_squares(entries: list[arb]) -> arb:
    """0 + x_0^2 + x_1^2 + ..., in this order."""
    return _ball_sum(map(operator.mul, entries, entries))


def frobenius_upper(M: arb_mat) -> arb:
    """sqrt(sum M_ij^2) = |M|_F >= |M|_2 for every matrix in the ball (exact-ish for vectors)."""
    return sum_squares(M.entries()).nonnegative_part().sqrt()


def holder_upper(M: arb_mat) -> arb:
    """sqrt(|M|_1 |M|_inf) >= |M|_2 (Hoelder), for every matrix in the ball."""
    r, c = M.nrows(), M.ncols()
    a = list(map(abs, M.entries()))
    # sums 0 + |x_0| + |x_1| + ... of each row and each column, in index order
    row_sums = [_ball_sum(a[i * c:(i + 1) * c]) for i in range(r)]
    col_sums = [_ball_sum(a[j::c]) for j in range(c)]
    n_inf = row_sums[0]
    for x in row_sums[1:]:
        n_inf = n_inf.max(x)
    n_1 = col_sums[0]
    for x in col_sums[1:]:
        n_1 = n_1.max(x)
    return (n_1 * n_inf).sqrt()


def upper_norm2(M: arb_mat) -> arb:
    """A cheap sound enclosure of |M|_2 whose upper end is min(|M|_F, sqrt(|M|_1 |M|_inf)).

    The lower end is 0 (up to rounding) and carries no information.

    Use when only an upper bound is needed and the Frobenius / Hölder bound suffices.
    """
    up = frobenius_upper(M).upper().min(holder_upper(M).upper())
    return _interval(arb(0), up)


def _to_numpy(M: arb_mat) -> np.ndarray:
    """Float midpoints (for steering only: never used to decide); ``float`` of an arb is the
    float of its midpoint (the floats numpy's conversion of ``M.tolist()`` gives)."""
    r, c = M.nrows(), M.ncols()
    return np.fromiter(map(float, M.entries()), float, r * c).reshape(r, c)


def _from_numpy(X: np.ndarray) -> arb_mat:
    """Exact dyadic arb_mat of a float array (each double is an exact binary number)."""
    return arb_mat(X.tolist())


@functools.lru_cache(maxsize=8)
def _identity(n: int) -> arb_mat:
    """The exact n x n identity (shared: never mutated, operations on it return new matrices)."""
    return arb_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])


def _ogita_aishima(G: arb_mat, X: arb_mat, g_fro: arb | None = None) -> arb_mat:
    """One eigenvector refinement step (Ogita & Aishima 2018, RefSyEv) in midpoint arithmetic
    (``g_fro``: ``frobenius_upper(G)`` when the caller has it, the same ball)."""
    n = G.nrows()
    R = (_identity(n) - X.transpose() * X).mid()
    S = (X.transpose() * G * X).mid()
    r_e, s_e = R.entries(), S.entries()
    lam = [(s_e[i * n + i] / (1 - r_e[i * n + i])).mid() for i in range(n)]
    # delta separates clusters: 2 (|S - diag(lam)|_F + |G|_F |R|_F), midpoints only (an
    # off-diagonal entry is S_ij itself: a midpoint at the working precision)
    d = list(s_e)
    for i in range(n):
        d[i * n + i] = s_e[i * n + i] - lam[i]
    off = sum_squares(d)
    g_f = frobenius_upper(G) if g_fro is None else g_fro
    delta = (2 * (off.sqrt() + g_f * frobenius_upper(R))).mid()
    e: list[arb] = []
    append = e.append
    for i in range(n):
        lam_i, k0 = lam[i], i * n
        for j, lam_j in enumerate(lam):
            k = k0 + j
            if i != j:
                gap = lam_j - lam_i
                if abs(gap).mid() > delta:
                    append(((s_e[k] + lam_j * r_e[k]) / gap).mid())
                    continue
            append((r_e[k] / 2).mid())
    return (X + X * arb_mat(n, n, e)).mid()


def _approx_eigvecs(N: arb_mat, refine: bool, prec: int) -> arb_mat | None:
    """Approximately orthonormal eigenvectors of G = N^T N (midpoints), or None when floats
    fail.

    The float start is the right singular vectors of N (an SVD: more accurate than eigh of G,
    and much less sensitive to BLAS thread contention); ``refine`` improves them to ``prec``
    bits.
    """
    n = N.ncols()
    Nf = _to_numpy(N)
    if not np.all(np.isfinite(Nf)):
        return None
    scale = float(np.max(np.abs(Nf)))
    if scale == 0.0:
        return _identity(n)
    _, _, Vt = np.linalg.svd(Nf / scale, full_matrices=False)
    V = Vt.T
    if not np.all(np.isfinite(V)):
        return None
    X = _from_numpy(V)
    if not refine:
        return X
    G = (N.mid().transpose() * N.mid()).mid()
    g_fro = frobenius_upper(G)  # the same ball in every step
    for _ in range(refine_steps(prec)):
        X = _ogita_aishima(G, X, g_fro)
    # Newton-Schulz re-orthonormalisation: keeps e = |X^T X - I| tiny even when tight clusters
    # of eigenvalues (rank-deficient G) slow the eigenvector refinement down
    ident = _identity(n)
    for _ in range(max(2, refine_steps(prec) - 1)):
        X = (X * (3 * ident - X.transpose() * X) / 2).mid()
    return X


def enclose_norm2(M: arb_mat, *, tight: bool = True) -> arb:
    """A rigorous two-sided enclosure of |M|_2 (largest singular value) at ``ctx.prec``.

    Valid for every matrix in the ball ``M``; for exact (rational or dyadic) input the relative
    width is about 2^-prec at every precision (tested up to 4096 bits).  ``tight=False`` skips
    the eigenvector refinement (float eigenvectors only): still rigorous, relative width about
    n 1e-15, several times faster (for sweeps that need ~1e-9).
    """
    return enclose_with_vector(M, tight)[0]


def enclose_with_vector(M: arb_mat, tight: bool = True) -> tuple[arb, list[arb] | None]:
    """enclose_norm2, and the exact dyadic vector q behind the lower end |N q| / |q| (N = M,
    or M^T when M has fewer rows than columns); None when floats failed (upper bound only)."""
    r, c = M.nrows(), M.ncols()
    if r == 0 or c == 0:
        raise ValueError(f"enclose_norm2: empty matrix {r}x{c}")
    prec = ctx.prec
    N = M.transpose() if r < c else M  # G = N^T N is min(r, c) square
    k = N.ncols()
    cheap = upper_norm2(N) if tight else None  # a safety net; skipped on the fast path
    with ctx.workprec(prec + (_EXTRA_BITS if tight else 0)):
        Q = _approx_eigvecs(N, tight, prec)
        if Q is None:
            return upper_norm2(N), None
        e = frobenius_upper(Q.transpose() * Q - _identity(k))
        one_minus_e = 1 - arb(e.upper())
        NQ = N * Q
        H = NQ.transpose() * NQ
        g, top = _gershgorin(H.entries(), k)
        # lower: |N q| / |q| for the column q of Q with the largest Rayleigh quotient
        col = [NQ[i, top] for i in range(N.nrows())]  # column ``top`` of NQ and of Q
        q = [Q[i, top] for i in range(k)]
        num, den = sum_squares(col), sum_squares(q)
        lower = (num / den).nonnegative_part().sqrt() if den > 0 else arb(0)
        if one_minus_e > 0:
            upper = (arb(g.upper()).max(arb(0)) / one_minus_e).sqrt()
            up = arb(upper.upper())
            if cheap is not None:
                up = up.min(arb(cheap.upper()))
        else:
            up = arb(upper_norm2(N).upper())
        lo = lower.lower().max(arb(0))
    return _interval(lo, up), q


def _gershgorin(h: list[arb], k: int) -> tuple[arb, int]:
    """(max_i H_ii + sum_{j != i} |H_ij| over the rows of the k x k matrix with entries h, the
    row whose diagonal midpoint is largest)."""
    g = arb(0)
    top = 0
    best = arb(0)
    a = list(map(abs, h))
    for i in range(k):
        row = h[i * k:(i + 1) * k]
        radius = _ball_sum(itertools.chain(a[i * k:i * k + i], a[i * k + i + 1:(i + 1) * k]))
        disk = row[i] + radius
        g = g.max(disk)
        if row[i].mid() > best.mid():
            best, top = row[i], i
    return g, top
