"""Claims of the theorem's bound and of the zoom-out phase (Theorems 1/2, Lemmas 1/3)."""

from __future__ import annotations

import math

import numpy as np

from certify.validate.bounds import ClaimConstants
from certify.validate.decide import ClaimSides, Piece
from certify.validate.series import Series

__all__ = ["bound_sides", "t0_sides", "at_t0_sides", "PAPER_REFS"]

PAPER_REFS = {
    1: {"thm_bound_printed": "Theorem 1, eq. (stability_result_u), as printed",
        "thm_bound_corrected": "Theorem 1, eq. (stability_result_u) with errata E4",
        "lemma1_t0": "Lemma 1, eq. (t0)",
        "lemma1_at_t0": "Lemma 1, eq. (bound_in_time_t0)",
        "lemma2_interval": "Lemma 2, eqs. (norm_X_w), (normXu1) under (hyplemma2)",
        "bound_i2": "proof of Theorem 1, eq. (bound_Norm_X_u_i2)",
        "no_saturation": "proof of Lemma 2: P1 applies (no saturation after t0)",
        "equivalence": "eq. (equivalence) with eqs. (M1), (M2)"},
    2: {"thm_bound_printed": "Theorem 2, eq. (stability_result_uinput), as printed",
        "thm_bound_corrected": "Theorem 2, eq. (stability_result_uinput) with errata E4",
        "lemma1_t0": "Lemma 3, eq. (t0input)",
        "lemma1_at_t0": "Lemma 3, eq. (bound_in_time_t0input)",
        "lemma2_interval": "Lemma 4, eqs. (norm_X_winput), (normXu1input) under "
                           "(hyplemma4input)",
        "bound_i2": "proof of Theorem 2: eq. (bound_Norm_X_u_i2) with M2 M / M3",
        "no_saturation": "proof of Lemma 4: P1-bar applies (|U_nom| <= M mu after t0)",
        "equivalence": "eq. (equivalence) with eqs. (M1), (M2)"},
}


def bound_sides(s: Series, coef: float | None, rate: float | None, what: str) -> ClaimSides:
    """|X(t)| + ||u(t)||_inf <= coef e^{rate t} at every recorded time t >= 0."""
    if coef is None or rate is None:
        return ClaimSides((), premise_reason=f"{what} is meaningless for this plant")
    with np.errstate(over="ignore"):
        rhs = coef * np.exp(rate * s.t)
    return ClaimSides((Piece(s.t, s.norm, rhs),))


def t0_sides(s: Series, c: ClaimConstants, horizon: float) -> ClaimSides:
    """The simulated t0 against eq. t0 (t0input): the event is checked at grid times only, so
    the simulated t0 may exceed the first instant of the event by less than dt."""
    b = c.t0_bound_lo
    if b is None:
        return ClaimSides((), premise_reason="the bound on t0 is meaningless for this plant")
    src = "event grid dt"
    if math.isnan(s.t0):
        if horizon <= b:
            return ClaimSides((), premise_reason=f"the event did not occur by the horizon "
                              f"{horizon:.6g} <= the bound {b:.6g}")
        return ClaimSides((Piece.point(horizon, horizon, b),), s.dt, src,
                          notes=(f"the event never held by t = {horizon:.6g}",))
    return ClaimSides((Piece.point(s.t0, s.t0, b),), s.dt, src)


def at_t0_sides(s: Series, c: ClaimConstants) -> ClaimSides:
    """|X(t0)| + ||u(t0)||_inf <= M Mbar mu(t0) (Theorem 2: M Mbar mu(t0) / M3)."""
    if c.at_t0_lo is None:
        return ClaimSides((), premise_reason="Mbar is meaningless for this plant")
    if s.k0 < 0:
        return ClaimSides((), premise_reason="the event never held (no t0)")
    k = s.k0
    return ClaimSides((Piece.point(float(s.t[k]), float(s.norm[k]),
                                   c.at_t0_lo * float(s.mu[k])),))
