"""The paper's Lax-Friedrichs scheme (Section simulation: dt = 0.01, dx = 0.02), for comparison.

u_i^{k+1} = (u_{i+1} + u_{i-1})/2 + (dt/(2dx)) (u_{i+1} - u_{i-1}) inside, first-order upwind at
the outflow x = 0, u_N^{k+1} = U(t_{k+1}); the ODE step is exact for u(0, .) linear between
grid times; the predictor integral is the trapezoid rule on the nodes with the end value
u(D^-, t) = U(t - dt), as in the characteristics kernel.  First order in dt (numerical
diffusion); O(N n) per step.  Same laws and zoom logic as :mod:`certify.simulate.kernel`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from certify.laws import fixed, switched_input, switched_state, unquantized
from certify.laws.quantizer import estimate_q, estimate_q_mu
from certify.laws.zoom import (
    estimate_zoom_in_index,
    estimate_zoom_out_index,
    zoom_in_mu,
    zoom_out_mu,
)
from certify.simulate.ring import finish, record

__all__ = ["run_lax_friedrichs"]

_UNQ = unquantized.CODE
_FIX = fixed.CODE
_SWS = switched_state.CODE
_SWI = switched_input.CODE


@njit(cache=True, parallel=True)
def run_lax_friedrichs(law: int, steps: int, rec_every: int, dx: float, dt: float,
                       Phi: np.ndarray, Gam0: np.ndarray, Gam1: np.ndarray, G: np.ndarray,
                       Bm: np.ndarray, Km: np.ndarray, KeAD: np.ndarray, qpar: np.ndarray,
                       zpar: np.ndarray, plant_of: np.ndarray, X0: np.ndarray, U0: np.ndarray,
                       rec_X: np.ndarray, rec_U: np.ndarray, rec_mu: np.ndarray,
                       rec_norm: np.ndarray, t0_out: np.ndarray, norm_max: np.ndarray,
                       sw_t: np.ndarray, sw_mu: np.ndarray, sw_n: np.ndarray,
                       X_end: np.ndarray, u_end: np.ndarray) -> None:
    """Arguments as :func:`certify.simulate.kernel.run_characteristics` (Phi, Gam0, Gam1 for
    the step dt; G on the dx grid)."""
    nb = X0.shape[0]
    n = X0.shape[1]
    N1 = U0.shape[1]
    N = N1 - 1
    r = dt / dx
    maxsw = sw_t.shape[1]
    for b in prange(nb):
        p = plant_of[b]
        M = qpar[p, 0]
        sq = qpar[p, 1]
        pf = qpar[p, 2] > 0.5
        lay = qpar[p, 3]
        mu0 = zpar[p, 0]
        Mbar1 = zpar[p, 1]
        normA = zpar[p, 2]
        tau = zpar[p, 3]
        Omega = zpar[p, 4]
        T = zpar[p, 5]
        rhs = zpar[p, 6]
        quant = law == _FIX or law == _SWS  # noqa: SIM109 - plain int tests for numba
        switched = law == _SWS or law == _SWI  # noqa: SIM109 - plain int tests for numba
        u = U0[b].copy()
        un = np.empty(N1)
        X = X0[b].copy()
        Xn = np.empty(n)
        closed = not switched
        jz = 0
        mu = mu0
        if switched:
            jz = estimate_zoom_out_index(0.0, tau)
            mu = zoom_out_mu(jz, Mbar1, normA, tau, mu0)
        iz = 1
        mu_t0 = mu
        t0 = -1.0
        nsw = 0
        nm = 0.0
        for k in range(steps + 1):
            t = k * dt
            if k > 0:
                for i in range(1, N):
                    un[i] = 0.5 * (u[i + 1] + u[i - 1]) + 0.5 * r * (u[i + 1] - u[i - 1])
                un[0] = u[0] + r * (u[1] - u[0])
                for a in range(n):
                    s = Gam0[p, a] * u[0] + Gam1[p, a] * un[0]
                    for c in range(n):
                        s += Phi[p, a, c] * X[c]
                    Xn[a] = s
                for a in range(n):
                    X[a] = Xn[a]
                U_prev = u[N]
                if switched and not closed:
                    j_new = estimate_zoom_out_index(t, tau)
                    if j_new != jz:
                        jz = j_new
                        mu = zoom_out_mu(jz, Mbar1, normA, tau, mu0)
                        if nsw < maxsw:
                            sw_t[b, nsw] = (jz - 1) * tau
                            sw_mu[b, nsw] = mu
                        nsw += 1
                elif switched and closed:
                    i_new = estimate_zoom_in_index(t, t0, T)
                    if i_new != iz:
                        iz = i_new
                        mu = zoom_in_mu(iz, mu_t0, Omega)
                        if nsw < maxsw:
                            sw_t[b, nsw] = t0 + (iz - 1) * T
                            sw_mu[b, nsw] = mu
                        nsw += 1
                KJ = 0.0
                KeX = 0.0
                for i in range(N1):
                    v = U_prev if i == N else un[i]
                    if quant:
                        v = estimate_q_mu(v, mu, M, sq, pf, lay)
                    wgt = 0.5 * dx if (i == 0 or i == N) else dx
                    for a in range(n):
                        KJ += Km[p, a] * G[p, i, a] * wgt * v
                for a in range(n):
                    xa = estimate_q_mu(X[a], mu, M, sq, pf, lay) if quant else X[a]
                    KeX += KeAD[p, a] * xa
                if law == _UNQ:
                    U = unquantized.estimate_control(KeX, KJ)
                elif law == _FIX:
                    U = fixed.estimate_control(KeX, KJ)
                elif law == _SWS:
                    U = switched_state.estimate_control(closed, KeX, KJ)
                else:
                    U = switched_input.estimate_control(closed, KeX + KJ, mu, M, sq, pf, lay)
                un[N] = U
                for i in range(N1):
                    u[i] = un[i]
            sup_u = 0.0
            umax = u[0]
            umin = u[0]
            for i in range(N1):
                umax = max(umax, u[i])
                umin = min(umin, u[i])
            sup_u = max(abs(umax), abs(umin))
            nx = 0.0
            for a in range(n):
                nx += X[a] * X[a]
            nx = math.sqrt(nx)
            if switched and not closed:
                if law == _SWS:
                    nq = 0.0
                    for a in range(n):
                        qa = estimate_q(X[a] / mu, M, sq, pf, lay)
                        nq += qa * qa
                    sup_q = max(abs(estimate_q(umax / mu, M, sq, pf, lay)),
                                abs(estimate_q(umin / mu, M, sq, pf, lay)))
                    hit = switched_state.estimate_event(math.sqrt(nq), sup_q, mu, rhs)
                else:
                    hit = switched_input.estimate_event(nx, sup_u, mu, rhs)
                if hit:
                    closed = True
                    t0 = t
                    mu_t0 = mu
                    iz = 1
            norm = nx + sup_u
            if norm > nm or k == 0:
                nm = norm
            if k % rec_every == 0:
                record(b, k // rec_every, X, u[N], mu, norm, rec_X, rec_U, rec_mu, rec_norm)
        t0_out[b] = t0
        norm_max[b] = nm
        sw_n[b] = nsw
        finish(b, X, u, 0, X_end, u_end)  # a plain array: node i at index i
