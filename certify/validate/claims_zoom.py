"""Claims of the zoom-in phase: Lemma 2 (Lemma 4) on each interval and eq. bound_Norm_X_u_i2.

Convention (the paper leaves it open): on the zoom-in interval i, (t0 + (i-1)T, t0 + iT],
Lemma 2 is applied with its "fixed mu" the value mu_i the law uses on that interval (as the
proof of Theorem 1 does: eq. normXu1 on interval i is eq. hyplemma2 of interval i+1 with
mu_{i+1} = Omega mu_i), its t0 the interval's start; the state at the start is read at the last
grid time <= the start (the exponential factor then starts there too, which only lowers the
right side).
"""

from __future__ import annotations

import numpy as np

from certify.validate.bounds import ClaimConstants
from certify.validate.decide import ClaimSides, Piece
from certify.validate.series import Series

__all__ = ["lemma2_sides", "i2_sides"]


def lemma2_sides(s: Series, c: ClaimConstants, start_err: list[float] | None = None
                 ) -> ClaimSides:
    """eq. norm_X_w (norm_X_winput) on every interval whose start satisfies eq. hyplemma2
    (hyplemma4input), with eq. normXu1 (normXu1input) at its last grid time when complete.

    ``start_err[i]``: the error estimate of |X| + ||w|| at interval i's start; the premise is
    taken to hold only when it holds with that margin."""
    M0, dlt, floor, hyp = c.M0_lo, c.delta_hi, c.lemma2_floor_lo, c.lemma2_hyp_lo
    if M0 is None or dlt is None or floor is None or hyp is None:
        return ClaimSides((), premise_reason="Lemma 2's constants are meaningless here")
    if not s.intervals:
        return ClaimSides((), premise_reason="no zoom-in interval within the horizon")
    nXw = s.norm_Xw
    pieces = []
    failed = []
    for j, iv in enumerate(s.intervals):
        ks, k1, k2 = iv.k_start, iv.k_first, iv.k_last
        mu_i = float(s.mu[k1])
        start = float(nXw[ks])
        margin = start_err[j] if start_err is not None and j < len(start_err) else 0.0
        ok = start + margin <= hyp * mu_i
        if not ok:
            failed.append(iv.i)
        tt = s.t[k1:k2 + 1]
        rhs = np.maximum(M0 * np.exp(-dlt * (tt - s.t[ks])) * start, floor * mu_i)
        if iv.complete:
            rhs = rhs.copy()
            rhs[-1] = floor * mu_i  # eq. normXu1 at the interval's end
        pieces.append(Piece(tt, nXw[k1:k2 + 1], rhs, np.full(tt.shape, ok)))
    why = ""
    if failed:
        why = (f"premise (hyplemma{'2' if c.theorem == 1 else '4input'}) fails at the start "
               f"of interval(s) {', '.join(map(str, failed[:8]))}"
               + (" ..." if len(failed) > 8 else ""))
    return ClaimSides(tuple(pieces), premise_reason=why)


def i2_sides(s: Series, c: ClaimConstants) -> ClaimSides:
    """|X(t)| + ||w(t)||_inf <= Omega^(i-1) M2 M mu(t0) = M2 M mu_i on interval i (Theorem 2:
    divided by M3), with mu_i the simulated zoom."""
    if c.i2_lo is None:
        return ClaimSides((), premise_reason="M2 is meaningless here")
    if not s.intervals:
        return ClaimSides((), premise_reason="no zoom-in interval within the horizon")
    nXw = s.norm_Xw
    pieces = tuple(Piece(s.t[iv.k_first:iv.k_last + 1], nXw[iv.k_first:iv.k_last + 1],
                         c.i2_lo * s.mu[iv.k_first:iv.k_last + 1]) for iv in s.intervals)
    return ClaimSides(pieces)
