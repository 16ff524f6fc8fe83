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
from certify.simulate.borrow import borrowed
from certify.simulate.context import Ctx, make_context
from certify.simulate.law_step import control, dot_acc, saturation_bits, state_term
from certify.simulate.packed import Call, close_batch, unpack, unpack_one, views_of
from certify.simulate.recording import Sample, finish, norm2, rec_step, record
from certify.simulate.ring import (
    Work,
    borrow_work,
    full_sum,
    requantize,
    w_nodes,
    w_sup,
    work_in,
)
from certify.simulate.schedule import Zoom, event_hit, zoom_advance, zoom_close, zoom_start
from certify.simulate.sliding import add_in, slide, w_entering
from certify.simulate.state import (
    SATURATION,
    W_DIRECT,
    Init,
    Mats,
    Plan,
    PlantView,
    Rec,
    borrow_rec,
    plant_index,
    plant_view,
)
from certify.simulate.window import (
    Suffixes,
    Window,
    borrow_suffixes,
    push_w,
    suffixes_in,
    u_max,
    u_min,
    w_max,
    w_start,
    window_push,
    window_start,
)
from certify.simulate.workers import chunk_size, claim, new_counter

__all__ = ["run_characteristics", "run_characteristics_serial", "run_characteristics_one"]


# The time loop's helpers take arrays, never a tuple of arrays (numba would reference-count
# each member at each call, which costs more than the step); LLVM inlines them.


@njit(cache=True, inline="always")
def _ode(X: np.ndarray, Xn: np.ndarray, Phi: np.ndarray, Gam0: np.ndarray, Gam1: np.ndarray,
         u_a: float, u_b: float) -> None:
    """Exact ODE step with u(0, .) linear between s_{k-1} = u_a and s_k = u_b."""
    if X.shape[0] == 2:  # the common case written out: the compiler cannot unroll a runtime n
        x0 = X[0]
        x1 = X[1]
        X[0] = Gam0[0] * u_a + Gam1[0] * u_b + Phi[0, 0] * x0 + Phi[0, 1] * x1
        X[1] = Gam0[1] * u_a + Gam1[1] * u_b + Phi[1, 0] * x0 + Phi[1, 1] * x1
        return
    n = X.shape[0]
    for a in range(n):
        s = Gam0[a] * u_a + Gam1[a] * u_b
        for c in range(n):
            s += Phi[a, c] * X[c]
        Xn[a] = s
    for a in range(n):
        X[a] = Xn[a]


@njit(cache=True, inline="always")
def _control(cx: Ctx, z: Zoom, X: np.ndarray, Sp: np.ndarray, K: np.ndarray,
             KeAD: np.ndarray, q_prev: float, q_head: float) -> tuple[float, float]:
    """U(t_k) from the trapezoid (Sp minus half the end weights; y = D uses U(t - dt),
    quantized: q_prev); returns (U, U_nom for Theorem 2)."""
    KJ = dot_acc(cx.kB2 * q_prev - cx.kG02 * q_head, K, Sp)
    KeX = state_term(cx.law, KeAD, X, z, cx.qp)
    return control(cx.law, z.closed, KeX, KJ, z.mu, cx.qp), KeX + KJ


@njit(cache=True, inline="always")
def _quantized_in(cx: Ctx, z: Zoom, U: float) -> float:
    """Q of the new node: q_mu(U) when the buffer is kept quantized, U otherwise."""
    if not cx.qbuf:
        return U
    qp = cx.qp
    return estimate_q_mu_inv(U, z.mu, z.imu, qp.M, qp.step, qp.pf, qp.layer)


@njit(cache=True, inline="always")
def _resync(cx: Ctx, z: Zoom, requant: bool, wk: Work, G: np.ndarray, head: int) -> None:
    """Recompute the sliding sums from the buffer (after a re-quantization at a new mu)."""
    if requant:
        qp = cx.qp
        requantize(wk.R, wk.Q, z.mu, qp.M, qp.step, qp.pf, qp.layer)
    full_sum(wk.Sp, G, wk.Q, head, cx.N, cx.dx)
    if cx.sep_w:
        full_sum(wk.SRp, G, wk.R, head, cx.N, cx.dx)


@njit(cache=True, inline="always")
def _start(cx: Ctx, wk: Work, dq: Suffixes, pv: PlantView, init: Init, z: Zoom) -> Window:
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
        w_start(dq, wk.wbuf)
    return win


@njit(cache=True, inline="always")
def grid_time(cx: Ctx, X: np.ndarray, umax: float, umin: float, z: Zoom, t: float,
              unom: float) -> tuple[Zoom, float, float, int]:
    """|X|, ||u||_inf, the saturation bits and the event at grid time t from the complete
    window (u's max and min over it); (zoom state, |X|, ||u||_inf, bits)."""
    sup_u = max(abs(umax), abs(umin))
    nx = norm2(X)
    bits = 0
    if cx.flags & SATURATION:
        bits = saturation_bits(cx.law, X, sup_u, unom, z, cx.qp)
    if cx.zp.switched and not z.closed and event_hit(cx.law, X, umax, umin, nx, z, cx.zp,
                                                     cx.qp):
        z = zoom_close(z, t)
    return z, nx, sup_u, bits


@njit(cache=True, error_model="numpy", inline="always")
def _trajectory(b: int, plan: Plan, mats: Mats, init: Init, rec: Rec,
                scratch: np.ndarray) -> None:
    """One trajectory b of :func:`run_characteristics`."""
    p = plant_index(init, b)
    N1 = init.U0.shape[1]
    N = N1 - 1
    cx = make_context(b, plan, mats, p, N)
    pv = plant_view(mats, p)
    n = init.X0.shape[1]
    wk = work_in(scratch, n, N1)  # the worker's region of the outputs (certify.simulate.packed)
    dq = suffixes_in(scratch[3 * N1 + 9 * n:], N1)
    z = zoom_start(cx.zp)
    win = _start(cx, wk, dq, pv, init, z)
    # the loop works on borrowed views (no reference counting): wk and dq are views of the
    # output array, a kernel argument
    w, d = borrow_work(wk), borrow_suffixes(dq)
    R, Q, X, Xn, tmp, S, Sp, SR, SRp = w.R, w.Q, w.X, w.Xn, w.tmp, w.S, w.Sp, w.SR, w.SRp
    smax, smin, sw, wr = d
    Phi, Gam0, Gam1, E, G, B, K, KeAD = pv.Phi, pv.Gam0, pv.Gam1, pv.E, pv.G, pv.B, pv.K, pv.KeAD
    rb = borrow_rec(rec)
    G0, sw_t, sw_mu = borrowed(G[0]), rb.sw_t, rb.sw_mu
    dx, with_w = cx.dx, cx.with_w
    head = 0  # ring slot of node 0 (stream index k); node i sits at (head + i) mod N1
    since_sync = 0
    U = R[N]
    nm = 0.0
    r = 0  # the next recorded sample, at step rec_step(r, ...)
    next_rec = 0
    sat = 0
    for k in range(plan.steps + 1):
        unom = math.nan
        if k > 0:
            old = head  # slot of stream k-1 (leaving); node N at t_k reuses it
            head = old + 1 if old + 1 < N1 else 0
            _ode(X, Xn, Phi, Gam0, Gam1, R[old], R[head])
            slide(S, Sp, tmp, E, G0, dx * Q[old])
            if cx.sep_w:
                slide(SR, SRp, tmp, E, G0, dx * R[old])
            z, changed = zoom_advance(z, cx.zp, k * dx, sw_t, sw_mu, b)
            since_sync += 1
            if (changed and cx.qbuf) or since_sync >= N:
                _resync(cx, z, changed and cx.qbuf, w, G, head)
                since_sync = 0
            U, unom = _control(cx, z, X, Sp, K, KeAD, Q[old - 1 if old > 0 else N], Q[head])
            R[old] = U
            Q[old] = _quantized_in(cx, z, U)
            add_in(S, Sp, B, dx * Q[old])
            win = window_push(R, smax, smin, win, U)
            if with_w:
                win = push_w(wr, sw, win, abs(w_entering(cx, X, SRp if cx.sep_w else Sp, K,
                                                         KeAD, R[head], U)))
                if cx.sep_w:
                    add_in(SR, SRp, B, dx * U)
        z, nx, sup_u, bits = grid_time(cx, X, u_max(smax, win), u_min(smin, win), z, k * dx,
                                       unom)
        sat |= bits
        norm = nx + sup_u
        if norm > nm or k == 0:
            nm = norm
        if k == next_rec:
            record(rb, cx.flags, b, r, X, Sample(U, z.mu, norm, nx, sup_u,
                                                  w_max(sw, win) if with_w else math.nan, sat))
            if cx.flags & W_DIRECT:
                rb.w_sup[b, r] = w_sup(w, head, E, B, K, dx)
            r += 1
            next_rec = rec_step(r, plan.steps, plan.n_rec)
            sat = 0
    finish(rb, b, X, R, head, nm, z.t0, z.nsw)


@njit(cache=True, error_model="numpy")
def _worker(call: Call, w: int, counter: np.ndarray) -> None:
    """Worker w of a parallel batch (:mod:`certify.simulate.workers`), with _trajectory inlined."""
    plan, mats, init, rec, scratch = views_of(call)
    lo, hi = call[6][0], call[6][1]
    chunk = chunk_size(hi - lo, init.workers)
    first = lo + chunk * claim(counter)
    while first < hi:
        for b in range(first, min(first + chunk, hi)):
            _trajectory(b, plan, mats, init, rec, scratch[w])
        first = lo + chunk * claim(counter)


@njit(cache=True, parallel=True, error_model="numpy")
def _batch(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray, plant_of: np.ndarray,
           workers: int, out: np.ndarray, rows: tuple[int, int, int, int]) -> None:
    """Trajectories rows[0]..rows[1]-1 on numba's threads, shared out dynamically
    (:mod:`certify.simulate.workers`; a parfor takes the call's arguments one by one, not as
    one tuple)."""
    counter = new_counter()
    for w in prange(workers):
        _worker((cst, X0, U0, plant_of, workers, out, rows), w, counter)


@njit(cache=True, error_model="numpy")
def run_characteristics(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray, plant_of: np.ndarray,
        workers: int, out: np.ndarray,
        rows: tuple[int, int, int, int]) -> int:
    """Run ``plan.steps`` steps of trajectories rows[0]..rows[1]-1 (outputs filled in place).
    Arguments packed as :func:`certify.simulate.packed.unpack` reads them; returns the
    largest switch count."""
    plan, mats, init, rec, scratch = unpack(cst, X0, U0, plant_of, workers, out, rows)
    _batch(cst, X0, U0, plant_of, workers, out, rows)
    return close_batch(plan, rec, rows[0], rows[1])


@njit(cache=True, error_model="numpy")
def run_characteristics_serial(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray,
        plant_of: np.ndarray, workers: int, out: np.ndarray,
        rows: tuple[int, int, int, int]) -> int:
    """:func:`run_characteristics` on one thread (no thread-pool start-up)."""
    plan, mats, init, rec, scratch = unpack(cst, X0, U0, plant_of, workers, out, rows)
    for b in range(rows[0], rows[1]):
        _trajectory(b, plan, mats, init, rec, scratch[0])
    return close_batch(plan, rec, rows[0], rows[1])


@njit(cache=True, error_model="numpy")
def run_characteristics_one(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray,
        out: np.ndarray, maxsw: int) -> int:
    """:func:`run_characteristics_serial` of trajectory 0 on plant 0 (``run()`` of one trajectory,
    :func:`~certify.simulate.packed.unpack_one`)."""
    plan, mats, init, rec, scratch = unpack_one(cst, X0, U0, out, maxsw)
    _trajectory(0, plan, mats, init, rec, scratch[0])
    return close_batch(plan, rec, 0, 1)
