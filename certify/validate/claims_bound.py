"""The theorem's bound along the trajectory: eq. stability_result_u (stability_result_uinput),
as printed and with the corrected coefficient of errata E4."""

from __future__ import annotations

import numpy as np

from certify.validate.decide import ClaimSides, Piece
from certify.validate.series import Series

__all__ = ["bound_sides"]


def bound_sides(s: Series, coef: float | None, rate: float | None, what: str) -> ClaimSides:
    """|X(t)| + ||u(t)||_inf <= coef e^{rate t} at every recorded time t >= 0."""
    if coef is None or rate is None:
        return ClaimSides((), premise_reason=f"{what} is meaningless for this plant")
    with np.errstate(over="ignore"):
        rhs = coef * np.exp(rate * s.t)
    return ClaimSides((Piece(s.t, s.norm, rhs),))
