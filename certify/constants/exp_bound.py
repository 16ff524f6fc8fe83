"""M_sigma of eq. expABK: the supremum S = sup_{t>=0} |e^{Ft}|_2 with F = A + BK + sigma I.

DESIGN.md: M_sigma is the smallest M with |e^{(A+BK)t}| <= M e^{-sigma t} for all t >= 0, i.e.
M_sigma = S (>= 1, from t = 0).  A sampled grid proves nothing; the enclosure here is a proof
(proofs/exp-bound-evidence.md gives it in full, with the meaning of every evidence field):

* **Spectrum, exactly**, from the minimal polynomial m of F (fmpq arithmetic): S is finite iff
  every eigenvalue has Re <= 0 and those on the imaginary axis are simple roots of m.  When the
  only boundary eigenvalue is 0 (the paper's example) e^{Ft} -> Pi, the exact spectral projector
  onto ker F along range F, and S = max(sup over finite t, |Pi|).
* **Finite times** [0, T]: a partition 0 = t_0 < ... < t_N = T.  On a piece of length h the chord
  of s -> e^{F(t_k+s)} has a convex norm, and the interpolation error is at most
  (h^2/8) sup_u |F^2 e^{F(t_k+u)}| <= (h^2/8) min(e^{h nu}, K) |F^2 G_k| (nu >= |F|,
  K >= sup_u |e^{Fu}|, G_k = e^{F t_k}), so sup over the piece is at most
  max(g_k, g_{k+1}) + (h^2/8) min(e^{h nu}, K) d_k: second order in h, adaptive steps.
* **Tail** [T, inf): Fh = F - Pi is Hurwitz; a rational P with c_lo I < P < c_hi I and
  Fh^T P + P Fh < 0 gives |e^{Fh s}| <= kappa = sqrt(c_hi/c_lo), and since
  e^{Ft} = Pi + e^{Fh(t-T)} (e^{FT} - Pi): sup_{t>=T} |e^{Ft}| <= |Pi| + kappa |e^{FT} - Pi|.
  The same certificate gives K = |Pi| + kappa |I - Pi|.
* Special cases: F + F^T <= 0 exactly gives S = 1; a non-semisimple 0 or an eigenvalue with
  Re > 0 gives S = inf (with a witness time); nonzero imaginary-axis eigenvalues (semisimple)
  get a valid, usually loose, Lyapunov bound (kind UNRESOLVED).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.linalg
from flint import arb, arb_mat, ctx, fmpq, fmpq_mat, fmpq_poly
from numpy.typing import NDArray

from certify.numeric.balls import ball, decimal_down, decimal_up, le, lower_q, upper_q
from certify.numeric.norms import enclose_norm2
from certify.numeric.truth import Truth
from certify.spec.plant import Matrix

__all__ = [
    "ExpSupKind",
    "ExpSup",
    "ExpBoundCheck",
    "estimate_exp_sup",
    "enclose_exp_sup",
    "prove_exp_bound",
    "auto_M_sigma",
]

FloatMat = NDArray[np.float64]
EVIDENCE_FORMAT = "certify/exp-bound-evidence@1"
_MAX_STEPS = 20000


class ExpSupKind(enum.Enum):
    ATTAINED = "attained"  # S reached at a finite t (witness_t)
    ASYMPTOTIC = "asymptotic"  # S = |Pi|, approached as t -> inf
    UNBOUNDED = "unbounded"  # S = inf
    UNRESOLVED = "unresolved"  # bounds valid but not within the tolerance (or no upper bound)


@dataclass(frozen=True)
class ExpSup:
    """Rigorous bounds lower <= S <= upper for S = sup_{t>=0} |e^{(A+BK+sigma I)t}|_2."""

    lower: Fraction
    upper: Fraction | None
    kind: ExpSupKind
    reason: str
    witness_t: Fraction | None
    evidence: dict[str, object]


@dataclass(frozen=True)
class ExpBoundCheck:
    """Decision of eq. expABK for a given M_sigma; margin = M_sigma - S, enclosed."""

    truth: Truth
    margin_lower: Fraction | None
    margin_upper: Fraction | None
    witness_t: Fraction | None
    detail: str
    evidence: dict[str, object]


# ---------------------------------------------------------------- exact algebra (fmpq)


def _q(x: fmpq) -> Fraction:
    return Fraction(int(x.p), int(x.q))


def _fmat(M: Matrix) -> fmpq_mat:
    return fmpq_mat(len(M), len(M), [fmpq(x.numerator, x.denominator) for r in M for x in r])


def _shifted(Acl: Matrix, sigma: Fraction) -> fmpq_mat:
    n = len(Acl)
    if n == 0 or any(len(r) != n for r in Acl):
        raise ValueError(f"A+BK must be a non-empty square matrix, got {len(Acl)} rows")
    return _fmat(tuple(tuple(x + (sigma if i == j else 0) for j, x in enumerate(r))
                       for i, r in enumerate(Acl)))


def _coeffs(p: fmpq_poly) -> list[Fraction]:
    """Coefficients, highest degree first."""
    return [_q(c) for c in reversed(p.coeffs())]


def _is_hurwitz(p: fmpq_poly) -> bool:
    """Routh-Hurwitz, exactly: all roots of p in the open left half-plane."""
    c = _coeffs(p)
    if len(c) <= 1:
        return True
    if c[0] < 0:
        c = [-x for x in c]
    if any(x <= 0 for x in c):
        return False
    width = len(c) // 2 + 1
    r0 = (c[0::2] + [Fraction(0)] * width)[:width]
    r1 = (c[1::2] + [Fraction(0)] * width)[:width]
    for _ in range(len(c) - 2):
        if r1[0] <= 0:
            return False
        r2 = [r0[i + 1] - r0[0] * r1[i + 1] / r1[0] for i in range(width - 1)] + [Fraction(0)]
        r0, r1 = r1, r2
    return r1[0] > 0


def _sturm_negative_roots(H: fmpq_poly) -> int:
    """Number of distinct real roots of H in (-inf, 0), by a Sturm sequence (H(0) != 0)."""
    seq = [H, H.derivative()]
    while seq[-1].degree() > 0:
        r = -(seq[-2] % seq[-1])
        if r.is_zero():
            break
        seq.append(r)

    def changes(signs: list[int]) -> int:
        s = [x for x in signs if x != 0]
        return sum(1 for a, b in zip(s, s[1:], strict=False) if a != b)

    at_minf = [(1 if (_coeffs(p)[0] > 0) == (p.degree() % 2 == 0) else -1) for p in seq]
    at_zero = [(lambda v: (v > 0) - (v < 0))(_q(p(0))) for p in seq]
    return changes(at_minf) - changes(at_zero)


@dataclass(frozen=True)
class _Spectrum:
    bounded: bool
    oscillatory: bool  # nonzero eigenvalues on the imaginary axis (bounded, not convergent)
    projector: fmpq_mat | None  # Pi when the only boundary eigenvalue is a semisimple 0
    reason: str


def _classify(F: fmpq_mat) -> _Spectrum:
    """Decide boundedness of e^{Ft} exactly from the minimal polynomial m of F."""
    n = F.nrows()
    m = F.minpoly()
    k = 0
    while _q(m.coeffs()[k]) == 0:
        k += 1
    x = fmpq_poly([0, 1])
    m1 = m
    for _ in range(k):
        m1 = m1 // x
    if k >= 2:
        return _Spectrum(False, False, None, f"the eigenvalue 0 is not semisimple (x^{k} divides "
                         "the minimal polynomial): |e^{Ft}| grows polynomially")
    mneg = fmpq_poly([c * (-1) ** i for i, c in enumerate(m1.coeffs())])
    h = m1.gcd(mneg)
    rest = m1 // h
    if not _is_hurwitz(rest):
        return _Spectrum(False, False, None,
                         "an eigenvalue of A+BK+sigma I has positive real part")
    if h.degree() > 0:
        # h(x) = H(x^2); its roots are all imaginary iff H has only real negative roots
        H = fmpq_poly(h.coeffs()[0::2])
        if h.gcd(h.derivative()).degree() > 0 or _sturm_negative_roots(H) != H.degree():
            why = ("an eigenvalue has positive real part" if _sturm_negative_roots(H) !=
                   H.degree() else "an imaginary-axis eigenvalue is not semisimple")
            return _Spectrum(False, False, None, why)
        return _Spectrum(True, True, None, "nonzero eigenvalues on the imaginary axis: "
                         "e^{Ft} oscillates without converging")
    if k == 1:
        # Pi = q(F)/q(0), q = m/x: identity on ker F, zero on the other generalised eigenspaces
        Q = fmpq_mat(n, n)
        ident = fmpq_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])
        for c in reversed(m1.coeffs()):
            Q = Q * F + ident * c
        Pi = Q * (1 / m1.coeffs()[0])
        if not ((F * Pi).entries() == [0] * (n * n) and Pi * Pi == Pi):  # exact sanity
            raise ArithmeticError("spectral projector failed its exact identities")
        return _Spectrum(True, False, Pi, "0 is a semisimple eigenvalue, the rest is Hurwitz: "
                         "e^{Ft} -> Pi")
    return _Spectrum(True, False, fmpq_mat(n, n), "F is Hurwitz")


# ---------------------------------------------------------------- float estimation


def _float(F: fmpq_mat) -> FloatMat:
    n = F.nrows()
    return np.array([[float(_q(F[i, j])) for j in range(n)] for i in range(n)])


def _expm_float(A: FloatMat) -> FloatMat:
    """Float e^A by Taylor (degree 13) with scaling and squaring: an estimate only.

    Used instead of scipy.linalg.expm, whose Pade step is ~100x slower on small matrices when
    BLAS threads contend for the cores.
    """
    n = A.shape[0]
    nrm = float(np.abs(A).sum(axis=1).max())
    s = max(0, math.ceil(math.log2(nrm / 0.5))) if nrm > 0 else 0
    X = A / 2.0**s
    T, term = np.eye(n), np.eye(n)
    for j in range(1, 14):
        term = term @ X / j
        T = T + term
    for _ in range(s):
        T = T @ T
    return T


def _estimate(Ff: FloatMat) -> tuple[float, float]:
    """(estimated S, estimated argmax t; inf when the limit dominates) by stepping + refinement."""
    n = Ff.shape[0]
    ev = np.linalg.eigvals(Ff)
    nu = max(float(np.linalg.norm(Ff, 2)), 1e-300)
    if float(np.max(ev.real)) > 1e-9 * max(1.0, nu):
        return math.inf, math.inf
    if float(np.max(np.linalg.eigvalsh((Ff + Ff.T) / 2))) <= 0.0:
        return 1.0, 0.0  # log-norm <= 0: |e^{Ft}| is non-increasing, the sup is 1 at t = 0
    stable = ev.real[ev.real < -1e-9 * max(1.0, nu)]
    decay = float(-np.max(stable)) if stable.size else 1.0
    horizon = 40.0 / decay + 4.0 / nu
    h = max(0.1 / nu, horizon / 2000.0)
    E = _expm_float(Ff * h)
    G = np.eye(n)
    best, tbest = 1.0, 0.0
    prev = G
    for k in range(1, 2001):
        G = E @ G
        v = float(np.linalg.norm(G, 2))
        if not math.isfinite(v) or v > 1e12:
            return math.inf, math.inf
        if v > best:
            best, tbest = v, k * h
        if v < 1e-3:  # later values are <= best * v < best
            break
        if k * h > horizon and float(np.linalg.norm(G - prev)) < 1e-14 * max(1.0, v):
            break
        prev = G
    if tbest >= (k - 1) * h:  # still increasing at the end: the limit dominates
        return max(best, float(np.linalg.norm(G, 2))), math.inf
    lo, hi = max(0.0, tbest - h), tbest + h

    def f(t: float) -> float:
        return float(np.linalg.norm(_expm_float(Ff * t), 2))

    g = (math.sqrt(5) - 1) / 2
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    fa, fb = f(a), f(b)
    for _ in range(32):  # interval 0.618^32 ~ 2e-7 of 2h: the value is flat to ~1e-14
        if fa > fb:
            hi, b, fb = b, a, fa
            a = hi - g * (hi - lo)
            fa = f(a)
        else:
            lo, a, fa = a, b, fb
            b = lo + g * (hi - lo)
            fb = f(b)
    t = (lo + hi) / 2
    return max(best, f(t)), t


def estimate_exp_sup(Acl: Matrix, sigma: Fraction) -> float:
    """Float estimate of sup_{t>=0} |e^{(A+BK+sigma I)t}| (eq. expABK); proves nothing."""
    return _estimate(_float(_shifted(Acl, sigma)))[0]


# ---------------------------------------------------------------- ball helpers


def _frob_up(X: arb_mat) -> arb:
    """An exact point >= |X|_F >= |X|_2 for every matrix in the ball X."""
    s = arb(0)
    for x in X.entries():
        s += x * x
    return arb(s.nonnegative_part().sqrt().upper())


def _holder_up(X: arb_mat) -> arb:
    """An exact point >= sqrt(|X|_1 |X|_inf) >= |X|_2."""
    r, c = X.nrows(), X.ncols()
    rows = [arb(0)] * r
    cols = [arb(0)] * c
    for i in range(r):
        for j in range(c):
            a = abs(X[i, j])
            rows[i] += a
            cols[j] += a
    ri, cj = rows[0], cols[0]
    for v in rows[1:]:
        ri = ri.max(v)
    for v in cols[1:]:
        cj = cj.max(v)
    return arb((ri * cj).sqrt().upper())


def _split(X: arb_mat) -> tuple[arb_mat, arb]:
    """X as (exact midpoint, eps) with |Y - mid|_2 <= eps for every Y in the ball X."""
    s = arb(0)
    for x in X.entries():
        r = arb(x.rad())
        s += r * r
    return X.mid(), arb(s.sqrt().upper())


def _up(x: arb, rel: Fraction = Fraction(0)) -> Fraction:
    """A short rational >= upper(x) * (1 + rel) (20 significant digits)."""
    return Fraction(decimal_up(upper_q(x) * (1 + rel), 20))


def _prove_pd(S: arb_mat) -> bool:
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


def _psd_exact(S: fmpq_mat) -> bool:
    """Exact test that the symmetric rational S is PSD (LDL^T, zero pivots allowed)."""
    n = S.nrows()
    A = [[_q(S[i, j]) for j in range(n)] for i in range(n)]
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


def _ident(n: int) -> fmpq_mat:
    return fmpq_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])


def _dyadic(x: float, bits: int) -> Fraction:
    return Fraction(round(x * 2.0**bits), 2**bits)


def _mat_str(M: fmpq_mat) -> list[list[str]]:
    return [[str(_q(M[i, j])) for j in range(M.ncols())] for i in range(M.nrows())]


# ---------------------------------------------------------------- tail: Lyapunov + projector


@dataclass(frozen=True)
class _Tail:
    Pi: arb_mat
    Pi_q: fmpq_mat
    pi_up: Fraction  # >= |Pi|_2
    kappa: arb  # exact point >= sqrt(c_hi / c_lo)
    evidence: dict[str, object]


def _prove_tail(F: fmpq_mat, Pi: fmpq_mat, infl: Fraction) -> _Tail | None:
    """A rational Lyapunov certificate for Fh = F - Pi, checked by ball Cholesky."""
    n = F.nrows()
    Fh = F - Pi
    Fhf = _float(Fh)
    try:
        Pf = scipy.linalg.solve_continuous_lyapunov(Fhf.T, -np.eye(n))
    except (np.linalg.LinAlgError, ValueError):
        return None
    Pf = (Pf + Pf.T) / 2
    ev = np.linalg.eigvalsh(Pf)
    if not (np.all(np.isfinite(ev)) and ev[0] > 0):
        return None
    Pf = Pf / ev[-1]
    lo, hi = float(ev[0] / ev[-1]), 1.0
    for bits in (40, 64):
        Pq = fmpq_mat(n, n, [fmpq(*_dyadic(x, bits).as_integer_ratio()) for x in Pf.ravel()])
        Pq = (Pq + Pq.transpose()) * fmpq(1, 2)
        c_lo = _dyadic(lo * (1 - 2.0**-10), bits + 10)
        c_hi = _dyadic(hi * (1 + 2.0**-10), 20)
        cl, ch = fmpq(c_lo.numerator, c_lo.denominator), fmpq(c_hi.numerator, c_hi.denominator)
        lyap = -(Fh.transpose() * Pq + Pq * Fh)
        if c_lo > 0 and all(_prove_pd(arb_mat(M)) for M in
                            (lyap, Pq - _ident(n) * cl, _ident(n) * ch - Pq)):
            Pi_a = arb_mat(Pi)
            pi_up = Fraction(0) if Pi == fmpq_mat(n, n) else _up(enclose_norm2(Pi_a), infl)
            kappa = arb((ball(c_hi) / ball(c_lo)).sqrt().upper())
            ev_tail: dict[str, object] = {
                "projector": None if pi_up == 0 else _mat_str(Pi),
                "projector_norm": str(pi_up),
                "P": _mat_str(Pq), "c_lo": str(c_lo), "c_hi": str(c_hi),
            }
            return _Tail(Pi_a, Pi, pi_up, kappa, ev_tail)
    return None


# ---------------------------------------------------------------- lower bounds (witnesses)


@dataclass(frozen=True)
class _Lower:
    value: Fraction  # <= |X v| / |v| <= S
    t: Fraction | None  # None: X = Pi, the limit of e^{Ft}
    vector: tuple[Fraction, ...]

    def evidence(self) -> dict[str, object]:
        return {"value": str(self.value), "t": None if self.t is None else str(self.t),
                "vector": [str(x) for x in self.vector]}


def _lower_of(X: arb_mat, t: Fraction | None) -> _Lower:
    """|X v| / |v| for v the float top right singular vector, rigorously from below."""
    n = X.ncols()
    Xf = np.array([[float(X[i, j].mid()) for j in range(n)] for i in range(X.nrows())])
    _, _, vt = np.linalg.svd(Xf)
    v = tuple(_dyadic(float(x), 40) for x in vt[0])
    if all(x == 0 for x in v):
        v = (Fraction(1),) + (Fraction(0),) * (n - 1)
    w = X * arb_mat(n, 1, [ball(x) for x in v])
    num = arb(0)
    for i in range(w.nrows()):
        num += w[i, 0] * w[i, 0]
    den = ball(sum((x * x for x in v), Fraction(0)))
    val = (num.nonnegative_part() / den).sqrt()
    return _Lower(Fraction(decimal_down(max(lower_q(val), Fraction(0)), 20)), t, v)


def _lower_at(Fa: arb_mat, t: Fraction) -> _Lower:
    return _lower_of((Fa * ball(t)).exp(), t)


# ---------------------------------------------------------------- the sweep over [0, T]


@dataclass
class _Sample:
    t: Fraction
    Gm: arb_mat  # exact dyadic matrix with |e^{Ft} - Gm|_2 <= eps
    eps: arb
    g: Fraction  # recorded bound >= |e^{Ft}|_2
    how: str  # which norm bound suffices: "frobenius", "holder" or "spectral"
    d: Fraction  # recorded bound >= |F^2 e^{Ft}|_2 (Frobenius)
    fro: arb  # >= |Gm|_F
    acc: arb  # the anchor's error plus the local errors since (see _Sweep.step)


@dataclass
class _Sweep:
    """Everything fixed during one sweep (the plant's F and the tail certificate)."""

    Fa: arb_mat
    F2a: arb_mat
    norm_f2: arb
    nu: Fraction
    tail: _Tail
    infl: Fraction
    prec: int
    cache: dict[int, tuple[arb_mat, arb]]  # 2^j -> (Em, eps): |e^{F 2^j} - Em|_2 <= eps
    tight: bool  # refined eigenvectors in the spectral bound (needed below ~1e-11)
    anchor: arb  # recompute e^{Ft} directly once the propagated error eps exceeds this
    K: Fraction  # >= sup_{u>=0} |e^{Fu}| (= |Pi| + kappa |I - Pi|, from the tail certificate)

    def sample(self, t: Fraction, Gm: arb_mat, eps: arb, acc: arb) -> _Sample:
        """The cheapest bounds first: g from the Frobenius norm (see :meth:`tighten`)."""
        fro = _frob_up(Gm)
        g = _up(fro + eps, self.infl)
        d = _up(_frob_up(self.F2a * Gm) + self.norm_f2 * eps, Fraction(1, 1000))
        return _Sample(t, Gm, eps, g, "frobenius", d, fro, acc)

    def tighten(self, s: _Sample, spectral: bool = False) -> _Sample:
        """One rung up the ladder Frobenius -> Hölder -> spectral (or straight to spectral)."""
        if s.how == "frobenius" and not spectral:
            g = _up(_holder_up(s.Gm) + s.eps, self.infl)
            if g < s.g:
                return _Sample(s.t, s.Gm, s.eps, g, "holder", s.d, s.fro, s.acc)
        if s.how == "spectral":
            return s
        g = _up(arb(enclose_norm2(s.Gm, tight=self.tight).upper()) + s.eps, self.infl)
        return _Sample(s.t, s.Gm, s.eps, min(g, s.g), "spectral", s.d, s.fro, s.acc)

    def step(self, cur: _Sample, j: int) -> _Sample:
        """e^{F(t + 2^j)} from e^{F 2^j} e^{Ft}, with a norm-wise error; re-anchored if needed."""
        if j not in self.cache:
            Em, epsE = _split((self.Fa * (arb(2) ** j)).exp())
            self.cache[j] = (Em, epsE)
        Em, epsE = self.cache[j]
        t1 = cur.t + Fraction(2) ** j
        Gm, rho = _split(Em * cur.Gm)
        # e^{Ft} - Gm is the anchor's error plus the local errors (e^{Fh} - Em) Gm_i + rounding,
        # each carried forward by some e^{F tau}, |e^{F tau}| <= K: eps = K * acc (no product
        # of step norms, which would overestimate the growth)
        nG = ball(cur.g) + cur.eps  # |Gm| <= |e^{Ft}| + eps <= g + eps
        acc = arb((cur.acc + epsE * nG + rho).upper())
        eps = arb((ball(self.K) * acc).upper())
        if eps > self.anchor:
            Gm, eps = _split((self.Fa * ball(t1)).exp())
            acc = eps
        return self.sample(t1, Gm, eps, acc)

    def tail_value(self, s: _Sample) -> arb:
        fro = s.fro if self.tail.pi_up == 0 else _frob_up(s.Gm - self.tail.Pi)
        e = _up(fro + s.eps, Fraction(1, 1000))
        return ball(self.tail.pi_up) + self.tail.kappa * ball(e)

    def rem(self, cur: _Sample, j: int) -> arb:
        h = arb(2) ** j
        # sup_{u <= h} |e^{Fu}| <= min(e^{h nu}, K): K from the tail certificate bounds all u
        return h * h / 8 * (h * ball(self.nu)).exp().min(ball(self.K)) * ball(cur.d)


@dataclass
class _Outcome:
    samples: list[_Sample]
    bound: Fraction  # every piece is <= bound
    tail_ok: bool  # the tail bound at samples[-1] is <= bound as well
    tail_value: Fraction  # upper bound of sup_{t >= T}
    lowers: list[_Lower]
    stuck_at: Fraction | None  # where a fixed bound could not be proved


def _run_sweep(sw: _Sweep, B: Fraction, rel_tol: Fraction, allow_raise: bool,
               lowers: list[_Lower]) -> _Outcome:
    n = sw.Fa.nrows()
    ident = arb_mat(_ident(n))
    samples = [sw.tighten(sw.sample(Fraction(0), ident, arb(0), arb(0)))]  # Hölder: |I| <= 1
    j_nu = math.floor(math.log2(1 / float(sw.nu))) if sw.nu > 0 else 0
    # h nu > 1 is allowed: then the factor K (not e^{h nu}) bounds |e^{Fu}| in the remainder
    j_cap = max(j_nu + 4, 12)
    j_prev, raises = j_nu - 4, 0
    stuck: Fraction | None = None

    def raise_bound(s: _Sample) -> Fraction:
        lowers.append(_lower_at(sw.Fa, s.t))
        return max(B * (1 + rel_tol / 4), s.g * (1 + rel_tol / 2))

    while len(samples) < _MAX_STEPS:
        cur = samples[-1]
        if le(sw.tail_value(cur), ball(B)) is Truth.TRUE:
            break
        while cur.how != "spectral" and cur.g * (1 + rel_tol / 8) > B:
            cur = samples[-1] = sw.tighten(cur)
        if cur.g * (1 + rel_tol / 8) > B:
            if not allow_raise or raises > 40:
                stuck = cur.t
                break
            B, raises = raise_bound(cur), raises + 1
            continue
        # steering only (floats): the largest h with (h^2/8) e d <= slack/2
        slack, dd = float(B - cur.g), float(cur.d)
        ratio = 4 * slack / (math.e * dd) if dd > 0 else math.inf
        if not ratio > 0:
            j_h = j_cap - 61
        elif not math.isfinite(ratio) or ratio >= 4.0**j_cap:
            j_h = j_cap
        else:
            j_h = math.floor(math.log2(ratio) / 2)
        j = min(j_prev + 1, j_h, j_cap)
        accepted: _Sample | None = None
        while j >= j_cap - 60:
            nxt = sw.step(cur, j)
            bound = ball(cur.g).max(ball(nxt.g)) + sw.rem(cur, j)
            while le(bound, ball(B)) is not Truth.TRUE and nxt.how != "spectral":
                nxt = sw.tighten(nxt)
                bound = ball(cur.g).max(ball(nxt.g)) + sw.rem(cur, j)
            if le(bound, ball(B)) is Truth.TRUE:
                accepted = nxt
                break
            j -= 1
        if accepted is None:
            if not allow_raise or raises > 40:
                stuck = cur.t
                break
            B, raises = raise_bound(cur), raises + 1
            continue
        samples.append(accepted)
        j_prev = j
    last = samples[-1]
    tv = sw.tail_value(last)
    tail_ok = stuck is None and le(tv, ball(B)) is Truth.TRUE
    return _Outcome(samples, B, tail_ok, _up(tv), lowers, stuck)


# ---------------------------------------------------------------- oscillatory case: a loose bound


def _poly_at(p: fmpq_poly, F: fmpq_mat) -> fmpq_mat:
    n = F.nrows()
    Q = fmpq_mat(n, n)
    for c in reversed(p.coeffs()):
        Q = Q * F + _ident(n) * c
    return Q


def _nullspace(M: fmpq_mat) -> list[list[fmpq]]:
    """An exact basis of {x : M x = 0} from the reduced row echelon form."""
    R, rank = M.rref()
    cols = M.ncols()
    pivots: list[int] = []
    for i in range(rank):
        pivots.append(next(j for j in range(cols) if R[i, j] != 0))
    basis = []
    for f in (j for j in range(cols) if j not in pivots):
        v = [fmpq(0)] * cols
        v[f] = fmpq(1)
        for i, pj in enumerate(pivots):
            v[pj] = -R[i, f]
        basis.append(v)
    return basis


def _columns(X: fmpq_mat) -> list[int]:
    R, rank = X.rref()
    return [next(j for j in range(X.ncols()) if R[i, j] != 0) for i in range(rank)]


def _oscillatory_bound(F: fmpq_mat) -> tuple[Fraction, dict[str, object]] | None:
    """sup_t |e^{Ft}| <= sqrt(c_hi/c_lo) from a rational P > 0 with F^T P + P F <= 0 (loose).

    With the exact spectral splitting W^{-1} F W = diag(Acc, Ass) (Acc: the imaginary-axis
    eigenvalues, semisimple; Ass Hurwitz), P = W^{-T} diag(Pcc, Pss) W^{-1} where
    Acc^T Pcc + Pcc Acc = 0 exactly and Ass^T Pss + Pss Ass < 0.
    """
    n = F.nrows()
    m = F.minpoly()
    x = fmpq_poly([0, 1])
    k = 0
    while _q(m.coeffs()[k]) == 0:
        k += 1
    m1 = m
    for _ in range(k):
        m1 = m1 // x
    h = m1.gcd(fmpq_poly([c * (-1) ** i for i, c in enumerate(m1.coeffs())]))
    center, rest = h * x**k, m1 // h
    g, _, b = center.xgcd(rest)
    Pc = _poly_at(b, F) * _poly_at(rest, F) * (1 / g.coeffs()[0])
    Ps = _ident(n) - Pc
    cc, cs = _columns(Pc), _columns(Ps)
    c = len(cc)
    if c + len(cs) != n:
        return None
    W = fmpq_mat(n, n, [(Pc[i, cc[j]] if j < c else Ps[i, cs[j - c]])
                        for i in range(n) for j in range(n)])
    Winv = W.inv()
    Ab = Winv * F * W
    Acc = fmpq_mat(c, c, [Ab[i, j] for i in range(c) for j in range(c)])
    Ass = fmpq_mat(n - c, n - c, [Ab[i, j] for i in range(c, n) for j in range(c, n)])
    # the symmetric Pcc with Acc^T Pcc + Pcc Acc = 0: an exact rational subspace
    idx = [(i, j) for i in range(c) for j in range(i, c)]
    L = fmpq_mat(c * c, len(idx))
    for col, (i, j) in enumerate(idx):
        E = fmpq_mat(c, c)
        E[i, j] = E[j, i] = 1
        Z = Acc.transpose() * E + E * Acc
        for r in range(c * c):
            L[r, col] = Z[r // c, r % c]
    basis = _nullspace(L)
    lam, V = np.linalg.eig(_float(Acc))
    Vi = np.linalg.inv(V)
    P0 = np.real(Vi.conj().T @ Vi)
    Nf = np.array([[float(_q(v[r])) for v in basis] for r in range(len(idx))])
    target = np.array([P0[i, j] for i, j in idx])
    coef, *_ = np.linalg.lstsq(Nf, target, rcond=None)
    vec = [sum((fmpq(*_dyadic(float(a), 40).as_integer_ratio()) * v[r]
                for a, v in zip(coef, basis, strict=True)), fmpq(0)) for r in range(len(idx))]
    Pcc = fmpq_mat(c, c)
    for (i, j), val in zip(idx, vec, strict=True):
        Pcc[i, j] = Pcc[j, i] = val
    blocks = [Pcc]
    if n > c:
        Pf = scipy.linalg.solve_continuous_lyapunov(_float(Ass).T, -np.eye(n - c))
        Pss = fmpq_mat(n - c, n - c, [fmpq(*_dyadic(float(v), 40).as_integer_ratio())
                                      for v in ((Pf + Pf.T) / 2).ravel()])
        if not _prove_pd(arb_mat(-(Ass.transpose() * Pss + Pss * Ass))):
            return None
        blocks.append(Pss)
    D = fmpq_mat(n, n)
    off = 0
    for Bk in blocks:
        if not _prove_pd(arb_mat(Bk)):
            return None
        for i in range(Bk.nrows()):
            for j in range(Bk.nrows()):
                D[off + i, off + j] = Bk[i, j]
        off += Bk.nrows()
    P = Winv.transpose() * D * Winv
    ev = np.linalg.eigvalsh(_float(P))
    c_lo, c_hi = _dyadic(float(ev[0]) * (1 - 1e-9), 80), _dyadic(float(ev[-1]) * (1 + 1e-9), 80)
    lo, hi = fmpq(c_lo.numerator, c_lo.denominator), fmpq(c_hi.numerator, c_hi.denominator)
    if not (c_lo > 0 and _prove_pd(arb_mat(P - _ident(n) * lo))
            and _prove_pd(arb_mat(_ident(n) * hi - P))):
        return None
    bound = _up((ball(c_hi) / ball(c_lo)).sqrt())
    return bound, {"W": _mat_str(W), "Pcc": _mat_str(Pcc),
                   "Pss": _mat_str(blocks[1]) if n > c else None,
                   "c_lo": str(c_lo), "c_hi": str(c_hi), "bound": str(bound)}


# ---------------------------------------------------------------- public API


def _evidence(kind: ExpSupKind, sigma: Fraction, sw: _Sweep | None, out: _Outcome | None,
              best: _Lower, reason: str) -> dict[str, object]:
    ev: dict[str, object] = {"format": EVIDENCE_FORMAT, "kind": kind.value,
                             "sigma": str(sigma), "reason": reason, "lower": best.evidence(),
                             "witness_t": None if best.t is None else str(best.t)}
    if sw is not None and out is not None:
        ev.update({
            "bound": str(out.bound),
            "nu": str(sw.nu),
            "K": str(sw.K),
            "partition": [str(s.t) for s in out.samples],
            "g": [str(s.g) for s in out.samples],
            "g_norm": [s.how for s in out.samples],
            "d": [str(s.d) for s in out.samples],
            "tail": dict(sw.tail.evidence, t=str(out.samples[-1].t),
                         e=str(_up(_frob_up(out.samples[-1].Gm - sw.tail.Pi)
                                   + out.samples[-1].eps, Fraction(1, 1000)))),
        })
    return ev


def _unbounded_witness(Fa: arb_mat, target: Fraction) -> _Lower | None:
    """A rational t with |e^{Ft}| > target (doubling t; S = inf was decided exactly)."""
    t = Fraction(1)
    for _ in range(64):
        low = _lower_at(Fa, t)
        if low.value > target:
            return low
        t *= 2
    return None


def enclose_exp_sup(Acl: Matrix, sigma: Fraction, *, rel_tol: Fraction = Fraction(1, 10**7),
                    prec: int = 128) -> ExpSup:
    """Rigorous lower <= S <= upper for S = sup_{t>=0} |e^{(A+BK+sigma I)t}|_2 (eq. expABK).

    ``upper`` is within ``rel_tol`` of ``lower`` unless ``kind`` is UNRESOLVED (then ``reason``
    says why) or UNBOUNDED (``upper`` is None).
    """
    return _enclose(Acl, sigma, rel_tol, prec, None)


def _enclose(Acl: Matrix, sigma: Fraction, rel_tol: Fraction, prec: int,
             fixed: Fraction | None) -> ExpSup:
    """enclose_exp_sup; with ``fixed`` = M, sweep against the bound M instead (no raising)."""
    F = _shifted(Acl, sigma)
    n = F.nrows()
    spec = _classify(F)
    with ctx.workprec(prec):
        Fa = arb_mat(F)
        one = _Lower(Fraction(1), Fraction(0), (Fraction(1),) + (Fraction(0),) * (n - 1))
        if not spec.bounded:
            low = _unbounded_witness(Fa, Fraction(10**6)) or one
            return ExpSup(low.value, None, ExpSupKind.UNBOUNDED, spec.reason, low.t,
                          _evidence(ExpSupKind.UNBOUNDED, sigma, None, None, low, spec.reason))
        if _psd_exact(-(F + F.transpose())):
            # log-norm <= 0: d/dt |e^{Ft} x|^2 = x^T (F + F^T) x <= 0, so S = 1 exactly (t = 0)
            why = "F + F^T is negative semidefinite (exactly): |e^{Ft}| <= 1, S = 1 at t = 0"
            ev = _evidence(ExpSupKind.ATTAINED, sigma, None, None, one, why)
            ev["dissipative"] = True
            return ExpSup(Fraction(1), Fraction(1), ExpSupKind.ATTAINED, why, Fraction(0), ev)
        S_est, t_est = _estimate(_float(F))
        lowers = [one]
        if math.isfinite(t_est) and t_est > 0:
            lowers.append(_lower_at(Fa, _dyadic(t_est, 30)))
        tail = None if spec.projector is None else _prove_tail(F, spec.projector, rel_tol / 64)
        if tail is None:
            best = max(lowers, key=lambda low: low.value)
            osc = _oscillatory_bound(F) if spec.oscillatory else None
            if osc is not None:
                kind = ExpSupKind.UNRESOLVED
                why = (f"not within {float(rel_tol):.0e} because {spec.reason}; the upper bound "
                       "sqrt(c_hi/c_lo) of a Lyapunov matrix with F^T P + P F <= 0 is loose")
                if osc[0] <= best.value * (1 + rel_tol):  # e.g. F skew-symmetric: S = 1
                    kind, why = ExpSupKind.ATTAINED, f"{spec.reason}; the Lyapunov bound is tight"
                ev = _evidence(kind, sigma, None, None, best, why)
                ev["oscillatory"] = osc[1]
                return ExpSup(best.value, max(osc[0], best.value), kind, why, best.t, ev)
            why = (f"not within {float(rel_tol):.0e} because " + (spec.reason if spec.oscillatory
                   else "no Lyapunov certificate for the tail was found") + "; no upper bound")
            return ExpSup(best.value, None, ExpSupKind.UNRESOLVED, why, best.t,
                          _evidence(ExpSupKind.UNRESOLVED, sigma, None, None, best, why))
        if tail.pi_up > 0:
            lowers.append(_lower_of(tail.Pi, None))
        F2a = Fa * Fa
        nu = _up(enclose_norm2(Fa))
        sw = _Sweep(Fa, F2a, _frob_up(F2a), nu, tail, rel_tol / 64, prec, {},
                    tight=rel_tol < Fraction(1, 10**11),
                    anchor=arb(2) ** (-(prec // 2)) * ball(rel_tol), K=Fraction(0))
        n_ip = (Fraction(1) if tail.pi_up == 0
                else _up(enclose_norm2(arb_mat(_ident(n) - tail.Pi_q), tight=False)))
        sw.K = _up(ball(tail.pi_up) + tail.kappa * ball(n_ip))
        B0 = max(low.value for low in lowers) * (1 + rel_tol / 2)
        out = _run_sweep(sw, B0 if fixed is None else fixed, rel_tol, fixed is None, lowers)
        best = max(out.lowers, key=lambda low: (low.value, low.t is not None))
        upper = max(out.bound, out.tail_value)
        if out.tail_ok and upper <= best.value * (1 + rel_tol):
            kind = ExpSupKind.ASYMPTOTIC if best.t is None else ExpSupKind.ATTAINED
            why = ("the supremum is |Pi|, reached only as t -> inf" if best.t is None
                   else f"the supremum is reached at t ~ {float(best.t):.6g}")
        else:
            kind = ExpSupKind.UNRESOLVED
            why = (f"not within {float(rel_tol):.0e} because the sweep stopped at "
                   f"t = {float(out.samples[-1].t):.6g} after {len(out.samples)} pieces")
        return ExpSup(best.value, upper, kind, why, best.t,
                      _evidence(kind, sigma, sw, out, best, why))


def prove_exp_bound(Acl: Matrix, sigma: Fraction, M_sigma: Fraction, *,
                    prec: int = 128) -> ExpBoundCheck:
    """Decide eq. expABK, |e^{(A+BK)t}| <= M_sigma e^{-sigma t} for all t >= 0.

    TRUE iff a proved upper bound of S is <= M_sigma; FALSE iff a rational witness time (or the
    limit Pi) shows |e^{(A+BK+sigma I)t}| > M_sigma, or S = inf; UNKNOWN otherwise.
    """
    if M_sigma < 1:
        n = len(Acl)
        ev: dict[str, object] = {"format": EVIDENCE_FORMAT, "kind": "witness", "sigma": str(sigma),
                                 "witness_t": "0",
              "lower": _Lower(Fraction(1), Fraction(0),
                              (Fraction(1),) + (Fraction(0),) * (n - 1)).evidence()}
        return ExpBoundCheck(Truth.FALSE, None, M_sigma - 1, Fraction(0),
                             f"M_sigma = {M_sigma} < 1 = |e^{{(A+BK)0}}|: eq. expABK fails at "
                             "t = 0 for every sigma", ev)
    rel_tol = Fraction(1, 10**7)
    sup: ExpSup | None = None
    for _ in range(3):
        sup = enclose_exp_sup(Acl, sigma, rel_tol=rel_tol, prec=prec)
        if sup.kind is ExpSupKind.UNBOUNDED:
            with ctx.workprec(prec):
                low = _unbounded_witness(arb_mat(_shifted(Acl, sigma)), M_sigma)
            if low is None:
                return ExpBoundCheck(Truth.UNKNOWN, None, None, None,
                                     "S = inf (" + sup.reason + ") but no witness time found",
                                     sup.evidence)
            ev = dict(sup.evidence)
            ev["lower"] = low.evidence()
            ev["witness_t"] = None if low.t is None else str(low.t)
            return ExpBoundCheck(Truth.FALSE, None, M_sigma - low.value, low.t,
                                 f"{sup.reason}; |e^{{Ft}}| > M_sigma at t = {low.t}", ev)
        if sup.lower > M_sigma:
            where = "as t -> inf (limit Pi)" if sup.witness_t is None else f"at t = {sup.witness_t}"
            return ExpBoundCheck(Truth.FALSE, None if sup.upper is None else M_sigma - sup.upper,
                                 M_sigma - sup.lower, sup.witness_t,
                                 f"|e^{{Ft}}| >= {float(sup.lower):.12g} > M_sigma {where}",
                                 sup.evidence)
        if sup.upper is not None and sup.upper <= M_sigma:
            return ExpBoundCheck(Truth.TRUE, M_sigma - sup.upper, M_sigma - sup.lower, None,
                                 f"sup |e^{{Ft}}| <= {float(sup.upper):.12g} <= M_sigma",
                                 sup.evidence)
        if sup.upper is None:
            break
        rel_tol /= 1000
        prec += 64
    assert sup is not None
    if sup.upper is not None:
        # last resort: sweep directly against the bound M_sigma (succeeds whenever S < M_sigma
        # by more than the step-size floor)
        direct = _enclose(Acl, sigma, rel_tol, prec, M_sigma)
        if direct.upper is not None and direct.upper <= M_sigma:
            return ExpBoundCheck(Truth.TRUE, Fraction(0), M_sigma - sup.lower, None,
                                 "sup |e^{Ft}| <= M_sigma, proved against M_sigma directly",
                                 direct.evidence)
    return ExpBoundCheck(Truth.UNKNOWN, None if sup.upper is None else M_sigma - sup.upper,
                         M_sigma - sup.lower, sup.witness_t,
                         f"M_sigma is within the enclosure of S ({sup.reason})", sup.evidence)


def auto_M_sigma(Acl: Matrix, sigma: Fraction) -> tuple[Fraction, ExpSup] | None:
    """A short rational M_sigma >= S (proved), within 1e-6 relative of S; None if unresolved."""
    sup = enclose_exp_sup(Acl, sigma, rel_tol=Fraction(1, 10**7))
    if sup.upper is None or sup.kind not in (ExpSupKind.ATTAINED, ExpSupKind.ASYMPTOTIC):
        return None
    # 1e-8 of headroom above the proved bound: an independent checker with its own (coarser)
    # partition can then re-prove it, also when S = 1 exactly (dissipative F, proved in closed
    # form here); the result stays within 1e-7 of S
    return Fraction(decimal_up(sup.upper * (1 + Fraction(1, 10**8)), 12)), sup
