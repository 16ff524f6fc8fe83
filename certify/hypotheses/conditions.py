"""The ball-arithmetic hypotheses of Theorems 1 and 2 (which constants they make meaningful is
recorded with each constant in :mod:`certify.constants.registry`).

Each hypothesis ``left < right`` is decided as upper(left) < lower(right) (TRUE), or
lower(left) >= upper(right) (FALSE), else UNKNOWN; the margin recorded is an enclosure of
right - left.  A constant whose definition needs a hypothesis that is not TRUE is reported as
meaningless with the reason, never as a number.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction

from flint import arb

from certify.numeric.balls import ball, lower_q, lt, unrecorded_reason, upper_q
from certify.numeric.truth import Truth
from certify.quantizers.pair import PairConstants
from certify.record import Record
from certify.result import Basis, CheckItem

__all__ = ["BallDecisions", "decide_ball_conditions", "margin_of"]

_ONE = arb(1)


def margin_of(value: arb) -> tuple[Fraction | None, Fraction | None]:
    if unrecorded_reason(value):  # not finite, or beyond what a certificate records exactly
        return None, None
    return lower_q(value), upper_q(value)


def _item(cid: str, ref: str, left: arb, right: arb, what: str) -> CheckItem:
    t = lt(left, right)
    lo, hi = margin_of(right - left)
    a, b = left.str(8, radius=False), right.str(8, radius=False)
    if t is Truth.TRUE:
        detail = f"{what} holds: {a} < {b}"
    elif t is Truth.FALSE:  # say what was found, and what was needed: never a false "a < b"
        detail = f"{what} fails: {a} \u2265 {b} (needs <)"
    else:
        detail = f"{what} is undecided: {a} vs {b} (needs <; the enclosures overlap)"
    return CheckItem(cid, ref, t, Basis.BALL, detail, lo, hi)


def _skipped(cid: str, ref: str, why: str) -> CheckItem:
    return CheckItem(cid, ref, Truth.UNKNOWN, Basis.SKIPPED, f"not decidable: {why}")


class BallDecisions(Record):
    items: dict[str, CheckItem]
    mmbar_gt_2delta: Truth  # M Mbar > 2 Delta_P (Theorem 1's gamma and t0 need it)
    #: False when Mbar is not even defined (M0 needs phi < 1 and varphi1 < 1): then more
    #: precision cannot decide M Mbar > 2 Delta_P, and must not be spent on it
    mmbar_decidable: bool = True

    def unknown(self) -> bool:
        """Some decision would benefit from more precision."""
        return any(i.verdict is Truth.UNKNOWN and i.basis is Basis.BALL
                   for i in self.items.values()) or (
            self.mmbar_decidable and self.mmbar_gt_2delta is Truth.UNKNOWN)


def decide_ball_conditions(v: Mapping[str, arb], pair: PairConstants,
                           theorem: int) -> BallDecisions:
    bar = "" if theorem == 1 else "-bar "
    items: dict[str, CheckItem] = {}
    items["small_gain"] = _item("small_gain", "eq. (small_gain)", v["small_gain_lhs"], _ONE,
                                "e^D/(1+lambda) (M_sigma|B|/sigma + 1) < 1")
    items["phi_lt_1"] = _item("phi_lt_1", "eq. (phi and psy)", v["phi"], _ONE, "phi < 1")
    if items["phi_lt_1"].verdict is Truth.TRUE:
        items["varphi1_lt_1"] = _item("varphi1_lt_1", "eq. (phi and psy)", v["varphi1"], _ONE,
                                      "varphi1 < 1")
    else:
        items["varphi1_lt_1"] = _skipped("varphi1_lt_1", "eq. (phi and psy)",
                                         "varphi1 divides by 1 - phi, and phi < 1 is not proved")
    items["small_gain2"] = _item("small_gain2", "eq. (small_gain2)", v["small_gain2_lhs"], _ONE,
                                 "(1+eps)/(1+lambda) e^{D(nu+1)} (M_sigma|B|(1+eps)/sigma + 1) < 1")
    for k, (truth, why) in (("quantizer_P1", pair.p1), ("quantizer_P2", pair.p2),
                            ("quantizer_P3", pair.p3)):
        ref = f"P{bar}{k[-1]}" if theorem == 1 else f"P-bar {k[-1]}"
        items[k] = CheckItem(k, ref, truth, pair.basis, why)
    items["M_gt_Delta"] = _item("M_gt_Delta", "Section 2.2: M > Delta", v["Delta_P"], ball(pair.M),
                                "Delta_P < M")
    m0_ok = (items["phi_lt_1"].verdict is Truth.TRUE
             and items["varphi1_lt_1"].verdict is Truth.TRUE)
    ref_dm = "eq. (conditionMDelta)" if theorem == 1 else "eq. (conditionMDeltainput)"
    mmbar = Truth.UNKNOWN
    if m0_ok:
        ratio = v["Delta_P"] / ball(pair.M)
        items["delta_over_M"] = _item("delta_over_M", ref_dm, ratio, v["threshold"],
                                      "Delta_P/M < threshold")
        items["Omega_lt_1"] = _item("Omega_lt_1", "eq. (Omega), Theorem 1/2: Omega < 1",
                                    v["Omega"], _ONE, "Omega < 1")
        # Theorem 2 has no -2 Delta term; Mbar > 0 when M0 is meaningful
        mmbar = lt(2 * v["Delta_P"], ball(pair.M) * v["Mbar"]) if theorem == 1 else Truth.TRUE
    else:
        why = "M0 (eq. M0) needs phi < 1 and varphi1 < 1"
        items["delta_over_M"] = _skipped("delta_over_M", ref_dm, why)
        items["Omega_lt_1"] = _skipped("Omega_lt_1", "eq. (Omega)", why)
    return BallDecisions(items, mmbar, m0_ok)
