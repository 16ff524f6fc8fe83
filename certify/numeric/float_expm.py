"""A float matrix exponential for estimates (steering and simulation; never deciding)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import NDArray

__all__ = ["estimate_expm"]


def estimate_expm(M: NDArray[np.float64]) -> NDArray[np.float64]:
    """e^M (float): Taylor of degree 19 after scaling to |M|_inf <= 1/4, then squaring.

    Used instead of scipy.linalg.expm: for the small matrices here it is several times faster,
    and scipy's LAPACK-based Pade step stalls erratically (up to ~100x) when other threads hold
    the cores.  The truncation error (1/4)^20 / 20! is far below double rounding.
    """
    n = M.shape[0]
    nrm = float(np.abs(M).sum(axis=1).max())
    s = max(0, math.ceil(math.log2(nrm / 0.25))) if nrm > 0.25 else 0
    X = M / (2.0**s)
    E = np.eye(n)
    term = np.eye(n)
    for k in range(1, 20):
        term = term @ X / k
        E = E + term
    for _ in range(s):
        E = E @ E
    return E
