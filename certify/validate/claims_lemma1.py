"""Claims of the zoom-out phase: Lemma 1 (Lemma 3 under Theorem 2)."""

from __future__ import annotations

import math

from certify.validate.bounds import ClaimConstants
from certify.validate.decide import ClaimSides, Piece
from certify.validate.series import Series

__all__ = ["t0_sides", "at_t0_sides"]


def t0_sides(s: Series, c: ClaimConstants, horizon: float) -> ClaimSides:
    """The simulated t0 against eq. t0 (t0input): the event is checked at grid times only, so
    the simulated t0 may exceed the first instant of the event by less than dt (never fall
    short of it): that bound is one-sided, it guards a violation but is no margin "holds"
    needs."""
    b = c.t0_bound_lo
    if b is None:
        return ClaimSides((), premise_reason="the bound on t0 is meaningless for this plant")
    src = "event grid dt"
    if math.isnan(s.t0):
        if horizon <= b:
            return ClaimSides((), premise_reason=f"the event did not occur by the horizon "
                              f"{horizon:.6g} <= the bound {b:.6g}")
        return ClaimSides((Piece.point(horizon, horizon, b),), s.dt, src, extra_one_sided=True,
                          notes=(f"the event never held by t = {horizon:.6g}",))
    return ClaimSides((Piece.point(s.t0, s.t0, b),), s.dt, src, extra_one_sided=True)


def at_t0_sides(s: Series, c: ClaimConstants) -> ClaimSides:
    """|X(t0)| + ||u(t0)||_inf <= M Mbar mu(t0) (Theorem 2: M Mbar mu(t0) / M3)."""
    if c.at_t0_lo is None:
        return ClaimSides((), premise_reason="Mbar is meaningless for this plant")
    if s.k0 < 0:
        return ClaimSides((), premise_reason="the event never held (no t0)")
    k = s.k0
    return ClaimSides((Piece.point(float(s.t[k]), float(s.norm[k]),
                                   c.at_t0_lo * float(s.mu[k])),))
