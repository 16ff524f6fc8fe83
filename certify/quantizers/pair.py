"""Constants (M, Delta_P, M_hat) of properties P1-P3 (state) or P-bar 1-3 (input).

The theorems use the constants of P1-P3 *for the pair (X, u) in the norm |X| + ||u||_inf*
(docs/conventions.md), not the step of the uniform quantizer.  For eq. quantizer_simus
(saturate at M, round to the step Delta, componentwise) with either floor convention, and for
its "almost" version with a linear ramp of width L < Delta at each rounding threshold:

* P1: |X_i| <= M and |u(x)| <= M for every component, no saturation, each rounding error is at
  most Delta/2 (the ramp keeps the error at most (Delta - L)/2 on the ramp), so
  |q1(X) - X| + ||q2(u) - u|| <= sqrt(n) Delta/2 + Delta/2 =: Delta_P; the bound is approached
  (all errors Delta/2 at once), so it is the best
  constant.
* P2: if a component exceeds M it saturates and |q| >= M > M - Delta_P; otherwise
  |q1(X)| + ||q2(u)|| >= |X| + ||u|| - Delta_P > M - Delta_P.
* P3: q(s) = 0 exactly on [-Delta/2, Delta/2) (standard floor) or (-Delta/2, Delta/2] (the
  paper's floor), shrunk to |s| <= (Delta - L)/2 with a ramp; so any M_hat < (Delta - L)/2
  works, and certify's default is M_hat = (Delta - L)/4.
* Input mode (scalar U): Delta_P = Delta/2, same P-bar 2 and P-bar 3.

Proof steps: proofs/quantizer.md.  An ``abstract`` quantizer's (M, Delta, M_hat)
are the user's claim, recorded as an assumption.
"""

from __future__ import annotations

from fractions import Fraction

from flint import arb

from certify.numeric.balls import ball
from certify.numeric.truth import Truth
from certify.record import Record
from certify.result import Basis
from certify.spec.plant import Floor, Quantizer, QuantMode, QuantType

__all__ = ["PairConstants", "pair_constants"]


class PairConstants(Record):
    """Delta_P = scale * (sqrt(root) + 1) when root > 0, else scale (exact data)."""

    M: Fraction
    scale: Fraction
    root: int
    M_hat: Fraction
    basis: Basis
    p1: tuple[Truth, str]
    p2: tuple[Truth, str]
    p3: tuple[Truth, str]

    def enclose_Delta_P(self) -> arb:
        if self.root > 0:
            return ball(self.scale) * (arb(self.root).sqrt() + 1)
        return ball(self.scale)


def pair_constants(q: Quantizer, n: int) -> PairConstants:
    if q.type is QuantType.ABSTRACT:
        assert q.M_hat is not None  # the reader requires M_hat for abstract quantizers
        why = "stated by the user (abstract quantizer), recorded as an assumption"
        return PairConstants(q.M, q.Delta, 0, q.M_hat, Basis.ASSUMED,
                             (Truth.TRUE, why), (Truth.TRUE, why), (Truth.TRUE, why))
    L = q.layer if q.layer is not None else Fraction(0)
    floor = "standard floor" if q.floor is Floor.STANDARD else "the paper's strict floor"
    zero_half = (q.Delta - L) / 2
    if q.M_hat is None:
        M_hat = zero_half / 2
        p3 = (Truth.TRUE, f"q = 0 for |s| < {zero_half} ({floor}); M_hat = {M_hat} chosen")
    elif q.M_hat < zero_half:
        M_hat = q.M_hat
        p3 = (Truth.TRUE, f"q = 0 for |s| < {zero_half} ({floor}) and M_hat = {M_hat} is below")
    else:
        M_hat = q.M_hat
        p3 = (Truth.FALSE, f"M_hat = {M_hat} but q(s) != 0 already at |s| = {zero_half}"
                           f" ({floor})")
    half = q.Delta / 2
    if q.mode is QuantMode.STATE:
        p1 = (Truth.TRUE, f"rounding error <= {half} per component: "
                          f"|q1(X)-X| + ||q2(u)-u|| <= (sqrt({n}) + 1) {half}")
        p2 = (Truth.TRUE, "a saturated component gives |q| >= M; otherwise the norm drops by "
                          "at most Delta_P")
        return PairConstants(q.M, half, n, M_hat, Basis.EXACT, p1, p2, p3)
    p1 = (Truth.TRUE, f"rounding error of the scalar input <= {half}")
    p2 = (Truth.TRUE, "|U| > M saturates to |q(U)| = M > M - Delta_P")
    return PairConstants(q.M, half, 0, M_hat, Basis.EXACT, p1, p2, p3)
