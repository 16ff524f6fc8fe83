"""The check's rigorous constants as the floats the claims compare against.

Each right side of a claim is evaluated in ball arithmetic from the constants' rigorous
[lower, upper] enclosures, and only then rounded to a float *below* it (a premise threshold the
same way): so a claim is never reported ``holds`` because a constant was rounded up.  Under
initial-condition overrides the three constants that depend on N0 = |X0| + ||u0||_inf (the
Lemma 1/3 bound on t0, the printed bound at t = 0 and the corrected coefficient of errata E4)
are re-derived here from the check's Mbar2, Mbar3, gamma, p and |A| with the overridden N0
enclosed rigorously, exactly as :mod:`certify.constants.formulas` derives them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from flint import arb

from certify.constants.enclose import enclose_norm_initial
from certify.numeric.balls import ball, bmax, is_finite, lower_q, upper_q, workprec
from certify.result import CheckResult, Enclosure
from certify.spec.plant import Plant

__all__ = ["ClaimConstants", "claim_constants", "float_down", "float_up"]

_PREC = 128


def float_down(q: Fraction) -> float:
    """The largest float <= q."""
    f = float(q)
    return math.nextafter(f, -math.inf) if Fraction(f) > q else f


def float_up(q: Fraction) -> float:
    """The smallest float >= q."""
    f = float(q)
    return math.nextafter(f, math.inf) if Fraction(f) < q else f


def _lo(a: arb) -> float:
    return float_down(lower_q(a))


def _hi(a: arb) -> float:
    return float_up(upper_q(a))


@dataclass(frozen=True)
class ClaimConstants:
    """Floats of the rigorous constants, each rounded in the direction that makes a claim
    harder to pass (``*_lo`` below, ``*_hi`` above the exact value).  ``None`` where the check
    marks the constant meaningless; ``missing`` then says why."""

    theorem: int
    M: float  # the quantizer's range, rounded down
    N0_lo: float | None  # |X0| + ||u0||_inf (rigorous)
    printed_lo: float | None  # gamma N0^p (gamma-bar under Theorem 2)
    corrected_lo: float | None  # the corrected coefficient (errata E4)
    rate_lo: float | None  # ln(Omega)/T
    t0_bound_lo: float | None  # eq. t0 / t0input
    at_t0_lo: float | None  # M Mbar (Theorem 2: M Mbar / M3): eq. bound_in_time_t0(input)
    M0_lo: float | None
    delta_hi: float | None
    lemma2_floor_lo: float | None  # Omega M2 M / (1 + M0) (Theorem 2: / M3)
    lemma2_hyp_lo: float | None  # M2 M / (1 + M0) (Theorem 2: / M3): eq. hyplemma2 / 4input
    i2_lo: float | None  # M2 M (Theorem 2: M2 M / M3): eq. bound_Norm_X_u_i2 per unit mu
    M1_lo: float | None
    M2_hi: float | None
    missing: dict[str, str]


def _enc(result: CheckResult, name: str, missing: dict[str, str]) -> arb | None:
    e: Enclosure | None = result.constants.get(name)
    if e is None or e.lower is None or e.upper is None:
        missing[name] = e.reason if e is not None else "not computed"
        return None
    lo, hi = ball(e.lower), ball(e.upper)
    return lo.union(hi)


def _n0_dependent(result: CheckResult, N0: arb, missing: dict[str, str]
                  ) -> tuple[arb | None, arb | None, arb | None]:
    """(t0_bound, gamma N0^p, corrected coefficient) for this N0 (eqs. t0 / t0input and the
    errata E4 correction), as in certify.constants.formulas."""
    g = {k: _enc(result, k, missing) for k in ("Mbar2", "Mbar3", "gamma", "p", "norm_A")}
    Mbar2, Mbar3, gamma, p, nA = g["Mbar2"], g["Mbar3"], g["gamma"], g["p"], g["norm_A"]
    if Mbar3 is None or nA is None:
        return None, None, None
    one = arb(1)
    E = bmax(one, Mbar3 * N0)
    t0b = E.log() / nA
    printed = gamma * N0**p if gamma is not None and p is not None else None
    corrected = None
    if Mbar2 is not None and p is not None:
        corrected = Mbar2 * bmax(E, N0) * ((p - one) * E.log()).exp()
    return t0b, printed, corrected


def _opt(a: arb | None, down: bool) -> float | None:
    if a is None or not is_finite(a):
        return None
    return _lo(a) if down else _hi(a)


def claim_constants(result: CheckResult, plant: Plant, recompute_n0: bool) -> ClaimConstants:
    """The constants of ``result`` for the initial data of ``plant`` (``recompute_n0``: that
    initial data differs from the one the check was run on)."""
    missing: dict[str, str] = {}
    with workprec(_PREC):
        c = {k: _enc(result, k, missing) for k in (
            "M0", "M1", "M2", "M3", "Mbar", "Omega", "delta", "rate", "t0_bound",
            "bound_paper_t0", "bound_coefficient", "norm_initial")}
        M = ball(plant.quantizer.M)
        if recompute_n0:
            n0 = enclose_norm_initial(plant, _PREC)
            N0: arb | None = n0
            t0b, printed, corrected = _n0_dependent(result, n0, missing)
        else:
            N0, t0b = c["norm_initial"], c["t0_bound"]
            printed, corrected = c["bound_paper_t0"], c["bound_coefficient"]
        M0, M2, M3, Om = c["M0"], c["M2"], c["M3"], c["Omega"]
        per = arb(1) if result.theorem == 1 or M3 is None else arb(1) / M3
        at_t0 = M * c["Mbar"] * per if c["Mbar"] is not None and M3 is not None else None
        hyp = floor = i2 = None
        if M2 is not None and M0 is not None and M3 is not None:
            hyp = M2 * M / (arb(1) + M0) * per
            i2 = M2 * M * per
            floor = Om * hyp if Om is not None else None
        return ClaimConstants(
            theorem=result.theorem, M=float_down(plant.quantizer.M),
            N0_lo=_opt(N0, True), printed_lo=_opt(printed, True),
            corrected_lo=_opt(corrected, True), rate_lo=_opt(c["rate"], True),
            t0_bound_lo=_opt(t0b, True), at_t0_lo=_opt(at_t0, True),
            M0_lo=_opt(M0, True), delta_hi=_opt(c["delta"], False),
            lemma2_floor_lo=_opt(floor, True), lemma2_hyp_lo=_opt(hyp, True),
            i2_lo=_opt(i2, True), M1_lo=_opt(c["M1"], True), M2_hi=_opt(M2, False),
            missing=missing)
