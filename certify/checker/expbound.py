"""Check |e^{(A+BK)t}| <= M_sigma e^{-sigma t} for all t >= 0 (eq. expABK) from a certificate hint.

With G = A + BK + sigma I the claim is |e^{Gt}| <= M for all t >= 0.  Matrix enclosures are
(mid, rad): a dyadic rational matrix and a bound on the 2-norm of the error.  Evidence:

* ``counterexample`` {t, v}: |e^{Gt} v| > M |v| refutes the claim.
* ``proof`` {Pi, pi_norm, P, c_lo, c_hi, segments}: a projector and a Lyapunov matrix bound the
  tail; before, each piece passes the chord test of :func:`proved` (certificate-format.md).
"""

from __future__ import annotations

import math
from fractions import Fraction

from . import rational as R  # noqa: N812 - R is the interval library, as in the docs
from .exact import Mat, eye, fro2, imul, is_psd, is_psd_int, lin, matmul, scaled, tr

K_BITS = 128  # matrices are integers over 2^K: E = Em / 2^K, |E - true|_2 <= rad / 2^K
PD_BITS = 64  # significant bits the PSD tests of the partition keep (see _psd_cut)
ONE = 1 << K_BITS
IMat = list[list[int]]
Enc = tuple[IMat, int]


def _sq(m: IMat) -> int:  # min(|m|_F^2, |m|_1 |m|_inf) >= |m|_2^2, m an integer matrix
    rc = max(sum(map(abs, r)) for r in m) * max(sum(map(abs, c)) for c in zip(*m, strict=True))
    return min(sum(x * x for r in m for x in r), rc)


def norm_bound(m: Mat) -> Fraction:
    """An upper bound of the 2-norm: sqrt(min(Frobenius^2, |m|_1 |m|_inf)), on d m integer."""
    mi, d = scaled(m)
    return R.sqrt_up(Fraction(_sq(mi), d * d))


def _inorm(m: IMat) -> int:
    """The same bound for an integer matrix, rounded up to an integer."""
    return math.isqrt(_sq(m)) + 1


def _mul(a: Enc, b: Enc) -> Enc:
    """Product of enclosures; flooring each entry costs < 1 ulp, so < n ulps in 2-norm."""
    (A, ra), (B, rb) = a, b
    C = [[x >> K_BITS for x in r] for r in imul(A, B)]
    return C, -(-(_inorm(A) * rb + ra * _inorm(B) + ra * rb) // ONE) + len(A)


def step(G: Mat, h: Fraction) -> Enc:
    """Enclosure of e^{Gh} for |Gh| <= 1 in fixed point: T_j = floor(T_{j-1} X / j), X = Gh, is
    X^j / j! up to e_j, |e_j| <= |e_{j-1}| g / j + n ulps < 3n ulps (g >= |Gh|, g <= 1), summed
    up to the degree d at which the remainder g^(d+1)/(d+1)! / (1 - g/(d+2)) is below 2^-K."""
    n = len(G)
    g = norm_bound(G) * h
    if g > 1:
        raise ValueError("time step too large for the Taylor step (|G h| > 1)")
    Gi, dG = scaled(G)
    den, Xt = dG * h.denominator, [[x * h.numerator for x in c] for c in zip(*Gi, strict=True)]
    term = [[ONE * int(i == k) for k in range(n)] for i in range(n)]  # T_j^T, X^T = Xt / den:
    total = [list(r) for r in term]  # T_j^T = floor(X^T T_(j-1)^T / j), sparse rows of X^T
    fact, j, rem = 1, 0, Fraction(1)
    while rem * ONE > 1:
        j += 1
        fact *= j
        term = [[x // (den * j) for x in r] for r in imul(Xt, term)]
        total = [list(map(int.__add__, r, q)) for r, q in zip(total, term, strict=True)]
        rem = g ** (j + 1) / (fact * (j + 1)) / (1 - g / (j + 2))
    return [list(c) for c in zip(*total, strict=True)], math.ceil(rem * ONE) + 3 * n * j + n


def expm(G: Mat, t: Fraction) -> Enc:
    """Enclosure of e^{Gt}, t >= 0, by scaling and squaring."""
    n = len(G)
    j, nb = 0, norm_bound(G)
    while nb * t / (1 << j) > Fraction(1, 2):
        j += 1
    e = step(G, t / (1 << j)) if t else ([[ONE * int(i == k) for k in range(n)]
                                          for i in range(n)], 0)
    for _ in range(j):
        e = _mul(e, e)
    return e


def refuted(G: Mat, M: Fraction, t: Fraction, v: list[Fraction], strict: bool = True) -> bool:
    """True when |e^{Gt} v| > M |v| (strict) or >= M |v| is proved."""
    if M <= 0:  # e^{Gt} is invertible: |e^{Gt} v| > 0 >= M |v| for every v != 0
        return any(v)
    Em, rad = expm(G, t)
    ev = fro2(matmul([[Fraction(x) for x in r] for r in Em], [[x] for x in v])) / (ONE * ONE)
    nv2 = sum((x * x for x in v), Fraction(0))
    lo = R.isqrt_iv(R.iv(ev))[0] - Fraction(rad, ONE) * R.sqrt_up(nv2) if rad else None
    if nv2 == 0 or (lo is not None and lo <= 0):
        return False
    lo2 = ev if lo is None else lo * lo  # t = 0: exact
    return lo2 > M * M * nv2 if strict else lo2 >= M * M * nv2


def _psd_cut(d: int, q: list[list[int]]) -> bool:
    """d I - q >= 0 (q symmetric, integer), tested on m = d I - q cut to PD_BITS bits:
    m = 2^s r + e with 0 <= e_ij < 2^s, |e|_2 <= n 2^s, so r - n I >= 0 proves m >= 0."""
    m = [[(d if i == j else 0) - x for j, x in enumerate(r)] for i, r in enumerate(q)]
    n, s = len(m), max(0, max(abs(x) for r in m for x in r).bit_length() - PD_BITS)
    return is_psd_int([[(x >> s) - (n if i == j and s else 0) for j, x in enumerate(r)]
                       for i, r in enumerate(m)])


def _up64(q: Fraction) -> Fraction:
    """q rounded up to a multiple of 2^-64 (q >= 0): keeps the scalar factors small."""
    return Fraction(-(-q.numerator * (1 << 64) // q.denominator), 1 << 64)


def jordan(G: Mat, c: Fraction | None, v: list[Fraction]) -> bool:
    """N^2 v = 0 != N v for N = G (c None) or N = G^2 + c I (c > 0): v's minimal polynomial is
    x^2 or (x^2 + c)^2, a double root on the imaginary axis, so |e^{Gt} v| is unbounded (S = inf,
    proofs/exp-bound-evidence.md) and eq. (expABK) fails for every M_sigma."""
    n = len(G)
    if len(v) != n or (c is not None and c <= 0):
        return False
    N = G if c is None else lin(matmul(G, G), eye(n, c))
    u = matmul(N, [[x] for x in v])
    return any(r[0] for r in u) and not any(r[0] for r in matmul(N, u))


def dissipative(G: Mat) -> bool:
    """-(G + G^T) >= 0 exactly: d/dt |e^{Gt} x|^2 = x^T (G + G^T) x <= 0 along solutions, so
    |e^{Gt}| <= 1 = |e^{G 0}| for all t >= 0 (proofs/exp-bound-evidence.md, dissipative case)."""
    return is_psd(lin(eye(len(G), Fraction(0)), lin(G, tr(G)), Fraction(-1)))


def lyapunov(G: Mat, P: Mat, c_lo: Fraction, c_hi: Fraction, M: Fraction) -> bool:
    """P = P^T, c_lo I <= P <= c_hi I (c_lo > 0), G^T P + P G <= 0 and c_hi <= M^2 c_lo: then
    x^T P x never increases along x' = G x, so |e^{Gt}| <= sqrt(c_hi / c_lo) <= M, t >= 0."""
    n, zero = len(G), eye(len(G), Fraction(0))
    return (tr(P) == P and c_lo > 0 and c_hi <= M * M * c_lo
            and is_psd(lin(P, eye(n, c_lo), Fraction(-1)))
            and is_psd(lin(eye(n, c_hi), P, Fraction(-1)))
            and is_psd(lin(zero, lin(matmul(tr(G), P), matmul(P, G)), Fraction(-1))))


def _tail_p(Em: IMat, rad: int, Pi: Mat, P: Mat, c: tuple[Fraction, ...], M: Fraction) -> bool:
    """The P-norm tail test (end of the partition): for t >= T, |e^{Gt}| <= pi_norm +
    |P^(1/2)(e^{GT} - Pi)| / sqrt(c_lo) <= pi_norm + (sqrt(lambda_max(X^T P X)) + sqrt(c_hi)
    rad) / sqrt(c_lo), X = E - Pi (|.|_P never increases along x' = (G - Pi) x)."""
    pi_norm, c_lo, c_hi = c
    mu = R.isqrt_iv(R.iv(c_lo))[0] * (M - pi_norm) - R.sqrt_up(c_hi) * Fraction(rad, ONE)
    if mu <= 0:
        return False
    (Ps, dP), (Qs, dQ) = scaled(Pi), scaled(P)
    X = [[Em[i][j] * dP - Ps[i][j] * ONE for j in range(len(Em))] for i in range(len(Em))]
    xpx = imul([list(c) for c in zip(*X, strict=True)], imul(Qs, X))  # / (ONE dP)^2 dQ
    d = math.floor(mu * mu * (ONE * dP) ** 2 * dQ)
    return _psd_cut(d, xpx)


def proved(G: Mat, M: Fraction, ev: dict[str, object]) -> bool:
    """True when the evidence proves |e^{Gt}| <= M for all t >= 0.

    ev: Pi (Pi^2 = Pi, G Pi = Pi G = 0), pi_norm (pi_norm^2 I - Pi^T Pi >= 0), P, c_lo, c_hi
    (Gh = G - Pi: -(Gh^T P + P Gh) >= 0, c_lo I <= P <= c_hi I, so |e^{Gh s}| <= sqrt(c_hi/c_lo)
    and e^{Gt} = Pi + e^{Gh (t - t_k)} (e^{G t_k} - Pi) for t >= t_k), segments [(h, count)].
    Matrices are integers over 2^K (E = Em / 2^K).  K_up = pi_norm + kappa |I - Pi| >=
    sup_u |e^{Gu}| carries the local errors forward: e^{G t_k} - E_k = sum_i e^{G (t_k - t_i)}
    local_i.  Piece [t_k, t_k + h]: the chord L of f(s) = e^{G(t_k + s)} has a convex norm,
    |L| <= max(|f(0)|, |f(h)|), and |f - L| <= h^2/8 sup |f''| (f''(u) = e^{Gu} G^2 f(0)).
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
    one = ONE
    kappa = _up64(R.sqrt_up(c_hi / c_lo))
    K_up = _up64(pi_norm + kappa * norm_bound(lin(eye(n), Pi, Fraction(-1))))
    Gi, dG = scaled(G)
    G2i = imul(Gi, Gi)  # G^2 = G2i / dG^2
    Ps, dP = scaled(Pi)
    g = _up64(norm_bound(G))
    Em, acc = [[one * int(i == j) for j in range(n)] for i in range(n)], 0
    need: Fraction | None = None  # the previous piece's bound on the current end point

    def rad_of(a: int) -> int:  # K_up * a, rounded up
        return -(-K_up.numerator * a // K_up.denominator)

    def below(m: Fraction) -> bool:  # |Em / 2^K|_2 <= m: m^2 I - E^T E >= 0
        ete = imul([list(c) for c in zip(*Em, strict=True)], Em)
        d = math.floor(m * m * one * one)
        return m > 0 and _psd_cut(d, ete)

    def tail(rad: int) -> bool:  # |Pi| + kappa |E - Pi| <= M
        dif = [[Em[i][j] * dP - Ps[i][j] * one for j in range(n)] for i in range(n)]
        return pi_norm + kappa * (Fraction(_inorm(dif), one * dP) + Fraction(rad, one)) <= M

    steps: dict[Fraction, Enc] = {}  # e^{Gh}; e^{G 2h} = (e^{Gh})^2 when e^{Gh} is known
    for h, count in segments:
        if h <= 0 or count < 0 or g * h > R.MAX_EXP_ARG:
            return False
        S = steps[h] = steps.get(h) or (_mul(steps[h / 2], steps[h / 2]) if h / 2 in steps
                                        else expm(G, h))
        egh = K_up if g * h > 64 else min(K_up, _up64(R.exp_pt(g * h)[1]))
        for _ in range(count):
            rad = rad_of(acc)
            if tail(rad):  # the previous piece's bound on this end point, then done
                return need is None or below(need)
            r = h * h / 8 * egh * (Fraction(_inorm(imul(G2i, Em)), dG * dG * one)
                                   + g * g * Fraction(rad, one))
            En, local = _mul(S, (Em, 0))  # local >= |(e^{Gh} - S) E| + rounding, over 2^K
            acc += local
            m = M - r - Fraction(rad_of(acc), one)  # |E_j + error_j| + r <= M, j = k, k + 1
            if not below(m if need is None else min(m, need)):
                return False
            Em, need = En, m
    rad = rad_of(acc)
    if need is not None and not below(need):
        return False
    return tail(rad) or _tail_p(Em, rad, Pi, P, (pi_norm, c_lo, c_hi), M)
