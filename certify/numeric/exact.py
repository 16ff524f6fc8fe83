"""Exact rational linear algebra on top of python-flint's fmpq_mat (no rounding anywhere)."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from flint import fmpq, fmpq_mat

__all__ = [
    "to_fmpq",
    "qmat",
    "qcol",
    "routh_hurwitz",
    "is_hurwitz",
    "closed_loop",
]


def to_fmpq(q: Fraction) -> fmpq:
    return fmpq(q.numerator, q.denominator)


def qmat(rows: Sequence[Sequence[Fraction]]) -> fmpq_mat:
    n, m = len(rows), len(rows[0])
    return fmpq_mat(n, m, [to_fmpq(x) for r in rows for x in r])


def qcol(v: Sequence[Fraction]) -> fmpq_mat:
    return fmpq_mat(len(v), 1, [to_fmpq(x) for x in v])


#: the last closed loop computed from tuples (immutable), and the very objects it came from: a
#: check asks for A + BK of its plant six times (1024 Fraction sums and products each at n = 32)
_LAST_CLOSED_LOOP: list[object] = [None, None, None, None]


def closed_loop(A: Sequence[Sequence[Fraction]], B: Sequence[Fraction],
                K: Sequence[Fraction]) -> tuple[tuple[Fraction, ...], ...]:
    """A + B K exactly, as Fractions."""
    last = _LAST_CLOSED_LOOP[:]  # one consistent snapshot, even if another thread stores
    if last[0] is A and last[1] is B and last[2] is K:
        assert isinstance(last[3], tuple)
        return last[3]
    n = len(A)
    Acl = tuple(tuple(A[i][j] + B[i] * K[j] for j in range(n)) for i in range(n))
    if isinstance(A, tuple) and all(isinstance(r, tuple) for r in A) \
            and isinstance(B, tuple) and isinstance(K, tuple):
        _LAST_CLOSED_LOOP[:] = [A, B, K, Acl]
    return Acl


def _fraction(x: fmpq) -> Fraction:
    return Fraction(int(x.p), int(x.q))


def routh_hurwitz(coeffs_high_first: Sequence[Fraction]) -> tuple[bool, str]:
    """Exact Routh-Hurwitz test: are all roots of the polynomial in the open left half-plane?

    Coefficients from the leading one down.  A zero in the first column of the Routh array
    (including the degenerate row case) means a root on or right of the imaginary axis, so the
    polynomial is not Hurwitz; the test is exact, with no epsilon.
    """
    c = [Fraction(x) for x in coeffs_high_first]
    while c and c[0] == 0:
        c.pop(0)
    if not c:
        return False, "the zero polynomial"
    if c[0] < 0:
        c = [-x for x in c]
    deg = len(c) - 1
    if deg == 0:
        return True, "constant polynomial"
    r0 = c[0::2]
    r1 = c[1::2]
    width = len(r0)
    r1 = r1 + [Fraction(0)] * (width - len(r1))
    rows = [r0, r1]
    for _ in range(deg - 1):
        a, b = rows[-2], rows[-1]
        if b[0] == 0:
            return False, "a zero appears in the first column of the Routh array"
        new = [(b[0] * a[i + 1] - a[0] * b[i + 1]) / b[0] for i in range(width - 1)]
        new.append(Fraction(0))
        rows.append(new)
    first = [r[0] for r in rows]
    for k, f in enumerate(first):
        if f <= 0:
            return False, f"Routh array first column entry {k} is {f} <= 0"
    return True, "all Routh array first-column entries are positive"


def is_hurwitz(m: fmpq_mat) -> tuple[bool, str]:
    """Exact: all eigenvalues of the rational matrix have negative real part."""
    poly = m.charpoly()
    coeffs = [_fraction(x) for x in poly.coeffs()]  # low to high
    return routh_hurwitz(list(reversed(coeffs)))
