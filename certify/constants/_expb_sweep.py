"""The proved sweep over [0, T] and the Lyapunov tail for eq. expABK (Arb balls and exact
PSD proofs).  Part of certify.constants.exp_bound; proofs/exp-bound-evidence.md."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from flint import arb, arb_mat, fmpq, fmpq_mat
from numpy.typing import NDArray

from certify.constants._expb_float import _float
from certify.constants._expb_spectrum import _ident, _q
from certify.numeric.balls import ball, decimal_down, decimal_up, le, lower_q, upper_q
from certify.numeric.float_lyap import estimate_lyapunov
from certify.numeric.norms import enclose_norm2, frobenius_upper, holder_upper
from certify.numeric.truth import Truth

FloatMat = NDArray[np.float64]

_MAX_STEPS = 20000


def _frob_up(X: arb_mat) -> arb:
    """An exact point >= |X|_F >= |X|_2 for every matrix in the ball X."""
    return arb(frobenius_upper(X).upper())


def _holder_up(X: arb_mat) -> arb:
    """An exact point >= sqrt(|X|_1 |X|_inf) >= |X|_2."""
    return arb(holder_upper(X).upper())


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
        Pf = estimate_lyapunov(Fhf.T, -np.eye(n))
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
    if not np.all(np.isfinite(Xf)):  # e^{Ft} at a large t lost all precision: no bound here
        return _Lower(Fraction(0), t, (Fraction(1),) + (Fraction(0),) * (n - 1))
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
    if not val.is_finite():  # e^{Ft} for a large t lost all precision: no lower bound here
        return _Lower(Fraction(0), t, v)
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
