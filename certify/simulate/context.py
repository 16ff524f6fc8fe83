"""A trajectory's constants, formed once before its time loop (shared by the schemes)."""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from certify.simulate.schedule import QPar, ZoomPar, quant_par, quantizes_measurements, zoom_par
from certify.simulate.state import W_SUP, Mats, Plan

__all__ = ["Ctx", "make_context"]


class Ctx(NamedTuple):
    """A trajectory's constants: its index and plant, the law and flags, the grid, the
    trapezoid's end corrections K B dx/2 and K e^{AD} B dx/2, the quantizer and the schedule;
    qbuf: the buffer is kept quantized; with_w: the sliding ||w||; sep_w: with its own sum."""

    b: int
    law: int
    flags: int
    N: int
    dx: float
    kB2: float
    kG02: float
    qbuf: bool
    with_w: bool
    sep_w: bool
    qp: QPar
    zp: ZoomPar


@njit(cache=True, inline="always")
def make_context(b: int, plan: Plan, mats: Mats, p: int, N: int) -> Ctx:
    law, dx = plan.law, plan.dx
    kB2 = 0.0  # K B dx/2 and K e^{AD} B dx/2: the trapezoid's end corrections
    kG02 = 0.0
    for a in range(mats.B.shape[1]):
        kB2 += 0.5 * dx * mats.K[p, a] * mats.B[p, a]
        kG02 += 0.5 * dx * mats.K[p, a] * mats.G[p, 0, a]
    qbuf = quantizes_measurements(law)
    with_w = (plan.flags & W_SUP) != 0
    return Ctx(b, law, plan.flags, N, dx, kB2, kG02, qbuf, with_w, with_w and qbuf,
               quant_par(mats.qpar, p), zoom_par(mats.zpar, p, law))
