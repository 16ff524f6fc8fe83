"""The paper's Lax-Friedrichs scheme (Section simulation: dt = 0.01, dx = 0.02), for comparison.

u_i^{k+1} = (u_{i+1} + u_{i-1})/2 + (dt/(2dx)) (u_{i+1} - u_{i-1}) inside, first-order upwind at
the outflow x = 0, u_N^{k+1} = U(t_{k+1}); the ODE step is exact for u(0, .) linear between
grid times; the predictor integral is the trapezoid rule on the nodes with the end value
u(D^-, t) = U(t - dt), as in the characteristics kernel.  First order in dt (numerical
diffusion); O(N n) per step.  The zoom schedule, event, law and recording are the ones shared
with :mod:`certify.simulate.kernel`.  ``Signal.W_SUP`` (``w_inf``) is computed here from the
whole buffer at the recorded times (this scheme's transport is not exact, so w is not a sliding
stream); ``w_sup`` (``want_w``) stays NaN, as it always has for this scheme.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from certify.laws.quantizer import estimate_q_mu
from certify.simulate.context import Ctx, make_context
from certify.simulate.law_step import control, saturation_bits, state_term
from certify.simulate.packed import Call, close_batch, unpack, unpack_one, views_of
from certify.simulate.recording import Sample, finish, norm2, rec_step, record
from certify.simulate.ring import Work, borrow_work, w_sup, work_in
from certify.simulate.schedule import Zoom, event_hit, zoom_advance, zoom_close, zoom_start
from certify.simulate.state import (
    SATURATION,
    W_SUP,
    Init,
    Mats,
    Plan,
    PlantView,
    Rec,
    borrow_rec,
    plant_index,
    plant_view,
)
from certify.simulate.workers import chunk_size, claim, new_counter

__all__ = ["run_lax_friedrichs", "run_lax_friedrichs_one"]


@njit(cache=True, inline="always")
def _transport_ode(u: np.ndarray, un: np.ndarray, X: np.ndarray, Xn: np.ndarray,
                   Phi: np.ndarray, Gam0: np.ndarray, Gam1: np.ndarray, r: float) -> None:
    """Lax-Friedrichs inside, upwind at x = 0 (into un); the exact ODE step."""
    N = u.shape[0] - 1
    n = X.shape[0]
    for i in range(1, N):
        un[i] = 0.5 * (u[i + 1] + u[i - 1]) + 0.5 * r * (u[i + 1] - u[i - 1])
    un[0] = u[0] + r * (u[1] - u[0])
    for a in range(n):
        s = Gam0[a] * u[0] + Gam1[a] * un[0]
        for c in range(n):
            s += Phi[a, c] * X[c]
        Xn[a] = s
    for a in range(n):
        X[a] = Xn[a]


@njit(cache=True, inline="always")
def _control(cx: Ctx, z: Zoom, u: np.ndarray, un: np.ndarray, X: np.ndarray, K: np.ndarray,
             G: np.ndarray, KeAD: np.ndarray) -> tuple[float, float]:
    """U(t_{k+1}) from the trapezoid on the new nodes (y = D: U(t_k)); (U, U_nom)."""
    N, dx, qp = cx.N, cx.dx, cx.qp
    U_prev = u[N]
    KJ = 0.0
    for i in range(N + 1):
        v = U_prev if i == N else un[i]
        if cx.qbuf:
            v = estimate_q_mu(v, z.mu, qp.M, qp.step, qp.pf, qp.layer)
        wgt = 0.5 * dx if (i == 0 or i == N) else dx
        for a in range(X.shape[0]):
            KJ += K[a] * G[i, a] * wgt * v
    KeX = state_term(cx.law, KeAD, X, z, qp)
    return control(cx.law, z.closed, KeX, KJ, z.mu, qp), KeX + KJ


@njit(cache=True)
def _trajectory_lf(b: int, plan: Plan, mats: Mats, init: Init, rec: Rec,
                   scratch: np.ndarray) -> None:
    p = plant_index(init, b)
    N1 = init.U0.shape[1]
    N = N1 - 1
    cx = make_context(b, plan, mats, p, N)
    pv = plant_view(mats, p)
    wk = work_in(scratch, init.X0.shape[1], N1)  # the worker's region (certify.simulate.packed)
    for i in range(N1):
        wk.R[i] = init.U0[b, i]
    for a in range(wk.X.shape[0]):
        wk.X[a] = init.X0[b, a]
    r = plan.dt / plan.dx
    z = zoom_start(cx.zp)
    w = borrow_work(wk)  # borrowed views in the loop (certify.simulate.borrow)
    u, un, X, Xn = w.R, w.Q, w.X, w.Xn
    Phi, Gam0, Gam1, K, G, KeAD = pv.Phi, pv.Gam0, pv.Gam1, pv.K, pv.G, pv.KeAD
    rb = borrow_rec(rec)
    sw_t, sw_mu = rb.sw_t, rb.sw_mu
    nm = 0.0
    sat = 0
    rs = 0  # the next recorded sample, at step rec_step(rs, ...)
    next_rec = 0
    for k in range(plan.steps + 1):
        t = k * plan.dt
        unom = math.nan
        if k > 0:
            _transport_ode(u, un, X, Xn, Phi, Gam0, Gam1, r)
            z, _ = zoom_advance(z, cx.zp, t, sw_t, sw_mu, b)
            U, unom = _control(cx, z, u, un, X, K, G, KeAD)
            un[N] = U
            for i in range(N1):
                u[i] = un[i]
        umax = u[0]
        umin = u[0]
        for i in range(N1):
            umax = max(umax, u[i])
            umin = min(umin, u[i])
        sup_u = max(abs(umax), abs(umin))
        nx = norm2(X)
        if cx.flags & SATURATION:
            sat |= saturation_bits(cx.law, X, sup_u, unom, z, cx.qp)
        if cx.zp.switched and not z.closed and event_hit(cx.law, X, umax, umin, nx, z, cx.zp,
                                                         cx.qp):
            z = zoom_close(z, t)
        norm = nx + sup_u
        if norm > nm or k == 0:
            nm = norm
        if k == next_rec:
            _record_lf(cx, w, pv, rs, Sample(u[N], z.mu, norm, nx, sup_u, math.nan, sat), rb)
            rs += 1
            next_rec = rec_step(rs, plan.steps, plan.n_rec)
            sat = 0
    finish(rb, b, X, u, 0, nm, z.t0, z.nsw)  # a plain array: node i at index i


@njit(cache=True)
def _record_lf(cx: Ctx, wk: Work, pv: PlantView, r: int, s: Sample, rec: Rec) -> None:
    w = w_sup(wk, 0, pv.E, pv.B, pv.K, cx.dx) if cx.flags & W_SUP else math.nan
    record(rec, cx.flags, cx.b, r, wk.X,
           Sample(s.U, s.mu, s.norm, s.nx, s.sup_u, w, s.sat))


@njit(cache=True)
def _worker(call: Call, w: int, counter: np.ndarray) -> None:
    """Worker w of a parallel batch (:mod:`certify.simulate.workers`), each trajectory a
    call of _trajectory_lf."""
    plan, mats, init, rec, scratch = views_of(call)
    lo, hi = call[6][0], call[6][1]
    chunk = chunk_size(hi - lo, init.workers)
    first = lo + chunk * claim(counter)
    while first < hi:
        for b in range(first, min(first + chunk, hi)):
            _trajectory_lf(b, plan, mats, init, rec, scratch[w])
        first = lo + chunk * claim(counter)


@njit(cache=True, parallel=True)
def _batch(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray, plant_of: np.ndarray,
           workers: int, out: np.ndarray, rows: tuple[int, int, int, int]) -> None:
    """Trajectories rows[0]..rows[1]-1 on numba's threads, shared out dynamically
    (:mod:`certify.simulate.workers`; a parfor takes the call's arguments one by one, not as
    one tuple)."""
    counter = new_counter()
    for w in prange(workers):
        _worker((cst, X0, U0, plant_of, workers, out, rows), w, counter)


@njit(cache=True)
def run_lax_friedrichs(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray, plant_of: np.ndarray,
        workers: int, out: np.ndarray,
        rows: tuple[int, int, int, int]) -> int:
    """As :func:`certify.simulate.kernel.run_characteristics` (``mats`` Phi, Gam0, Gam1 for
    the step plan.dt; G and E on the dx grid).
    Arguments packed as :func:`certify.simulate.packed.unpack` reads them; returns the
    largest switch count."""
    plan, mats, init, rec, scratch = unpack(cst, X0, U0, plant_of, workers, out, rows)
    _batch(cst, X0, U0, plant_of, workers, out, rows)
    return close_batch(plan, rec, rows[0], rows[1])


@njit(cache=True)
def run_lax_friedrichs_one(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray,
        out: np.ndarray, maxsw: int) -> int:
    """:func:`run_lax_friedrichs` of trajectory 0 on plant 0 (``run()`` of one trajectory,
    :func:`~certify.simulate.packed.unpack_one`)."""
    plan, mats, init, rec, scratch = unpack_one(cst, X0, U0, out, maxsw)
    _trajectory_lf(0, plan, mats, init, rec, scratch[0])
    return close_batch(plan, rec, 0, 1)
