"""The proved sweep over [0, T] for eq. (expABK): rigorous lower bounds (witnesses) and the
adaptive second-order partition up to the Lyapunov tail (Arb balls).
proofs/exp-bound-evidence.md."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from flint import arb, arb_mat

from certify.constants.expb_lyapunov import Tail
from certify.constants.expb_numbers import (
    dyadic,
    frob_up,
    holder_up,
    identity,
    short_up,
    split_ball,
)
from certify.numeric.balls import ball, decimal_down, le, lower_q, upper_q
from certify.numeric.float_view import safe_float
from certify.numeric.norms import enclose_norm2
from certify.numeric.truth import Truth
from certify.record import Record

__all__ = ["MAX_STEPS", "Lower", "lower_of", "lower_at", "Sample", "Sweep", "Outcome", "run_sweep"]

MAX_STEPS = 20000


class Lower(Record):
    value: Fraction  # <= |X v| / |v| <= S
    t: Fraction | None  # None: X = Pi, the limit of e^{Ft}
    vector: tuple[Fraction, ...]

    def evidence(self) -> dict[str, object]:
        return {"value": str(self.value), "t": None if self.t is None else str(self.t),
                "vector": [str(x) for x in self.vector]}


def lower_of(X: arb_mat, t: Fraction | None) -> Lower:
    """|X v| / |v| for v the float top right singular vector, rigorously from below."""
    n = X.ncols()
    Xf = np.array([[float(X[i, j].mid()) for j in range(n)] for i in range(X.nrows())])
    if not np.all(np.isfinite(Xf)):  # e^{Ft} at a large t lost all precision: no bound here
        return Lower(Fraction(0), t, (Fraction(1),) + (Fraction(0),) * (n - 1))
    _, _, vt = np.linalg.svd(Xf)
    v = tuple(dyadic(float(x), 40) for x in vt[0])
    if all(x == 0 for x in v):
        v = (Fraction(1),) + (Fraction(0),) * (n - 1)
    w = X * arb_mat(n, 1, [ball(x) for x in v])
    num = arb(0)
    for i in range(w.nrows()):
        num += w[i, 0] * w[i, 0]
    den = ball(sum((x * x for x in v), Fraction(0)))
    val = (num.nonnegative_part() / den).sqrt()
    if not val.is_finite():  # e^{Ft} for a large t lost all precision: no lower bound here
        return Lower(Fraction(0), t, v)
    return Lower(Fraction(decimal_down(max(lower_q(val), Fraction(0)), 20)), t, v)


def lower_at(Fa: arb_mat, t: Fraction) -> Lower:
    return lower_of((Fa * ball(t)).exp(), t)


class Sample(Record):
    t: Fraction
    Gm: arb_mat  # exact dyadic matrix with |e^{Ft} - Gm|_2 <= eps
    eps: arb
    g: Fraction  # recorded bound >= |e^{Ft}|_2
    how: str  # which norm bound suffices: "frobenius", "holder" or "spectral"
    d: Fraction  # recorded bound >= |F^2 e^{Ft}|_2 (Frobenius)
    fro: arb  # >= |Gm|_F
    acc: arb  # the anchor's error plus the local errors since (see Sweep.step)


class Sweep(Record):
    """Everything fixed during one sweep (the plant's F and the tail certificate)."""

    Fa: arb_mat
    F2a: arb_mat
    norm_f2: arb
    nu: Fraction
    tail: Tail
    infl: Fraction
    prec: int
    cache: dict[int, tuple[arb_mat, arb]]  # 2^j -> (Em, eps): |e^{F 2^j} - Em|_2 <= eps
    tight: bool  # refined eigenvectors in the spectral bound (needed below ~1e-11)
    anchor: arb  # recompute e^{Ft} directly once the propagated error eps exceeds this
    K: Fraction  # >= sup_{u>=0} |e^{Fu}| (= |Pi| + kappa |I - Pi|, from the tail certificate)

    def sample(self, t: Fraction, Gm: arb_mat, eps: arb, acc: arb) -> Sample:
        """The cheapest bounds first: g from the Frobenius norm (see :meth:`tighten`)."""
        fro = frob_up(Gm)
        g = short_up(fro + eps, self.infl)
        d = short_up(frob_up(self.F2a * Gm) + self.norm_f2 * eps, Fraction(1, 1000))
        return Sample(t, Gm, eps, g, "frobenius", d, fro, acc)

    def tighten(self, s: Sample, spectral: bool = False) -> Sample:
        """One rung up the ladder Frobenius -> Hölder -> spectral (or straight to spectral).

        The Hölder rung is skipped where it cannot lower g (:func:`_holder_loses`): then the
        ladder goes on to the spectral bound, as it did after computing the Hölder bound."""
        if s.how == "frobenius" and not spectral and not _holder_loses(s):
            g = short_up(holder_up(s.Gm) + s.eps, self.infl)
            if g < s.g:
                return Sample(s.t, s.Gm, s.eps, g, "holder", s.d, s.fro, s.acc)
        if s.how == "spectral":
            return s
        g = short_up(arb(enclose_norm2(s.Gm, tight=self.tight).upper()) + s.eps, self.infl)
        return Sample(s.t, s.Gm, s.eps, min(g, s.g), "spectral", s.d, s.fro, s.acc)

    def step(self, cur: Sample, j: int) -> Sample:
        """e^{F(t + 2^j)} from e^{F 2^j} e^{Ft}, with a norm-wise error; re-anchored if needed."""
        if j not in self.cache:
            Em, epsE = split_ball((self.Fa * (arb(2) ** j)).exp())
            self.cache[j] = (Em, epsE)
        Em, epsE = self.cache[j]
        t1 = cur.t + Fraction(2) ** j
        Gm, rho = split_ball(Em * cur.Gm)
        # e^{Ft} - Gm is the anchor's error plus the local errors (e^{Fh} - Em) Gm_i + rounding,
        # each carried forward by some e^{F tau}, |e^{F tau}| <= K: eps = K * acc (no product
        # of step norms, which would overestimate the growth)
        nG = ball(cur.g) + cur.eps  # |Gm| <= |e^{Ft}| + eps <= g + eps
        acc = arb((cur.acc + epsE * nG + rho).upper())
        eps = arb((ball(self.K) * acc).upper())
        if eps > self.anchor:
            Gm, eps = split_ball((self.Fa * ball(t1)).exp())
            acc = eps
        return self.sample(t1, Gm, eps, acc)

    def tail_value(self, s: Sample) -> arb:
        fro = s.fro if self.tail.pi_up == 0 else frob_up(s.Gm - self.tail.Pi)
        e = short_up(fro + s.eps, Fraction(1, 1000))
        return ball(self.tail.pi_up) + self.tail.kappa * ball(e)

    def rem(self, cur: Sample, j: int) -> arb:
        h = arb(2) ** j
        # sup_{u <= h} |e^{Fu}| <= min(e^{h nu}, K): K from the tail certificate bounds all u
        return h * h / 8 * (h * ball(self.nu)).exp().min(ball(self.K)) * ball(cur.d)


#: the float Hölder bound must exceed the float Frobenius bound by this factor before the
#: rung is skipped: both floats are within ~n 2^-53 relative of the exact values (n <= 10^4)
_HOLDER_SKIP = 1 + 1e-9


def _holder_loses(s: Sample) -> bool:
    """Steering only (floats): sqrt(|Gm|_1 |Gm|_inf) is above |Gm|_F by more than float error,
    so the Hölder rung's g, short_up(holder_up(Gm) + eps) >= (H + eps)(1 + infl) with H the
    exact Hölder bound, is >= the Frobenius g, short_up(fro + eps) <= (F (1 + 2^-100) + eps)
    (1 + infl)(1 + 10^-19): tighten would not take it (``g < s.g`` fails) and would go on to
    the spectral bound; skipping its Arb computation leaves the Sample the same.  Any doubt
    (a non-finite float, a margin below 1e-9) computes the rung as before."""
    Gm = s.Gm
    r, c = Gm.nrows(), Gm.ncols()
    with np.errstate(all="ignore"):
        X = np.abs(np.fromiter(map(float, Gm.entries()), float, r * c).reshape(r, c))
        hol = math.sqrt(float(X.sum(axis=0).max()) * float(X.sum(axis=1).max()))
    fro, eps = safe_float(lower_q(s.fro)), safe_float(upper_q(s.eps))
    return (math.isfinite(hol) and math.isfinite(fro) and hol > fro * _HOLDER_SKIP
            and eps <= fro / 16)  # eps << |Gm|_F: the 1e-18 gap is not absorbed by eps


class Outcome(Record):
    samples: list[Sample]
    bound: Fraction  # every piece is <= bound
    tail_ok: bool  # the tail bound at samples[-1] is <= bound as well
    tail_value: Fraction  # upper bound of sup_{t >= T}
    lowers: list[Lower]
    stuck_at: Fraction | None  # where a fixed bound could not be proved


def run_sweep(sw: Sweep, B: Fraction, rel_tol: Fraction, allow_raise: bool,
               lowers: list[Lower]) -> Outcome:
    n = sw.Fa.nrows()
    ident = arb_mat(identity(n))
    samples = [sw.tighten(sw.sample(Fraction(0), ident, arb(0), arb(0)))]  # Hölder: |I| <= 1
    # log2(1/nu) to within one, from the bit lengths (steering only; no float overflow)
    j_nu = sw.nu.denominator.bit_length() - sw.nu.numerator.bit_length() if sw.nu > 0 else 0
    # h nu > 1 is allowed: then the factor K (not e^{h nu}) bounds |e^{Fu}| in the remainder
    j_cap = max(j_nu + 4, 12)
    j_prev, raises = j_nu - 4, 0
    stuck: Fraction | None = None

    def raise_bound(s: Sample) -> Fraction:
        lowers.append(lower_at(sw.Fa, s.t))
        return max(B * (1 + rel_tol / 4), s.g * (1 + rel_tol / 2))

    while len(samples) < MAX_STEPS:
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
        slack, dd = safe_float(B - cur.g), safe_float(cur.d)
        ratio = 4 * slack / (math.e * dd) if dd > 0 else math.inf
        if not ratio > 0:
            j_h = j_cap - 61
        elif not math.isfinite(ratio) or ratio >= 4.0**j_cap:
            j_h = j_cap
        else:
            j_h = math.floor(math.log2(ratio) / 2)
        j = min(j_prev + 1, j_h, j_cap)
        accepted: Sample | None = None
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
    return Outcome(samples, B, tail_ok, short_up(tv), lowers, stuck)
