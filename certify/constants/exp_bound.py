"""M_sigma of eq. expABK: the supremum S = sup_{t>=0} |e^{Ft}|_2 with F = A + BK + sigma I.

The convention (docs/conventions.md): M_sigma is the smallest M with |e^{(A+BK)t}| <= M
e^{-sigma t} for all t >= 0, i.e. M_sigma = S (>= 1, from t = 0).  A sampled grid proves nothing;
the enclosure here is a proof (proofs/exp-bound-evidence.md gives it in full, with the meaning
of every evidence field):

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
import functools
import math
from fractions import Fraction

import numpy as np
from flint import arb, arb_mat, ctx

from certify.constants.expb_estimate import estimate_sup
from certify.constants.expb_lyapunov import Tail, dissipative, oscillatory_bound, prove_tail
from certify.constants.expb_numbers import (
    FloatMat,
    dyadic,
    float_matrix,
    frob_up,
    identity,
    short_up,
)
from certify.constants.expb_spectrum import classify, float_shifted, shifted
from certify.constants.expb_sweep import Lower, Outcome, Sweep, lower_at, lower_of, run_sweep
from certify.evidence import ExpBoundEvidence
from certify.numeric.balls import ball, decimal_up, upper_q
from certify.numeric.norms import enclose_norm2
from certify.numeric.truth import Truth
from certify.record import Record, field
from certify.spec.plant import Matrix

__all__ = [
    "EVIDENCE_FORMAT",
    "ExpSupKind",
    "ExpSup",
    "ExpBoundCheck",
    "estimate_exp_sup",
    "estimate_shifted_sup",
    "enclose_exp_sup",
    "forget_enclosures",
    "prove_exp_bound",
    "auto_M_sigma",
    "witness_above",
]

EVIDENCE_FORMAT = "certify/exp-bound-evidence@1"


class ExpSupKind(enum.Enum):
    ATTAINED = "attained"  # S reached at a finite t (witness_t)
    ASYMPTOTIC = "asymptotic"  # S = |Pi|, approached as t -> inf
    UNBOUNDED = "unbounded"  # S = inf
    UNRESOLVED = "unresolved"  # bounds valid but not within the tolerance (or no upper bound)


class ExpSup(Record):
    """Rigorous bounds lower <= S <= upper for S = sup_{t>=0} |e^{(A+BK+sigma I)t}|_2."""

    lower: Fraction
    upper: Fraction | None
    kind: ExpSupKind
    reason: str
    witness_t: Fraction | None
    evidence: dict[str, object]
    #: the largest proved lower bound (value, t, vector); t None: the limit Pi
    best: Lower | None = None
    #: the sweep's tail certificate and the time where its test passed (finite-time sweeps)
    tail: Tail | None = None
    horizon: Fraction | None = None
    #: evidence already built from this enclosure in this run (the auto M_sigma headroom asks
    #: again for the same tail proposal, witness and checker answers); not part of its value
    memo: dict[object, object] = field(default_factory=dict, compare=False, repr=False)


class ExpBoundCheck(Record):
    """Decision of eq. expABK for a given M_sigma; margin = M_sigma - S, enclosed."""

    truth: Truth
    margin_lower: Fraction | None
    margin_upper: Fraction | None
    witness_t: Fraction | None
    detail: str
    evidence: dict[str, object]
    #: the enclosure of S the decision was taken from (None when none was needed)
    sup: ExpSup | None = None
    #: the evidence in the independent checker's form (filled by exp_bound_proof)
    proof: ExpBoundEvidence = ExpBoundEvidence()


# ---------------------------------------------------------------- exact algebra (fmpq)



def estimate_exp_sup(Acl: Matrix, sigma: Fraction) -> float:
    """Float estimate of sup_{t>=0} |e^{(A+BK+sigma I)t}| (eq. expABK); proves nothing
    (inf when an entry is beyond float range)."""
    return estimate_shifted_sup(float_shifted(Acl, sigma))


def estimate_shifted_sup(Ff: FloatMat) -> float:
    """:func:`estimate_exp_sup` from the floats of F = A + BK + sigma I (``float_shifted``)."""
    return estimate_sup(Ff)[0] if np.all(np.isfinite(Ff)) else math.inf


# ---------------------------------------------------------------- ball helpers


def _evidence(kind: ExpSupKind, sigma: Fraction, sw: Sweep | None, out: Outcome | None,
              best: Lower, reason: str) -> dict[str, object]:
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
                         e=str(short_up(frob_up(out.samples[-1].Gm - sw.tail.Pi)
                                   + out.samples[-1].eps, Fraction(1, 1000)))),
        })
    return ev


def witness_above(Fa: arb_mat, target: Fraction) -> Lower | None:
    """A rational t with |e^{Ft}| > target (doubling t; S = inf was decided exactly)."""
    t = Fraction(1)
    for _ in range(64):
        low = lower_at(Fa, t)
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


def forget_enclosures() -> None:
    """Empty the process-wide memo (tests start from a cold one, so call counts are theirs)."""
    _enclose.cache_clear()


# The last 16 enclosures of this process, keyed by their exact inputs.  A campaign's cases of
# one generation group share (A+BK, sigma, M_sigma), and so did their sweeps and the
# checker-form evidence kept in ``ExpSup.memo`` (itself keyed by exact inputs): the value is a
# pure function of the key, so sharing it changes no answer, only the time.
@functools.lru_cache(maxsize=16)
def _enclose(Acl: Matrix, sigma: Fraction, rel_tol: Fraction, prec: int,
             fixed: Fraction | None) -> ExpSup:
    """enclose_exp_sup; with ``fixed`` = M, sweep against the bound M instead (no raising)."""
    return _sweep_enclosure(Acl, sigma, rel_tol, prec, fixed)


def _sweep_enclosure(Acl: Matrix, sigma: Fraction, rel_tol: Fraction, prec: int,
                     fixed: Fraction | None) -> ExpSup:
    F = shifted(Acl, sigma)
    n = F.nrows()
    spec = classify(F)
    with ctx.workprec(prec):
        Fa = arb_mat(F)
        one = Lower(Fraction(1), Fraction(0), (Fraction(1),) + (Fraction(0),) * (n - 1))
        if not spec.bounded:
            low = witness_above(Fa, Fraction(10**6)) or one
            return ExpSup(low.value, None, ExpSupKind.UNBOUNDED, spec.reason, low.t,
                          _evidence(ExpSupKind.UNBOUNDED, sigma, None, None, low, spec.reason))
        if dissipative(F):
            # log-norm <= 0: d/dt |e^{Ft} x|^2 = x^T (F + F^T) x <= 0, so S = 1 exactly (t = 0)
            why = "F + F^T is negative semidefinite (exactly): |e^{Ft}| <= 1, S = 1 at t = 0"
            ev = _evidence(ExpSupKind.ATTAINED, sigma, None, None, one, why)
            ev["dissipative"] = True
            return ExpSup(Fraction(1), Fraction(1), ExpSupKind.ATTAINED, why, Fraction(0), ev)
        Ff = float_matrix(F)
        if not np.all(np.isfinite(Ff)):
            return _beyond_floats(Fa, sigma, one)
        S_est, t_est = estimate_sup(Ff)
        lowers = [one]
        if math.isfinite(t_est) and t_est > 0:
            lowers.append(lower_at(Fa, dyadic(t_est, 30)))
        tail = None if spec.projector is None else prove_tail(F, spec.projector, rel_tol / 64)
        if tail is None:
            best = max(lowers, key=lambda low: low.value)
            osc = oscillatory_bound(F) if spec.oscillatory else None
            if osc is not None:
                kind = ExpSupKind.UNRESOLVED
                why = (f"not within {float(rel_tol):.0e} because {spec.reason}; the upper bound "
                       "sqrt(c_hi/c_lo) of a Lyapunov matrix with F^T P + P F <= 0 is loose")
                if osc[0] <= best.value * (1 + rel_tol):  # e.g. F skew-symmetric: S = 1
                    kind, why = ExpSupKind.ATTAINED, f"{spec.reason}; the Lyapunov bound is tight"
                ev = _evidence(kind, sigma, None, None, best, why)
                ev["oscillatory"] = osc[1]
                return ExpSup(best.value, max(osc[0], best.value), kind, why, best.t, ev, best)
            why = (f"not within {float(rel_tol):.0e} because " + (spec.reason if spec.oscillatory
                   else "no Lyapunov certificate for the tail was found") + "; no upper bound")
            return ExpSup(best.value, None, ExpSupKind.UNRESOLVED, why, best.t,
                          _evidence(ExpSupKind.UNRESOLVED, sigma, None, None, best, why), best)
        if tail.pi_up > 0:
            lowers.append(lower_of(tail.Pi, None))
        F2a = Fa * Fa
        nu = short_up(enclose_norm2(Fa))
        n_ip = (Fraction(1) if tail.pi_up == 0
                else short_up(enclose_norm2(arb_mat(identity(n) - tail.Pi_q), tight=False)))
        sw = Sweep(Fa, F2a, frob_up(F2a), nu, tail, rel_tol / 64, prec, {},
                   tight=rel_tol < Fraction(1, 10**11),
                   anchor=arb(2) ** (-(prec // 2)) * ball(rel_tol),
                   K=short_up(ball(tail.pi_up) + tail.kappa * ball(n_ip)))
        B0 = max(low.value for low in lowers) * (1 + rel_tol / 2)
        out = run_sweep(sw, B0 if fixed is None else fixed, rel_tol, fixed is None, lowers)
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
                      _evidence(kind, sigma, sw, out, best, why), best, tail, out.samples[-1].t)


def _beyond_floats(Fa: arb_mat, sigma: Fraction, one: Lower) -> ExpSup:
    """F has an entry beyond float range, so the sweep (steered by float estimates) cannot
    run: lower bounds only (Arb), at t = 2^k / |F|, where e^{Ft} is still cheap to re-check
    exactly (the checker's scaling and squaring of a huge F at t ~ 1 loses every bit)."""
    nu = upper_q(frob_up(Fa))
    t0 = Fraction(1, 1 << max(0, nu.numerator.bit_length() - nu.denominator.bit_length()))
    best = max([one] + [lower_at(Fa, t0 * 2**k) for k in range(4)], key=lambda low: low.value)
    why = ("an entry of A + BK + sigma I is beyond float range, where the sweep's float "
           "steering cannot run: lower bounds only, no upper bound")
    return ExpSup(best.value, None, ExpSupKind.UNRESOLVED, why, best.t,
                  _evidence(ExpSupKind.UNRESOLVED, sigma, None, None, best, why), best)


def prove_exp_bound(Acl: Matrix, sigma: Fraction, M_sigma: Fraction, *,
                    prec: int = 128, known: ExpSup | None = None) -> ExpBoundCheck:
    """Decide eq. expABK, |e^{(A+BK)t}| <= M_sigma e^{-sigma t} for all t >= 0.

    TRUE iff a proved upper bound of S is <= M_sigma; FALSE iff a rational witness time (or the
    limit Pi) shows |e^{(A+BK+sigma I)t}| > M_sigma, or S = inf; UNKNOWN otherwise.
    ``known``: an enclosure already computed for this (Acl, sigma) at tolerance 1e-7 (as by
    :func:`auto_M_sigma`), used instead of the first sweep.
    """
    if M_sigma < 1:
        n = len(Acl)
        ev: dict[str, object] = {"format": EVIDENCE_FORMAT, "kind": "witness", "sigma": str(sigma),
                                 "witness_t": "0",
              "lower": Lower(Fraction(1), Fraction(0),
                              (Fraction(1),) + (Fraction(0),) * (n - 1)).evidence()}
        return ExpBoundCheck(Truth.FALSE, None, M_sigma - 1, Fraction(0),
                             f"M_sigma = {M_sigma} < 1 = |e^{{(A+BK)0}}|: eq. expABK fails at "
                             "t = 0 for every sigma", ev)
    rel_tol = Fraction(1, 10**7)
    sup: ExpSup | None = None
    for attempt in range(3):
        if attempt == 0 and known is not None:
            sup = known
        else:
            sup = enclose_exp_sup(Acl, sigma, rel_tol=rel_tol, prec=prec)
        if sup.kind is ExpSupKind.UNBOUNDED:
            with ctx.workprec(prec):
                low = witness_above(arb_mat(shifted(Acl, sigma)), M_sigma)
            if low is None:
                return ExpBoundCheck(Truth.UNKNOWN, None, None, None,
                                     "S = inf (" + sup.reason + ") but no witness time found",
                                     sup.evidence, sup=sup)
            ev = dict(sup.evidence)
            ev["lower"] = low.evidence()
            ev["witness_t"] = None if low.t is None else str(low.t)
            return ExpBoundCheck(Truth.FALSE, None, M_sigma - low.value, low.t,
                                 f"{sup.reason}; |e^{{Ft}}| > M_sigma at t = {low.t}", ev, sup=sup)
        if sup.lower > M_sigma:
            where = "as t -> inf (limit Pi)" if sup.witness_t is None else f"at t = {sup.witness_t}"
            return ExpBoundCheck(Truth.FALSE, None if sup.upper is None else M_sigma - sup.upper,
                                 M_sigma - sup.lower, sup.witness_t,
                                 f"|e^{{Ft}}| >= {float(sup.lower):.12g} > M_sigma {where}",
                                 sup.evidence, sup=sup)
        if sup.upper is not None and sup.upper <= M_sigma:
            return ExpBoundCheck(Truth.TRUE, M_sigma - sup.upper, M_sigma - sup.lower, None,
                                 f"sup |e^{{Ft}}| <= {float(sup.upper):.12g} <= M_sigma",
                                 sup.evidence, sup=sup)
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
                                 direct.evidence, sup=sup)
    return ExpBoundCheck(Truth.UNKNOWN, None if sup.upper is None else M_sigma - sup.upper,
                         M_sigma - sup.lower, sup.witness_t,
                         f"M_sigma is within the enclosure of S ({sup.reason})", sup.evidence,
                         sup=sup)


def auto_M_sigma(Acl: Matrix, sigma: Fraction) -> tuple[Fraction, ExpSup] | None:
    """A short rational M_sigma >= S (proved), within ~1e-8 relative of S; None if unresolved."""
    sup = enclose_exp_sup(Acl, sigma, rel_tol=Fraction(1, 10**7))
    if sup.upper is None or sup.kind not in (ExpSupKind.ATTAINED, ExpSupKind.ASYMPTOTIC):
        return None
    # headroom above the proved bound, so that the independent checker's partition (its chord
    # test per step, proofs/certificate-format.md) can re-prove it: 1e-8, also when S is only
    # approached as t -> oo (the chord remainder |F^2 e^{Ft}| decays with e^{Ft} - Pi there, so
    # the steps grow again: about 30 pieces for the paper's example)
    room = Fraction(1, 10**8)
    return Fraction(decimal_up(sup.upper * (1 + room), 12)), sup
