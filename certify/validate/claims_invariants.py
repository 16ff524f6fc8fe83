"""Claims that hold pointwise: no saturation after t0, and eq. equivalence.

Sampling limitation: both are checked at the recorded (grid) times only; between grid times
the trajectory is not seen.  Saturation: eq. quantizer_simus saturates a component h when
|h| > M, so under state quantization no component saturates iff max(max_i |X_i|, ||u||_inf)
<= M mu; under input quantization iff |U_nom| <= M mu (U_nom rebuilt from the recorded inputs).
"""

from __future__ import annotations

import numpy as np

from certify.validate.bounds import ClaimConstants
from certify.validate.decide import REL_ROUNDING, ClaimSides, Piece
from certify.validate.series import Series

__all__ = ["saturation_sides", "equivalence_sides"]


def saturation_sides(s: Series, c: ClaimConstants) -> ClaimSides:
    if s.k0 < 0:
        return ClaimSides((), premise_reason="the event never held: the law never quantized")
    k = s.k0 + 1  # the quantized law acts for t > t0
    if k >= s.t.size:
        return ClaimSides((), premise_reason="t0 is the horizon")
    if s.U_nom is not None:
        lhs = np.abs(s.U_nom[k:])
    else:
        lhs = np.maximum(np.max(np.abs(s.X[k:]), axis=1), s.norm_u[k:])
    return ClaimSides((Piece(s.t[k:], lhs, c.M * s.mu[k:]),))


def equivalence_sides(s: Series, c: ClaimConstants) -> ClaimSides:
    """M2 (|X| + ||u||) <= |X| + ||w|| <= M1 (|X| + ||u||) at every recorded time."""
    if c.M1_lo is None or c.M2_hi is None:
        return ClaimSides((), premise_reason="M1 or M2 is meaningless here")
    n_u, n_w = s.norm, s.norm_Xw
    ok = np.isfinite(n_w)
    # ||w||_inf is a float sum of u_i, the quadrature of K e^{A(x-y)} B u and K e^{Ax} X, whose
    # terms are bounded by M1 (|X| + ||u||_inf) together (eq. M1): its rounding is below
    # (N + n) eps M1 (|X| + ||u||) <= REL_ROUNDING M1 (|X| + ||u||) (1e-12 ~ 9000 eps).  Without
    # this, a tiny M2 (|X| + ||u||), e.g. 4.6e-163, against a ||w|| that cancelled to 0.0 was
    # called a violation although it is far below what the float evaluation resolves.
    rnd = REL_ROUNDING * max(1.0, c.M1_lo) * n_u
    return ClaimSides((Piece(s.t, c.M2_hi * n_u, n_w, ok, rnd),
                       Piece(s.t, n_w, c.M1_lo * n_u, ok, rnd)))
