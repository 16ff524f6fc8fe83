"""The independent checker's eq. (expABK) tests (:mod:`certify.checker.expbound`) run on
python-flint's exact integer matrices: the same algorithm on the same inputs, so the same
integers and the same accept / reject, ~20-50x faster at n = 32.

The checker stays stdlib-only (pure-Python integer loops) and is what ``certify verify`` runs;
the generator runs this mirror before a decision about eq. (expABK) may stand.  Why its
acceptance is the checker's (proofs/certificate-format.md, "The generator's mirror"):

* every matrix product, floor, shift and norm bound is the checker's own integer operation,
  computed by FLINT's ``fmpz_mat`` product instead of Python ``sum`` (exact either way), and
  every scalar step calls the checker's own functions (``rational.sqrt_up``, ``exp_pt``, ...);
* the one different algorithm is the decision "this symmetric integer matrix is positive
  semidefinite", a property of the matrix: the checker decides it exactly by fraction-free
  elimination, the mirror by an exact certificate when a float Cholesky finds one (a congruence
  X^T m X, X triangular with a non-zero integer diagonal, that is strictly diagonally dominant
  with a positive diagonal: then m is positive definite), an exact vector with v^T m v < 0 (then
  it is not PSD), and otherwise the checker's own elimination.  Both answer the same question
  exactly, so they agree.

tests/property/test_expb_mirror.py compares both paths on random evidence (the integers of
every step and the final answer); a tampered piece of evidence is rejected by both.
"""

from __future__ import annotations

import functools
import math
import operator
from collections.abc import Callable, Sequence
from fractions import Fraction
from itertools import repeat

import numpy as np
from flint import fmpq_mat, fmpz, fmpz_mat

from certify.checker import expbound as chk
from certify.checker import rational as R  # noqa: N812 - the checker's interval library
from certify.checker.exact import Mat, eye, is_psd_int, lin, scaled, tr
from certify.numeric.exact import qmat, to_fmpq

__all__ = ["IMat", "Enc", "up64", "psd_int", "psd_cut", "norm_bound", "inorm", "scaled", "imul",
           "mul", "step", "expm", "refuted", "lyapunov", "proved"]

K_BITS, ONE, PD_BITS = chk.K_BITS, chk.ONE, chk.PD_BITS
IMat = list[list[int]]
Enc = tuple[IMat, int]
ZEnc = tuple[fmpz_mat, int]  # an enclosure with its integers in FLINT
#: bits of the integer congruence X of the positive-definiteness certificate (relative to its
#: largest entry); the float factor it rounds has 53
_X_BITS = 64


def up64(q: Fraction) -> Fraction:
    """``expbound._up64``: q >= 0 rounded up to a multiple of 2^-64."""
    return Fraction(-(-q.numerator * (1 << 64) // q.denominator), 1 << 64)


def _z(m: Sequence[Sequence[int]]) -> fmpz_mat:
    return fmpz_mat([list(r) for r in m])


def _ints(z: fmpz_mat) -> IMat:
    return [[int(x) for x in r] for r in z.tolist()]


def _map(z: fmpz_mat, op: Callable[[fmpz, int], fmpz], k: int) -> fmpz_mat:
    """The entrywise op(z_ij, k) (a floor division or a right shift: floors, as in Python)."""
    e = z.entries()
    return fmpz_mat(z.nrows(), z.ncols(), list(map(op, e, repeat(k, len(e)))))


@functools.lru_cache(maxsize=8)
def _eye(n: int) -> fmpz_mat:
    """The n x n identity (shared: never mutated, every operation on it returns a new matrix)."""
    return fmpz_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])


def _ident(n: int, s: int) -> fmpz_mat:
    return _eye(n) * s


def imul(a: IMat, b: IMat) -> IMat:
    """The checker's integer product (``checker.exact.imul``), in C."""
    return _ints(_z(a) * _z(b))


def _floats(m: fmpz_mat, entries: Sequence[fmpz] | None = None) -> np.ndarray:
    """m / 2^s in binary64 for some s >= 0 (a float view that never overflows; heuristic only);
    ``entries``: m's entries (row-major) when the caller has them."""
    e = m.entries() if entries is None else entries
    s = max(0, int(max(map(abs, e), default=0)).bit_length() - 60)
    # float of an fmpz is that of the Python int (correctly rounded)
    return np.array([float(x >> s) for x in e] if s else list(map(float, e)),
                    dtype=float).reshape(m.nrows(), m.ncols())


def _pd_certificate(m: fmpz_mat, mf: np.ndarray) -> bool:
    """True when an exact congruence proves m positive definite (see the module docstring)."""
    try:
        with np.errstate(all="ignore"):  # an overflow shows as a non-finite top below
            L = np.linalg.cholesky(mf)
            X = np.triu(np.linalg.inv(L).T)  # X^T mf X ~ I, X upper triangular
    except np.linalg.LinAlgError:
        return False
    top = float(np.max(np.abs(X))) if X.size else 0.0
    if not math.isfinite(top) or top <= 0:
        return False
    n = m.nrows()
    Xi = np.rint(np.ldexp(X, _X_BITS - math.frexp(top)[1]))  # integers below 2^64: exact
    if any(Xi[i, i] == 0 for i in range(n)):
        return False
    Xz = fmpz_mat(n, n, list(map(int, Xi.ravel().tolist())))
    e = (Xz.transpose() * m * Xz).entries()  # N, row-major (fmpz: exact, like ints)
    a = list(map(abs, e))
    # N_ii > sum_{j != i} |N_ij| (>= 0, so N_ii > 0) for every row i
    return all(e[i * n + i] > sum(a[i * n:(i + 1) * n]) - a[i * n + i] for i in range(n))


def _not_psd_certificate(m: fmpz_mat, mf: np.ndarray) -> bool:
    """True when an exact integer v has v^T m v < 0 (v from the float eigenvector)."""
    try:
        w, V = np.linalg.eigh(mf)
    except np.linalg.LinAlgError:
        return False
    if not (np.isfinite(w).all() and np.isfinite(V).all()) or w[0] >= 0:
        return False
    v = V[:, 0]
    k = 60 - math.frexp(float(np.max(np.abs(v))))[1]
    vz = fmpz_mat(len(v), 1, [int(x) for x in np.rint(np.ldexp(v, k))])
    return bool((vz.transpose() * m * vz)[0, 0] < 0)


def _psd_z(m: fmpz_mat, entries: Sequence[fmpz] | None = None) -> bool:
    """Exactly ``checker.exact.is_psd_int`` of m, by exact certificates when floats find them
    (``entries``: m's entries, row-major, when the caller has them)."""
    n = m.nrows()
    if n == 0 or m != m.transpose():
        return is_psd_int(_ints(m))
    mf = _floats(m, entries)
    if np.isfinite(mf).all():
        if _pd_certificate(m, mf):
            return True
        if _not_psd_certificate(m, mf):
            return False
    return is_psd_int(_ints(m))


def psd_int(m: IMat) -> bool:
    """Exactly ``checker.exact.is_psd_int(m)`` (a non-symmetric m: that function itself)."""
    return _psd_z(_z(m)) if m else is_psd_int(m)


def is_psd(s: Mat) -> bool:
    """``checker.exact.is_psd`` (symmetric rational matrix) through :func:`psd_int`."""
    n = len(s)
    if any(s[i][j] != s[j][i] for i in range(n) for j in range(n)):
        return False
    return psd_int(scaled(s)[0])


def norm_bound(m: Mat) -> Fraction:
    """``expbound.norm_bound``, on the integers of m times its common denominator."""
    mi, d = scaled(m)
    r = max(sum(abs(x) for x in row) for row in mi)
    c = max(sum(abs(x) for x in col) for col in zip(*mi, strict=True))
    f = sum(x * x for row in mi for x in row)
    return R.sqrt_up(Fraction(min(f, r * c), d * d))


def _inorm_z(z: fmpz_mat, gram: fmpz_mat | None = None) -> int:
    """``expbound._inorm``: isqrt(min(Frobenius^2, |z|_1 |z|_inf)) + 1 (``gram``: z^T z when
    known, whose trace is the Frobenius^2, the same integer)."""
    n, c = z.nrows(), z.ncols()
    e = z.entries()  # row-major, fmpz: exact, like ints (and no conversion of each entry)
    f = sum(map(operator.mul, e, e)) if gram is None else sum(gram[j, j] for j in range(c))
    a = list(map(abs, e))
    rc = max(sum(a[i * c:(i + 1) * c]) for i in range(n)) * max(sum(a[j::c]) for j in range(c))
    return math.isqrt(int(min(f, rc))) + 1


def inorm(m: IMat) -> int:
    """``expbound._inorm``."""
    return _inorm_z(_z(m))


def _mul_z(a: ZEnc, b: ZEnc, nb: int | None = None) -> ZEnc:
    """``expbound._mul`` (``nb``: _inorm of b's matrix when known); a norm that a zero radius
    multiplies is not computed (the sum is the same), nor twice for a square (B is A)."""
    (A, ra), (B, rb) = a, b
    C = _map(A * B, operator.rshift, K_BITS)
    na = _inorm_z(A) if rb else 0
    if nb is None and B is A and rb:
        nb = na
    nb = (_inorm_z(B) if nb is None else nb) if ra else 0
    return C, -(-(na * rb + ra * nb + ra * rb) // ONE) + A.nrows()


def mul(a: Enc, b: Enc) -> Enc:
    """``expbound._mul``: the product of enclosures, each entry floored at 2^-K."""
    C, r = _mul_z((_z(a[0]), a[1]), (_z(b[0]), b[1]))
    return _ints(C), r


def _step_z(G: Mat, h: Fraction) -> ZEnc:
    n = len(G)
    g = norm_bound(G) * h
    if g > 1:
        raise ValueError("time step too large for the Taylor step (|G h| > 1)")
    Gi, dG = scaled(G)
    den, Xz = dG * h.denominator, _z(Gi) * h.numerator
    term = total = _ident(n, ONE)
    fact, j, rem = 1, 0, Fraction(1)
    while rem * ONE > 1:
        j += 1
        fact *= j
        term = _map(term * Xz, operator.floordiv, den * j)
        total += term
        rem = g ** (j + 1) / (fact * (j + 1)) / (1 - g / (j + 2))
    return total, math.ceil(rem * ONE) + 3 * n * j + n


def step(G: Mat, h: Fraction) -> Enc:
    """``expbound.step``: e^{Gh} by the fixed-point Taylor sum (|G h| <= 1)."""
    z, r = _step_z(G, h)
    return _ints(z), r


def _expm_z(G: Mat, t: Fraction) -> ZEnc:
    n = len(G)
    j, nb = 0, norm_bound(G)
    while nb * t / (1 << j) > Fraction(1, 2):
        j += 1
    e = _step_z(G, t / (1 << j)) if t else (_ident(n, ONE), 0)
    for _ in range(j):
        e = _mul_z(e, e)
    return e


def expm(G: Mat, t: Fraction) -> Enc:
    """``expbound.expm``: e^{Gt} by scaling and squaring."""
    z, r = _expm_z(G, t)
    return _ints(z), r


def refuted(G: Mat, M: Fraction, t: Fraction, v: list[Fraction], strict: bool = True) -> bool:
    """``expbound.refuted``: |e^{Gt} v| > M |v| (strict) or >= M |v| proved."""
    if M <= 0:
        return any(v)
    Em, rad = _expm_z(G, t)
    dv = math.lcm(*(Fraction(x).denominator for x in v))
    vz = fmpz_mat(len(v), 1, [int(Fraction(x) * dv) for x in v])
    ev = Fraction(int(sum(x * x for x in (Em * vz).entries())), dv * dv * ONE * ONE)
    nv2 = sum((Fraction(x) * x for x in v), Fraction(0))
    lo = R.isqrt_iv(R.iv(ev))[0] - Fraction(rad, ONE) * R.sqrt_up(nv2) if rad else None
    if nv2 == 0 or (lo is not None and lo <= 0):
        return False
    lo2 = ev if lo is None else lo * lo
    return lo2 > M * M * nv2 if strict else lo2 >= M * M * nv2


def _psd_cut_z(d: int, q: fmpz_mat) -> bool:
    """``expbound._psd_cut`` on FLINT integers: the entries of m = d I - q (row-major), cut by
    s bits and n I subtracted, form the matrix tested (its float view from the same entries)."""
    n = q.nrows()
    e = (-q).entries()
    for k in range(0, n * n, n + 1):  # the diagonal
        e[k] += d
    top = int(max(map(abs, e))).bit_length()
    s = max(0, top - PD_BITS)
    if s:
        e = list(map(operator.rshift, e, repeat(s, len(e))))
        for k in range(0, n * n, n + 1):
            e[k] -= n
    return _psd_z(fmpz_mat(n, n, e), e)


def psd_cut(d: int, q: IMat) -> bool:
    """``expbound._psd_cut``: d I - q >= 0, tested on its cut to PD_BITS bits."""
    return _psd_cut_z(d, _z(q))


def _qmul(a: Mat, b: Mat) -> Mat:
    """The exact rational product (``checker.exact.matmul``) through integers over a common
    denominator."""
    (ai, da), (bi, db) = scaled(a), scaled(b)
    return [[Fraction(x, da * db) for x in r] for r in imul(ai, bi)]


def lyapunov(G: Mat, P: Mat, c_lo: Fraction, c_hi: Fraction, M: Fraction) -> bool:
    """``expbound.lyapunov``: one Lyapunov matrix bounds |e^{Gt}| by sqrt(c_hi / c_lo) <= M."""
    n, zero = len(G), eye(len(G), Fraction(0))
    return (tr(P) == P and c_lo > 0 and c_hi <= M * M * c_lo
            and is_psd(lin(P, eye(n, c_lo), Fraction(-1)))
            and is_psd(lin(eye(n, c_hi), P, Fraction(-1)))
            and is_psd(lin(zero, lin(_qmul(tr(G), P), _qmul(P, G)), Fraction(-1))))


def _tail_p(Ez: fmpz_mat, rad: int, Pi: Mat, P: Mat, c: tuple[Fraction, ...],
            M: Fraction) -> bool:
    """``expbound._tail_p``: the P-norm tail test at the end of the partition."""
    pi_norm, c_lo, c_hi = c
    mu = R.isqrt_iv(R.iv(c_lo))[0] * (M - pi_norm) - R.sqrt_up(c_hi) * Fraction(rad, ONE)
    if mu <= 0:
        return False
    (Ps, dP), (Qs, dQ) = scaled(Pi), scaled(P)
    X = Ez * dP - _z(Ps) * ONE
    d = math.floor(mu * mu * (ONE * dP) ** 2 * dQ)
    return _psd_cut_z(d, X.transpose() * (_z(Qs) * X))


def _is_square_of_fractions(m: object, n: int) -> bool:
    return isinstance(m, list) and len(m) == n and all(
        isinstance(r, list) and len(r) == n and all(type(x) is Fraction for x in r) for r in m)


def _psd_q(m: fmpq_mat) -> bool:
    """``checker.exact.is_psd`` of the rational matrix m: symmetric, and its integer multiple by
    the lcm of the denominators (``numer_denom``, as ``is_psd`` scales) positive semidefinite."""
    if m != m.transpose():
        return False
    return _psd_z(m.numer_denom()[0])


def _preconditions(G: Mat, ev: dict[str, object]) -> bool:
    """The projector, |Pi| and Lyapunov conditions at the start of ``expbound.proved``, in
    FLINT's exact rationals (the same matrices, the same answers); evidence of another shape
    or type goes through the checker's own list arithmetic, which raises as the checker does."""
    n = len(G)
    Pi, P = ev["Pi"], ev["P"]
    pi_norm, c_lo, c_hi = ev["pi_norm"], ev["c_lo"], ev["c_hi"]
    if not (n and all(_is_square_of_fractions(m, n) for m in (G, Pi, P))
            and all(type(x) is Fraction for x in (pi_norm, c_lo, c_hi))):
        return _preconditions_lists(G, ev)
    assert isinstance(Pi, list) and isinstance(P, list)
    assert isinstance(pi_norm, Fraction) and isinstance(c_lo, Fraction)
    assert isinstance(c_hi, Fraction)
    Gq, Piq, Pq = qmat(G), qmat(Pi), qmat(P)
    zero, one = fmpq_mat(n, n), fmpq_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])
    Gh = Gq - Piq
    checks = (  # all five evaluated, as in the checker
        Piq * Piq == Piq and Gq * Piq == zero and Piq * Gq == zero,
        pi_norm >= 0 and _psd_q(one * to_fmpq(pi_norm * pi_norm) - Piq.transpose() * Piq),
        c_lo > 0 and _psd_q(Pq - one * to_fmpq(c_lo)),
        _psd_q(one * to_fmpq(c_hi) - Pq),
        _psd_q(-(Gh.transpose() * Pq + Pq * Gh)),
    )
    return all(checks)


def _preconditions_lists(G: Mat, ev: dict[str, object]) -> bool:
    """:func:`_preconditions` on the checker's list matrices (any evidence)."""
    n = len(G)
    Pi, P = ev["Pi"], ev["P"]
    pi_norm, c_lo, c_hi = ev["pi_norm"], ev["c_lo"], ev["c_hi"]
    assert isinstance(Pi, list) and isinstance(P, list)
    assert isinstance(pi_norm, Fraction) and isinstance(c_lo, Fraction)
    assert isinstance(c_hi, Fraction)
    zero = eye(n, Fraction(0))
    Gh = lin(G, Pi, Fraction(-1))
    checks = (  # all five evaluated, as in the checker (a malformed one raises the same way)
        _qmul(Pi, Pi) == Pi and _qmul(G, Pi) == zero and _qmul(Pi, G) == zero,
        pi_norm >= 0 and is_psd(lin(eye(n, pi_norm * pi_norm), _qmul(tr(Pi), Pi),
                                     Fraction(-1))),
        c_lo > 0 and is_psd(lin(P, eye(n, c_lo), Fraction(-1))),
        is_psd(lin(eye(n, c_hi), P, Fraction(-1))),
        is_psd(lin(zero, lin(_qmul(tr(Gh), P), _qmul(P, Gh)), Fraction(-1))),
    )
    return all(checks)


def proved(G: Mat, M: Fraction, ev: dict[str, object]) -> bool:
    """``expbound.proved``: the partition evidence proves |e^{Gt}| <= M for all t >= 0.

    Line by line the checker's function (its docstring derives the test), with the integer
    matrices held in FLINT and the PSD decisions taken by :func:`psd_int`'s certificates."""
    if not _preconditions(G, ev):
        return False
    n = len(G)
    Pi, P, segments = ev["Pi"], ev["P"], ev["segments"]
    pi_norm, c_lo, c_hi = ev["pi_norm"], ev["c_lo"], ev["c_hi"]
    assert isinstance(Pi, list) and isinstance(P, list) and isinstance(segments, list)
    assert isinstance(pi_norm, Fraction) and isinstance(c_lo, Fraction)
    assert isinstance(c_hi, Fraction)
    one = ONE
    kappa = up64(R.sqrt_up(c_hi / c_lo))
    K_up = up64(pi_norm + kappa * norm_bound(lin(eye(n), Pi, Fraction(-1))))
    Gi, dG = scaled(G)
    G2z = _z(Gi) * _z(Gi)
    Ps, dP = scaled(Pi)
    PsO = _z(Ps) * one
    pi_zero = not any(x for r in Ps for x in r)  # then E - Pi is E: its norm is E's
    g = up64(norm_bound(G))
    Ez, acc = _ident(n, one), 0
    need: Fraction | None = None
    known: list[object] = [None, 0, None]  # (the current E, _inorm of E, E^T E)

    def gram_e() -> fmpz_mat:
        if known[0] is not Ez:
            known[:] = [Ez, None, Ez.transpose() * Ez]
        g2 = known[2]
        assert isinstance(g2, fmpz_mat)
        return g2

    def inorm_e() -> int:
        if known[0] is not Ez or known[1] is None:
            known[1] = _inorm_z(Ez, gram_e())
        n_e = known[1]
        assert isinstance(n_e, int)
        return n_e

    def rad_of(a: int) -> int:
        return -(-K_up.numerator * a // K_up.denominator)

    def below(m: Fraction) -> bool:  # E^T E of the current E, formed once (inorm_e's trace)
        return m > 0 and _psd_cut_z(math.floor(m * m * one * one), gram_e())

    def tail(rad: int) -> bool:
        dif = inorm_e() if pi_zero else _inorm_z(Ez * dP - PsO)
        return pi_norm + kappa * (Fraction(dif, one * dP) + Fraction(rad, one)) <= M

    steps: dict[Fraction, ZEnc] = {}
    for h, count in segments:
        if h <= 0 or count < 0 or g * h > R.MAX_EXP_ARG:
            return False
        S = steps[h] = steps.get(h) or (_mul_z(steps[h / 2], steps[h / 2]) if h / 2 in steps
                                        else _expm_z(G, h))
        egh = K_up if g * h > 64 else min(K_up, up64(R.exp_pt(g * h)[1]))
        for _ in range(count):
            rad = rad_of(acc)
            if tail(rad):
                return need is None or below(need)
            r = h * h / 8 * egh * (Fraction(_inorm_z(G2z * Ez), dG * dG * one)
                                   + g * g * Fraction(rad, one))
            En, local = _mul_z(S, (Ez, 0), inorm_e())
            acc += local
            m = M - r - Fraction(rad_of(acc), one)
            if not below(m if need is None else min(m, need)):
                return False
            Ez, need = En, m
    rad = rad_of(acc)
    if need is not None and not below(need):
        return False
    return tail(rad) or _tail_p(Ez, rad, Pi, P, (pi_norm, c_lo, c_hi), M)
