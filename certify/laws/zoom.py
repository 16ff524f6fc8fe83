"""The zoom schedule mu(t) of eqs. switching_parameter and switching_parameterinput.

Zoom out: mu = Mbar1 e^{2|A| j tau} mu0 on [(j-1) tau, j tau]; the closed intervals overlap at
t = j tau, where certify takes the later one, j = floor(t/tau) + 1 (the upper limit
j <= floor(t0/tau) + 1 of the paper).  Zoom in: mu = mu(t0) on (t0, t0 + T], multiplied by Omega
on each later interval (t0 + (i-1)T, t0 + iT], i.e. mu = mu(t0) Omega^(i-1) with
i = ceil((t - t0)/T).
"""

from __future__ import annotations

import math
from typing import Final

from numba import njit

__all__ = ["estimate_zoom_out_index", "estimate_zoom_in_index", "zoom_out_mu", "zoom_in_mu",
           "GRID_EPS"]

#: Relative slack for grid times that should sit exactly on j tau or t0 + i T but carry
#: rounding error from k * dt (k * dt is within a few ulps of the exact multiple).
GRID_EPS: Final = 1e-9


@njit(cache=True, inline="always")
def estimate_zoom_out_index(t: float, tau: float) -> int:
    """j = floor(t / tau) + 1."""
    return int(math.floor(t / tau + GRID_EPS)) + 1


@njit(cache=True, inline="always")
def estimate_zoom_in_index(t: float, t0: float, T: float) -> int:
    """i = ceil((t - t0) / T) (>= 1 for t > t0)."""
    i = int(math.ceil((t - t0) / T - GRID_EPS))
    return i if i >= 1 else 1


@njit(cache=True, inline="always")
def zoom_out_mu(j: int, Mbar1: float, norm_A: float, tau: float, mu0: float) -> float:
    """Mbar1 e^{2 |A| j tau} mu0."""
    return Mbar1 * math.exp(2.0 * norm_A * j * tau) * mu0


@njit(cache=True, inline="always")
def zoom_in_mu(i: int, mu_t0: float, Omega: float) -> float:
    """mu(t0) Omega^(i-1)."""
    return mu_t0 * Omega ** (i - 1)
