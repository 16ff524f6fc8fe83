"""Method-of-characteristics kernel for the closed loop (numba, batched, parallel).

The plant eqs. pde_representation-pde_representation1 on the grid x_i = i dx, dx = dt = D/N.
Along characteristics the transport part is exact: the node values of u are a stream
s_0, s_1, ... (s_0..s_N = u0(x_i), s_{N+k} = U(t_k)) and at step k node i holds s_{k+i}; a ring
buffer of N+1 slots makes the shift O(1).  The ODE step is exact for the piecewise-linear
u(0, .) between grid times: X_{k+1} = Phi X_k + Gam0 s_k + Gam1 s_{k+1} (matrix exponential of an
augmented matrix, :mod:`certify.simulate.discretize`).

The predictor integral int_0^D e^{A(D-y)} B q(u(y)) dy is the trapezoid rule on the nodes, kept
as a sliding sum S = sum_i dx e^{A(D-x_i)} B Q_i (O(n^2) per step: S <- e^{A dx}(S - dx e^{AD} B
Q_out) + dx B Q_in), recomputed from scratch every N steps (rounding errors grow like e^{At})
and whenever mu changes (all entries re-quantized).  The point y = D is u(D^-, t) = U(t^-):
the trapezoid end value there is the last stored input U(t - dt); this keeps the law explicit
and costs O(dt^2).

What is not this scheme's own (the zoom schedule and event, the law, the sliding window, the
recording) is shared with the other schemes: :mod:`certify.simulate.schedule`,
:mod:`certify.simulate.law_step`, :mod:`certify.simulate.window`,
:mod:`certify.simulate.recording`; the state types are :mod:`certify.simulate.state`'s.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from certify.laws.quantizer import estimate_q_mu_inv
from certify.simulate.context import Ctx, make_context
from certify.simulate.law_step import control, dot, dot_acc, saturation_bits, state_term
from certify.simulate.recording import Sample, finish, norm2, record
from certify.simulate.ring import Work, full_sum, new_work, requantize, w_nodes, w_sup
from certify.simulate.schedule import Zoom, event_hit, zoom_advance, zoom_close, zoom_start
from certify.simulate.state import (
    SATURATION,
    W_DIRECT,
    Init,
    Mats,
    Plan,
    PlantView,
    Rec,
    plant_view,
)
from certify.simulate.window import (
    Deques,
    Window,
    new_deques,
    push_w,
    window_evict,
    window_push,
    window_start,
)

__all__ = ["run_characteristics", "run_characteristics_serial"]


@njit(cache=True, inline="always")
def _ode_slide(wk: Work, pv: PlantView, old: int, head: int, qout: float,
               dxr: float) -> None:
    """Exact ODE step with u(0, .) linear between s_{k-1} and s_k; slide the predictor sum
    (drop node 0, advance by e^{A dx}), and its unquantized twin when kept (dxr = dx, else 0)."""
    X, S, Sp = wk.X, wk.S, wk.Sp
    u_a = wk.R[old]
    u_b = wk.R[head]
    Phi, E, G0 = pv.Phi, pv.E, pv.G[0]
    if X.shape[0] == 2:  # the common case written out: the compiler cannot unroll a runtime n
        x0 = X[0]
        x1 = X[1]
        X[0] = pv.Gam0[0] * u_a + pv.Gam1[0] * u_b + Phi[0, 0] * x0 + Phi[0, 1] * x1
        X[1] = pv.Gam0[1] * u_a + pv.Gam1[1] * u_b + Phi[1, 0] * x0 + Phi[1, 1] * x1
        s0 = S[0] - G0[0] * qout
        s1 = S[1] - G0[1] * qout
        Sp[0] = E[0, 0] * s0 + E[0, 1] * s1
        Sp[1] = E[1, 0] * s0 + E[1, 1] * s1
    else:
        n = X.shape[0]
        for a in range(n):
            s = pv.Gam0[a] * u_a + pv.Gam1[a] * u_b
            for c in range(n):
                s += Phi[a, c] * X[c]
            wk.Xn[a] = s
        for a in range(n):
            X[a] = wk.Xn[a]
        _slide(S, Sp, wk.tmp, E, G0, qout)
    if dxr != 0.0:
        _slide(wk.SR, wk.SRp, wk.tmp, E, G0, dxr * u_a)


@njit(cache=True, inline="always")
def _slide(S: np.ndarray, Sp: np.ndarray, tmp: np.ndarray, E: np.ndarray, G0: np.ndarray,
           qout: float) -> None:
    n = S.shape[0]
    for a in range(n):
        tmp[a] = S[a] - G0[a] * qout
    for a in range(n):
        s = 0.0
        for c in range(n):
            s += E[a, c] * tmp[c]
        Sp[a] = s


@njit(cache=True, inline="always")
def _control_store(cx: Ctx, wk: Work, pv: PlantView, z: Zoom, old: int,
                   head: int) -> tuple[float, float, float]:
    """U(t_k) from the trapezoid (Sp minus half the end weights; y = D uses U(t - dt)), stored
    at node N (the slot just freed); returns (U, U_nom for Theorem 2, w(D, t_k))."""
    N, dx = cx.N, cx.dx
    R, Q, S, Sp = wk.R, wk.Q, wk.S, wk.Sp
    slot = old
    prev = slot - 1 if slot > 0 else N  # node N-1: U(t_{k-1})
    KJ = dot_acc(cx.kB2 * Q[prev] - cx.kG02 * Q[head], pv.K, Sp)
    KeX = state_term(cx.law, pv.KeAD, wk.X, z, cx.qp)
    U = control(cx.law, z.closed, KeX, KJ, z.mu, cx.qp)
    R[slot] = U
    if cx.qbuf:
        qp = cx.qp
        Q[slot] = estimate_q_mu_inv(U, z.mu, z.imu, qp.M, qp.step, qp.pf, qp.layer)
    else:
        Q[slot] = U
    qin = dx * Q[slot]
    if S.shape[0] == 2:
        S[0] = Sp[0] + pv.B[0] * qin
        S[1] = Sp[1] + pv.B[1] * qin
    else:
        for a in range(S.shape[0]):
            S[a] = Sp[a] + pv.B[a] * qin
    wD = math.nan
    if cx.with_w:  # w(D) = U - K e^{AD} X - K (trapezoid of e^{A(D-y)} B u, u(D) = U)
        W = wk.SRp if cx.sep_w else Sp
        wD = (U - dot(pv.KeAD, wk.X) - dot(pv.K, W) + cx.kG02 * R[head] - cx.kB2 * U)
        if cx.sep_w:
            for a in range(S.shape[0]):
                wk.SR[a] = wk.SRp[a] + pv.B[a] * (dx * U)
    return U, KeX + KJ, wD


@njit(cache=True, inline="always")
def _resync(cx: Ctx, wk: Work, pv: PlantView, z: Zoom, requant: bool, head: int) -> None:
    """Recompute the sliding sums from the buffer (after a re-quantization at a new mu)."""
    if requant:
        qp = cx.qp
        requantize(wk.R, wk.Q, z.mu, qp.M, qp.step, qp.pf, qp.layer)
    full_sum(wk.Sp, pv.G, wk.Q, head, cx.N, cx.dx)
    if cx.sep_w:
        full_sum(wk.SRp, pv.G, wk.R, head, cx.N, cx.dx)


@njit(cache=True, inline="always")
def _start(cx: Ctx, wk: Work, dq: Deques, pv: PlantView, init: Init, z: Zoom) -> Window:
    """Initial state, buffers, sums and window of trajectory cx.b."""
    b, N1 = cx.b, cx.N + 1
    for a in range(wk.X.shape[0]):
        wk.X[a] = init.X0[b, a]
    for i in range(N1):
        wk.R[i] = init.U0[b, i]
    if cx.qbuf:
        requantize(wk.R, wk.Q, z.mu, cx.qp.M, cx.qp.step, cx.qp.pf, cx.qp.layer)
    else:
        for i in range(N1):
            wk.Q[i] = wk.R[i]
    full_sum(wk.S, pv.G, wk.Q, 0, N1, cx.dx)
    if cx.sep_w:
        full_sum(wk.SR, pv.G, wk.R, 0, N1, cx.dx)
    win = window_start(dq, wk.R)
    if cx.with_w:
        w_nodes(wk, 0, pv.E, pv.B, pv.K, cx.dx)
        for i in range(N1):
            win = push_w(dq, win, abs(wk.wbuf[i]), i)
    return win


@njit(cache=True, error_model="numpy")
def _trajectory(b: int, plan: Plan, mats: Mats, init: Init, rec: Rec) -> None:
    """One trajectory b of :func:`run_characteristics`."""
    p = init.plant_of[b]
    N1 = init.U0.shape[1]
    N = N1 - 1
    cx = make_context(b, plan, mats, p, N)
    pv = plant_view(mats, p)
    wk = new_work(init.X0.shape[1], N1)
    dq = new_deques(N1 + 1)
    z = zoom_start(cx.zp)
    win = _start(cx, wk, dq, pv, init, z)
    head = 0  # ring slot of node 0 (stream index k); node i sits at (head + i) mod N1
    since_sync = 0
    U_last = wk.R[N]
    nm = 0.0
    rec_left = 0
    sat = 0
    dxr = cx.dx if cx.sep_w else 0.0
    for k in range(plan.steps + 1):
        unom = math.nan
        if k > 0:
            old = head  # slot of stream k-1 (leaving)
            head = old + 1
            if head == N1:
                head = 0
            _ode_slide(wk, pv, old, head, cx.dx * wk.Q[old], dxr)
            win = window_evict(dq, win, k, cx.with_w)
            z, changed = zoom_advance(z, cx.zp, k * cx.dx, rec.sw_t, rec.sw_mu, b)
            since_sync += 1
            if (changed and cx.qbuf) or since_sync >= N:
                _resync(cx, wk, pv, z, changed and cx.qbuf, head)
                since_sync = 0
            U_last, unom, wD = _control_store(cx, wk, pv, z, old, head)
            win = window_push(dq, win, U_last, k + N)
            if cx.with_w:
                win = push_w(dq, win, abs(wD), k + N)
        z, nm, sat, norm, smp = _grid_time(cx, wk.X, dq, win, z, k, nm, sat, unom, U_last)
        if rec_left == 0 or k == 0:
            r = k // plan.rec_every
            record(rec, cx.flags, b, r, wk.X, smp)
            if cx.flags & W_DIRECT:
                rec.w_sup[b, r] = w_sup(wk, head, pv.E, pv.B, pv.K, cx.dx)
            rec_left = plan.rec_every
            sat = 0
        rec_left -= 1
    finish(rec, b, wk.X, wk.R, head, nm, z.t0, z.nsw)


@njit(cache=True, inline="always")
def _grid_time(cx: Ctx, X: np.ndarray, dq: Deques, win: Window, z: Zoom, k: int, nm: float,
               sat: int, unom: float, U: float) -> tuple[Zoom, float, int, float, Sample]:
    """Norms, saturation and the event at t_k from the complete window."""
    umax = dq.vmax[win.hmax]
    umin = dq.vmin[win.hmin]
    sup_u = max(abs(umax), abs(umin))
    nx = norm2(X)
    if cx.flags & SATURATION:
        sat |= saturation_bits(cx.law, X, sup_u, unom, z, cx.qp)
    if cx.zp.switched and not z.closed and event_hit(cx.law, X, umax, umin, nx, z, cx.zp,
                                                     cx.qp):
        z = zoom_close(z, k * cx.dx)
    norm = nx + sup_u
    if norm > nm or k == 0:
        nm = norm
    w_inf = dq.vw[win.hw] if cx.with_w else math.nan
    return z, nm, sat, norm, Sample(U, z.mu, norm, nx, sup_u, w_inf, sat)


@njit(cache=True, parallel=True, error_model="numpy")
def run_characteristics(plan: Plan, mats: Mats, init: Init, rec: Rec) -> None:
    """Run ``plan.steps`` steps of every trajectory b (outputs filled in place)."""
    for b in prange(init.X0.shape[0]):
        _trajectory(b, plan, mats, init, rec)


@njit(cache=True, error_model="numpy")
def run_characteristics_serial(plan: Plan, mats: Mats, init: Init, rec: Rec) -> None:
    """:func:`run_characteristics` on one thread (no thread-pool start-up)."""
    for b in range(init.X0.shape[0]):
        _trajectory(b, plan, mats, init, rec)
