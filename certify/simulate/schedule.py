"""The zoom schedule and the event along one trajectory, shared by every scheme.

:class:`Zoom` is the trajectory's schedule state between grid times; :func:`zoom_advance`
applies eqs. switching_parameter / switching_parameterinput at grid time t (the formulas are
:mod:`certify.laws.zoom`'s) and logs each switch; :func:`event_hit` tests eq. first_time_t0
(Theorem 1) or eq. bound_in_time_t0input (Theorem 2) and :func:`zoom_close` starts the zoom in.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from certify.laws import fixed, switched_input, switched_state
from certify.laws.quantizer import estimate_q
from certify.laws.zoom import (
    GRID_EPS,
    estimate_zoom_in_index,
    estimate_zoom_out_index,
    zoom_in_mu,
    zoom_out_mu,
)

__all__ = ["Zoom", "ZoomPar", "QPar", "zoom_par", "quant_par", "zoom_start", "zoom_advance",
           "zoom_close", "event_hit", "is_switched", "quantizes_measurements"]

_FIX = fixed.CODE
_SWS = switched_state.CODE
_SWI = switched_input.CODE


class ZoomPar(NamedTuple):
    """A plant's schedule: mu0 (or the fixed mu), Mbar1, |A|, tau, Omega, T, the event's rhs."""

    mu0: float
    Mbar1: float
    normA: float
    tau: float
    Omega: float
    T: float
    rhs: float
    switched: bool


class QPar(NamedTuple):
    """The quantizer of eq. quantizer_simus: saturation M, step, paper floor, layer."""

    M: float
    step: float
    pf: bool
    layer: float


class Zoom(NamedTuple):
    """closed: the event has held (zooming in); jz, iz: interval indices; mu and 1/mu; mu(t0),
    t0 (-1 before the event); nsw: switches so far."""

    closed: bool
    jz: int
    iz: int
    mu: float
    imu: float
    mu_t0: float
    t0: float
    nsw: int


@njit(cache=True, inline="always")
def is_switched(law: int) -> bool:
    return law == _SWS or law == _SWI  # noqa: SIM109 - plain int tests for numba


@njit(cache=True, inline="always")
def quantizes_measurements(law: int) -> bool:
    """The laws that feed back q1(X/mu) and q2(u/mu) (the buffer is kept quantized)."""
    return law == _FIX or law == _SWS  # noqa: SIM109 - plain int tests for numba


@njit(cache=True, inline="always")
def zoom_par(zpar: np.ndarray, p: int, law: int) -> ZoomPar:
    z = zpar[p]
    return ZoomPar(z[0], z[1], z[2], z[3], z[4], z[5], z[6], is_switched(law))


@njit(cache=True, inline="always")
def quant_par(qpar: np.ndarray, p: int) -> QPar:
    q = qpar[p]
    return QPar(q[0], q[1], q[2] > 0.5, q[3])


@njit(cache=True, inline="always")
def zoom_start(zp: ZoomPar) -> Zoom:
    """mu(0): the first zoom-out value for a switched law, the fixed mu otherwise."""
    if zp.switched:
        jz = estimate_zoom_out_index(0.0, zp.tau)
        mu = zoom_out_mu(jz, zp.Mbar1, zp.normA, zp.tau, zp.mu0)
    else:
        jz = 0
        mu = zp.mu0
    return Zoom(not zp.switched, jz, 1, mu, 1.0 / mu, mu, -1.0, 0)


@njit(cache=True, inline="always")
def _log_switch(z: Zoom, t_sw: float, sw_t: np.ndarray, sw_mu: np.ndarray, b: int) -> None:
    if z.nsw < sw_t.shape[1]:
        sw_t[b, z.nsw] = t_sw
        sw_mu[b, z.nsw] = z.mu


@njit(cache=True, inline="always")
def zoom_advance(z: Zoom, zp: ZoomPar, t: float, sw_t: np.ndarray, sw_mu: np.ndarray,
                 b: int) -> tuple[Zoom, bool]:
    """mu at grid time t > 0; (new state, whether mu changed).  The pre-tests skip the
    index computation on the steps where it cannot have moved."""
    if not zp.switched:
        return z, False
    if not z.closed:
        if t < (z.jz - GRID_EPS) * zp.tau:  # floor(t/tau) + 1 > jz needs t >= ~jz tau
            return z, False
        j = estimate_zoom_out_index(t, zp.tau)
        if j == z.jz:
            return z, False
        mu = zoom_out_mu(j, zp.Mbar1, zp.normA, zp.tau, zp.mu0)
        nz = Zoom(False, j, z.iz, mu, 1.0 / mu, z.mu_t0, z.t0, z.nsw)
        _log_switch(nz, (j - 1) * zp.tau, sw_t, sw_mu, b)
    else:
        if not t > z.t0 + (z.iz + GRID_EPS) * zp.T:  # ceil((t - t0)/T) > iz needs this
            return z, False
        i = estimate_zoom_in_index(t, z.t0, zp.T)
        if i == z.iz:
            return z, False
        mu = zoom_in_mu(i, z.mu_t0, zp.Omega)
        nz = Zoom(True, z.jz, i, mu, 1.0 / mu, z.mu_t0, z.t0, z.nsw)
        _log_switch(nz, z.t0 + (i - 1) * zp.T, sw_t, sw_mu, b)
    return Zoom(nz.closed, nz.jz, nz.iz, nz.mu, nz.imu, nz.mu_t0, nz.t0, nz.nsw + 1), True


@njit(cache=True, inline="always")
def zoom_close(z: Zoom, t: float) -> Zoom:
    """The event held at t: t0 = t, the zoom in starts from mu(t0)."""
    return Zoom(True, z.jz, 1, z.mu, z.imu, z.mu, t, z.nsw)


@njit(cache=True, inline="always")
def event_hit(law: int, X: np.ndarray, umax: float, umin: float, nx: float, z: Zoom,
              zp: ZoomPar, qp: QPar) -> bool:
    """The event at a grid time from the complete window (u's max and min over it)."""
    mu = z.mu
    if law == _SWS:
        nq = 0.0
        for a in range(X.shape[0]):
            qa = estimate_q(X[a] / mu, qp.M, qp.step, qp.pf, qp.layer)
            nq += qa * qa
        sup_q = max(abs(estimate_q(umax / mu, qp.M, qp.step, qp.pf, qp.layer)),
                    abs(estimate_q(umin / mu, qp.M, qp.step, qp.pf, qp.layer)))
        return switched_state.estimate_event(math.sqrt(nq), sup_q, mu, zp.rhs)
    return switched_input.estimate_event(nx, max(abs(umax), abs(umin)), mu, zp.rhs)
