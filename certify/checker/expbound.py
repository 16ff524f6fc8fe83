"""Check |e^{(A+BK)t}| <= M_sigma e^{-sigma t} for all t >= 0 (eq. expABK) from a certificate hint.

With G = A + BK + sigma I the claim is |e^{Gt}| <= M for all t >= 0.  Matrix enclosures are
(mid, rad): a dyadic rational matrix and a bound on the 2-norm of the error.  Evidence:

* ``counterexample`` {t, v}: |e^{Gt} v| > M |v| refutes the claim.
* ``proof`` {Pi, pi_norm, P, c_lo, c_hi, segments}: a spectral projector and a Lyapunov matrix
  bound the tail, see :func:`proved`.  Until the tail test passes at some t_k, every [t_k, t_k + h] of the
  partition (segments: [h, count], ...) is covered by a second-order Taylor test: with
  e^{Gs}E = E + sGE + R(s), |R| <= s^2/2 |G|^2 e^{|G|h} |E|, the matrix
  m^2 I - E^T E - s E^T (G + G^T) E - s^2 |GE|^2 I is affine in s up to the scalar term, so it is
  PSD on [0, h] iff it is PSD at s = 0 and s = h.
"""

from __future__ import annotations

import math
from fractions import Fraction

from . import rational as R
from .exact import Mat, eye, fro2, is_psd, lin, matmul, tr

K_BITS = 128  # dyadic granularity of matrix midpoints
Enc = tuple[Mat, Fraction]


def _round(m: Mat) -> Enc:
    n = len(m)
    s = 1 << K_BITS
    mid = [[Fraction(x.numerator * s // x.denominator, s) for x in r] for r in m]
    return mid, Fraction(n * len(m[0]), s)


def _norm(m: Mat) -> Fraction:
    """An upper bound of the 2-norm: min(Frobenius, sqrt(|m|_1 |m|_inf))."""
    r = max(sum(abs(x) for x in row) for row in m)
    c = max(sum(abs(x) for x in col) for col in zip(*m, strict=True))
    return R.sqrt_up(min(fro2(m), r * c))


def _mul(a: Enc, b: Enc) -> Enc:
    mid, err = _round(matmul(a[0], b[0]))
    return mid, R.rup(_norm(a[0]) * b[1] + a[1] * _norm(b[0]) + a[1] * b[1] + err)


def step(G: Mat, h: Fraction) -> Enc:
    """Enclosure of e^{Gh} for |Gh| <= 1: Taylor sum up to the degree d at which the remainder
    g^(d+1)/(d+1)! / (1 - g/(d+2)) is below 2^-K (g an upper bound of |Gh|)."""
    n = len(G)
    gh = [[x * h for x in r] for r in G]
    g = _norm(gh)
    if g > 1:
        raise ValueError("time step too large for the Taylor step (|G h| > 1)")
    term, total = eye(n), eye(n)
    fact, j, rem = 1, 0, Fraction(1)
    while rem * (1 << K_BITS) > 1:
        j += 1
        fact *= j
        term = _round(matmul(term, gh))[0]
        total = lin(total, term, Fraction(1, fact))
        rem = g ** (j + 1) / (fact * (j + 1)) / (1 - g / (j + 2))
    mid, err = _round(total)
    # rounded term j is off by <= j n 2^-K (2-norm, g <= 1), and sum_j j / j! = e < 3
    return mid, R.rup(rem + err + Fraction(3 * n, 1 << K_BITS))


def expm(G: Mat, t: Fraction) -> Enc:
    """Enclosure of e^{Gt}, t >= 0, by scaling and squaring."""
    n = len(G)
    if t == 0:
        return eye(n), Fraction(0)
    j = 0
    while _norm(G) * t / (1 << j) > Fraction(1, 2):
        j += 1
    e = step(G, t / (1 << j))
    for _ in range(j):
        e = _mul(e, e)
    return e


def refuted(G: Mat, M: Fraction, t: Fraction, v: list[Fraction], strict: bool = True) -> bool:
    """True when |e^{Gt} v| > M |v| (strict) or >= M |v| is proved."""
    mid, rad = expm(G, t)
    ev = matmul(mid, [[x] for x in v])
    nv2 = sum((x * x for x in v), Fraction(0))
    if nv2 == 0:
        return False
    if rad == 0 and M >= 0:  # t = 0: exact
        return fro2(ev) > M * M * nv2 if strict else fro2(ev) >= M * M * nv2
    lo = R.isqrt_iv(R.iv(fro2(ev)))[0] - rad * R.sqrt_up(nv2)
    return lo > 0 and (lo * lo > M * M * nv2 if strict else lo * lo >= M * M * nv2)


def _inorm(m: list[list[int]]) -> int:
    """Upper bound of the 2-norm of an integer matrix: isqrt(min(Frobenius^2, |m|_1 |m|_inf))+1."""
    f = sum(x * x for r in m for x in r)
    rc = max(sum(abs(x) for x in r) for r in m) * max(sum(abs(x) for x in c) for c in zip(*m))
    return math.isqrt(min(f, rc)) + 1


def _imul(a: list[list[int]], b: list[list[int]]) -> list[list[int]]:
    bt = list(zip(*b, strict=True))
    return [[sum(x * y for x, y in zip(r, c, strict=True)) for c in bt] for r in a]


def _psd_int(m: list[list[int]]) -> bool:
    """is_psd for a symmetric integer matrix, fraction-free: the Schur complement is scaled by the
    positive pivot (p a_ij - a_ik a_kj), which keeps positive semidefiniteness."""
    n = len(m)
    a = [list(r) for r in m]
    for k in range(n):
        p = a[k][k]
        if p < 0:
            return False
        if p == 0:
            if any(a[k][j] for j in range(k + 1, n)):
                return False
            continue
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                a[i][j] = p * a[i][j] - a[i][k] * a[k][j]
        d = 0
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                d = math.gcd(d, a[i][j])
        if d > 1:
            for i in range(k + 1, n):
                for j in range(k + 1, n):
                    a[i][j] //= d
    return True


def _up64(q: Fraction) -> Fraction:
    """q rounded up to a multiple of 2^-64 (q >= 0): keeps the scalar factors small."""
    return Fraction(-(-q.numerator * (1 << 64) // q.denominator), 1 << 64)


def _scaled(m: Mat) -> tuple[list[list[int]], int]:
    """m = mi / d with integers (d the lcm of the denominators)."""
    d = 1
    for r in m:
        for x in r:
            d = d * x.denominator // math.gcd(d, x.denominator)
    return [[int(x * d) for x in r] for r in m], d


def proved(G: Mat, M: Fraction, ev: dict[str, object]) -> bool:
    """True when the evidence proves |e^{Gt}| <= M for all t >= 0.

    ev: Pi (Pi^2 = Pi, G Pi = Pi G = 0), pi_norm (pi_norm^2 I - Pi^T Pi >= 0), P, c_lo, c_hi
    (Gh = G - Pi: -(Gh^T P + P Gh) >= 0, c_lo I <= P <= c_hi I, so |e^{Gh s}| <= sqrt(c_hi/c_lo)
    and e^{Gt} = Pi + e^{Gh (t - t_k)} (e^{G t_k} - Pi) for t >= t_k), segments [(h, count)].
    Inside the loop matrices are integers over 2^K (E = Em / 2^K, |error|_2 <= rad / 2^K).
    """
    n = len(G)
    Pi, P = ev["Pi"], ev["P"]
    pi_norm, c_lo, c_hi = ev["pi_norm"], ev["c_lo"], ev["c_hi"]
    segments = ev["segments"]
    assert isinstance(Pi, list) and isinstance(P, list) and isinstance(segments, list)
    assert isinstance(pi_norm, Fraction) and isinstance(c_lo, Fraction)
    assert isinstance(c_hi, Fraction)
    zero = eye(n, Fraction(0))
    Gh = lin(G, Pi, Fraction(-1))
    checks = (
        matmul(Pi, Pi) == Pi and matmul(G, Pi) == zero and matmul(Pi, G) == zero,
        pi_norm >= 0 and is_psd(lin(eye(n, pi_norm * pi_norm), matmul(tr(Pi), Pi), Fraction(-1))),
        c_lo > 0 and is_psd(lin(P, eye(n, c_lo), Fraction(-1))),
        is_psd(lin(eye(n, c_hi), P, Fraction(-1))),
        is_psd(lin(zero, lin(matmul(tr(Gh), P), matmul(P, Gh)), Fraction(-1))),
    )
    if not all(checks):
        return False
    one = 1 << K_BITS
    kappa = _up64(R.sqrt_up(c_hi / c_lo))
    Gi, dG = _scaled(G)
    Ps, dP = _scaled(Pi)
    Pis = [[x * one for x in r] for r in Ps]
    GGt = [[Gi[i][j] + Gi[j][i] for j in range(n)] for i in range(n)]
    g = _up64(_norm(G))
    Em, rad = [[one * int(i == j) for j in range(n)] for i in range(n)], 0
    for h, count in segments:
        if h <= 0 or count < 0:
            return False
        try:
            smid, srad_q = step(G, h)
        except ValueError:
            return False
        Sm = [[int(x * one) for x in r] for r in smid]  # exact: smid is dyadic over 2^K
        srad = math.ceil(srad_q * one)
        nS = _inorm(Sm)
        egh = _up64(R.exp_pt(g * h)[1])
        hn, hd = h.numerator, h.denominator
        for _ in range(count):
            nE = _inorm(Em)
            # tail: |Pi| + kappa |E - Pi| <= M
            dif = [[Em[i][j] * dP - Pis[i][j] for j in range(n)] for i in range(n)]
            if pi_norm + kappa * (Fraction(_inorm(dif), one * dP) + Fraction(rad, one)) <= M:
                return True
            # interval [t_k, t_k + h]: second-order test at s = 0 and s = h
            r = h * h / 2 * g * g * egh * Fraction(nE, one)
            m = M - egh * Fraction(rad, one) - r
            if m <= 0:
                return False
            ge = _imul(Gi, Em)
            s0 = m * m - h * h * Fraction(sum(x * x for row in ge for x in row), dG * dG * one * one)
            ete = _imul([list(c) for c in zip(*Em)], Em)
            q = _imul([list(c) for c in zip(*Em)], _imul(GGt, Em))
            base = math.floor(s0 * one * one)
            l0 = [[(base if i == j else 0) - ete[i][j] for j in range(n)] for i in range(n)]
            base1 = math.floor(s0 * one * one * dG * hd)
            l1 = [[(base1 if i == j else 0) - ete[i][j] * dG * hd - hn * q[i][j]
                   for j in range(n)] for i in range(n)]
            if not (_psd_int(l0) and _psd_int(l1)):
                return False
            # E <- E S, rounding down: entry errors < 1 ulp, 2-norm < n ulps
            Em = [[x >> K_BITS for x in row] for row in _imul(Em, Sm)]
            rad = -(-(nE * srad + rad * nS + rad * srad) // one) + n
    dif = [[Em[i][j] * dP - Pis[i][j] for j in range(n)] for i in range(n)]
    return pi_norm + kappa * (Fraction(_inorm(dif), one * dP) + Fraction(rad, one)) <= M
