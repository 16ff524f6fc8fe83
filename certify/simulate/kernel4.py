"""Fourth-order method of characteristics for the unquantized law (eq. nominalU).

Same grid, ring buffer, sliding predictor sum and outputs as :mod:`certify.simulate.kernel`
(dx = dt = D/N, transport exact), with the two second-order parts replaced:

- ODE step: u(0, .) on [t_a, t_{a+1}] is the cubic through four consecutive stream values
  (centred, s_{a-1}..s_{a+2}, where possible), integrated exactly: X+ = Phi X + sum_m Gam4[o, m]
  s_{lo+m} with o = lo - a in {-2, -1, 0} (:func:`certify.simulate.discretize.cubic_steps`).
  The stencil never straddles the junction s_N | s_{N+1} between u0 and the first control
  value, where u has a kink (and a jump for incompatible data, u0(D) != U(0+)).
- Predictor integral: composite quadrature of order 4 on each smooth piece of the window: the
  end-corrected trapezoid of Numerical Recipes eq. 4.1.14 (end weights 3/8, 7/6, 23/24) on a
  piece of at least 5 cells, Simpson (4 and 2 cells), Simpson 3/8 (3 cells) and the trapezoid
  (1 cell, at only two steps); at N = 4 the whole window (k >= N) takes the cubic-exact rule
  (2/5, 16/15, 16/15, 16/15, 2/5) instead of Simpson, whose alternating weights (1/3, 4/3, 2/3,
  4/3, 1/3) give the discrete closed loop at N = 4 a parasitic root (|z|^N = 0.63 against the
  exact e^{-1} for A = [[-1, 1], [0, -0.5]]; 2.49, unstable, for the paper's plant), where the
  rule with equal interior weights has none (docs/simulation.md).  While 0 < k < N the
  junction sits at node N - k and splits the window in two pieces.  The end point y = D is
  U(t) itself: the law is linear, so the implicit
  equation U = c + h w_N K B U is solved exactly instead of reusing U(t - dt).

Cost O(n^2) per step (the sliding sum with at most 11 corrected nodes).  Quantized laws are not
offered: their integrand q(u/mu) is piecewise constant, where a higher order gains nothing.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from certify.simulate.borrow import borrowed
from certify.simulate.context import Ctx, make_context
from certify.simulate.packed import Call, close_batch, unpack, unpack_one, views_of
from certify.simulate.recording import Sample, finish, norm2, rec_step, record
from certify.simulate.ring import Work, borrow_work, full_sum, ring_sum2, w_nodes, w_sup, work_in
from certify.simulate.schedule import zoom_start
from certify.simulate.sliding import add_in, add_in2, slide, slide2, w_entering
from certify.simulate.state import (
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

__all__ = ["run_characteristics4", "run_characteristics4_serial", "run_characteristics4_one",
           "piece_weight", "SHORT_W", "WINDOW4_W"]

# weights (in units of h) of the nodes of a piece of L = 1..4 cells (row L, entries 0..L)
SHORT_W = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [0.5, 0.5, 0.0, 0.0, 0.0],
    [1.0 / 3.0, 4.0 / 3.0, 1.0 / 3.0, 0.0, 0.0],
    [3.0 / 8.0, 9.0 / 8.0, 9.0 / 8.0, 3.0 / 8.0, 0.0],
    [1.0 / 3.0, 4.0 / 3.0, 2.0 / 3.0, 4.0 / 3.0, 1.0 / 3.0],
])
# the same with row 4 the symmetric cubic-exact rule whose interior weights are equal (a = 2/5 of
# the family (a, 8/3 - 4a, 6a - 4/3, 8/3 - 4a, a); Simpson is a = 1/3): the whole window at
# N = 4, where Simpson makes the discrete loop's parasitic root (see the module docstring)
WINDOW4_W = SHORT_W.copy()
WINDOW4_W[4] = [2.0 / 5.0, 16.0 / 15.0, 16.0 / 15.0, 16.0 / 15.0, 2.0 / 5.0]
_END0 = 3.0 / 8.0
_END1 = 7.0 / 6.0
_END2 = 23.0 / 24.0


@njit(cache=True, inline="always")
def piece_weight(L: int, m: int, short: np.ndarray) -> float:
    """Weight of node m (0..L) of a piece of L >= 1 cells."""
    if L <= 4:
        return float(short[L, m])
    e = m if m < L - m else L - m
    if e == 0:
        return _END0
    if e == 1:
        return _END1
    if e == 2:
        return _END2
    return 1.0


@njit(cache=True, inline="always")
def _piece(a: int, L: int, N: int, head: int, N1: int, R: np.ndarray, kG: np.ndarray,
           short: np.ndarray) -> tuple[float, float]:
    """(sum over the piece's non-unit nodes i < N of (w - 1) K G_i u_i, weight of node N)."""
    corr = 0.0
    wN = 0.0
    cnt = L + 1 if L <= 4 else 6  # L >= 5: nodes 0, 1, 2 and L - 2, L - 1, L
    for r in range(cnt):
        m = r if (L <= 4 or r < 3) else L - 5 + r
        i = a + m
        w = piece_weight(L, m, short)
        if i == N:
            wN = w
        else:
            s = head + i
            if s >= N1:
                s -= N1
            corr += (w - 1.0) * kG[i] * R[s]
    return corr, wN



class Steady(NamedTuple):
    """The steady state (k > N + 1): centred stencil (o = -1), one piece [0, N] with the
    corrected nodes 0, 1, 2, N - 2, N - 1 (weights (w - 1) dx K G_i) and w_N = 3/8 for N >= 5;
    for N = 3, 4 the piece's short-rule weights (:data:`WINDOW4_W` row N) on nodes 0..N - 1,
    the coefficients of the nodes N - 2, N - 1 already among 0, 1, 2 being 0."""

    g1: np.ndarray
    ck0: float
    ck1: float
    ck2: float
    ck3: float
    ck4: float
    inv_den: float
    start: int  # first steady step


@njit(cache=True, inline="always")
def _steady(pv: PlantView, N: int, dx: float, short: np.ndarray) -> Steady:
    kG = pv.kG
    if N >= 5:
        return Steady(pv.Gam4[1], (_END0 - 1.0) * dx * kG[0], (_END1 - 1.0) * dx * kG[1],
                      (_END2 - 1.0) * dx * kG[2], (_END2 - 1.0) * dx * kG[N - 2],
                      (_END1 - 1.0) * dx * kG[N - 1], 1.0 / (1.0 - dx * _END0 * kG[N]), N + 2)
    w = short[N]  # N = 3, 4 (the scheme needs N >= 3): WINDOW4_W's row at N = 4
    last = (w[3] - 1.0) * dx * kG[3] if N == 4 else 0.0  # node N - 1 = 3 of N = 4
    return Steady(pv.Gam4[1], (w[0] - 1.0) * dx * kG[0], (w[1] - 1.0) * dx * kG[1],
                  (w[2] - 1.0) * dx * kG[2], 0.0, last, 1.0 / (1.0 - dx * w[N] * kG[N]),
                  N + 2)


@njit(cache=True, inline="always")
def _wrap(s: int, N1: int) -> int:
    return s - N1 if s >= N1 else s


# The time loop's helpers take arrays, never a tuple of arrays (see certify.simulate.kernel).


@njit(cache=True, inline="always")
def _ode2(x0: float, x1: float, u: tuple[float, float, float, float], Php: np.ndarray,
          g1: np.ndarray) -> tuple[float, float]:
    """:func:`_ode_steady` at n = 2 on scalars, u = (s_{a-1}, s_a, s_{a+1}, s_{a+2})."""
    return ((g1[0, 0] * u[0] + g1[1, 0] * u[1] + g1[2, 0] * u[2] + g1[3, 0] * u[3]
             + Php[0, 0] * x0 + Php[0, 1] * x1),
            (g1[0, 1] * u[0] + g1[1, 1] * u[1] + g1[2, 1] * u[2] + g1[3, 1] * u[3]
             + Php[1, 0] * x0 + Php[1, 1] * x1))


@njit(cache=True, inline="always")
def _ode_steady(X: np.ndarray, Xn: np.ndarray, R: np.ndarray, Php: np.ndarray,
                g1: np.ndarray, old: int, hist1: float) -> None:
    """X+ for the centred cubic through s_{a-1} .. s_{a+2} (into Xn)."""
    N1 = R.shape[0]
    s1 = _wrap(old + 1, N1)
    s2 = _wrap(s1 + 1, N1)
    u1 = R[old]
    u2 = R[s1]
    u3 = R[s2]
    if X.shape[0] == 2:  # the common case written out: a runtime n is not unrolled
        y0, y1 = _ode2(X[0], X[1], (hist1, u1, u2, u3), Php, g1)
        Xn[0] = y0
        Xn[1] = y1
    else:
        for c in range(X.shape[0]):
            acc = g1[0, c] * hist1 + g1[1, c] * u1 + g1[2, c] * u2 + g1[3, c] * u3
            for e in range(X.shape[0]):
                acc += Php[c, e] * X[e]
            Xn[c] = acc


@njit(cache=True, inline="always")
def _ode_start(X: np.ndarray, Xn: np.ndarray, R: np.ndarray, Phi: np.ndarray,
               Gam4: np.ndarray, old: int, a_: int, hist: tuple[float, float]) -> None:
    """X+ for the cubic whose stencil does not straddle the junction s_N | s_{N+1}
    (hist = (s_{a-1}, s_{a-2}))."""
    N1 = R.shape[0]
    N = N1 - 1
    if a_ + 1 <= N:
        lo = a_ - 1 if a_ - 1 < N - 3 else N - 3
        if lo < 0:
            lo = 0
    else:
        lo = a_ - 1 if a_ - 1 > N else N
    o = lo - a_
    for c in range(X.shape[0]):
        acc = 0.0
        for m in range(4):
            d = o + m
            if d == -2:
                vm = hist[1]
            elif d == -1:
                vm = hist[0]
            else:
                vm = R[_wrap(old + d, N1)]
            acc += Gam4[o + 2, m, c] * vm
        for e in range(X.shape[0]):
            acc += Phi[c, e] * X[e]
        Xn[c] = acc


@njit(cache=True, inline="always")
def _ring_terms(R: np.ndarray, st: Steady, head: int, u_last: float) -> float:
    """The steady rule's corrected nodes 0, 1, 2, N - 2, N - 1 of the ring, node N - 1 (the
    previous U) given as u_last."""
    N1 = R.shape[0]
    i3 = _wrap(head + N1 - 3, N1)
    i1 = _wrap(head + 1, N1)
    i2 = _wrap(i1 + 1, N1)
    return float(st.ck0 * R[head] + st.ck1 * R[i1] + st.ck2 * R[i2] + st.ck3 * R[i3]
                 + st.ck4 * u_last)


@njit(cache=True, inline="always")
def _control_steady(R: np.ndarray, Sp: np.ndarray, X: np.ndarray, K: np.ndarray,
                    KeAD: np.ndarray, st: Steady, head: int) -> float:
    N1 = R.shape[0]
    rhs = _ring_terms(R, st, head, R[_wrap(head + N1 - 2, N1)])
    if X.shape[0] == 2:
        rhs += K[0] * Sp[0] + KeAD[0] * X[0] + K[1] * Sp[1] + KeAD[1] * X[1]
    else:
        for c in range(X.shape[0]):
            rhs += K[c] * Sp[c] + KeAD[c] * X[c]
    return float(rhs * st.inv_den)


@njit(cache=True, inline="always")
def _corrections(R: np.ndarray, kG: np.ndarray, short: np.ndarray, head: int,
                 k: int) -> tuple[float, float]:
    """Order-4 weights on the pieces (the junction at node N - k splits the window while
    0 < k < N): (sum of (w - 1) K G_i u_i over the corrected nodes i < N, w_N)."""
    N1 = R.shape[0]
    N = N1 - 1
    jn = N - k
    if 0 < jn < N:
        c1, w1 = _piece(0, jn, N, head, N1, R, kG, short)
        c2, wN = _piece(jn, N - jn, N, head, N1, R, kG, short)
        return c1 + c2 + kG[jn] * R[_wrap(head + jn, N1)], wN  # the shared node once
    return _piece(0, N, N, head, N1, R, kG, short)


@njit(cache=True, inline="always")
def _lin_terms(rhs: float, Sp: np.ndarray, X: np.ndarray, K: np.ndarray,
               KeAD: np.ndarray) -> float:
    """rhs + sum_c (K_c Sp_c + (K e^{AD})_c X_c), in that order."""
    for c in range(X.shape[0]):
        rhs += K[c] * Sp[c] + KeAD[c] * X[c]
    return rhs


class Traj(NamedTuple):
    """A trajectory's invariants in its time loop: the plan, its constants, its plant's rows,
    the steady rule, its buffers (borrowed), the outputs (borrowed) and mu (as given)."""

    plan: Plan
    cx: Ctx
    pv: PlantView
    st: Steady
    w: Work
    d: Suffixes
    rb: Rec
    mu: float


class Carry(NamedTuple):
    """The time loop's state after a step: the ring head, (s_{a-1}, s_{a-2}), U (node N),
    the steps since the last full sum, the window."""

    head: int
    hist: tuple[float, float]
    U: float
    since_sync: int
    win: Window


class Progress(NamedTuple):
    """The largest norm so far, the next recorded sample and its step."""

    nm: float
    r: int
    next_rec: int


@njit(cache=True, inline="always")
def _observe(t: Traj, k: int, nx: float, c: Carry, o: Progress) -> Progress:
    """The norm at step k (nx = |X|) and, at a recorded step, sample o.r (X from t.w.X)."""
    d, win, cx, rb = t.d, c.win, t.cx, t.rb
    sup_u = max(abs(u_max(d.smax, win)), abs(u_min(d.smin, win)))
    norm = nx + sup_u
    nm = o.nm
    if norm > nm or k == 0:
        nm = norm
    if k != o.next_rec:
        return Progress(nm, o.r, o.next_rec)
    record(rb, cx.flags, cx.b, o.r, t.w.X, Sample(c.U, t.mu, norm, nx, sup_u,
                                                   w_max(d.sw, win) if cx.with_w else math.nan,
                                                   0))
    if cx.flags & W_DIRECT:
        rb.w_sup[cx.b, o.r] = w_sup(t.w, c.head, t.pv.E, t.pv.B, t.pv.K, cx.dx)
    return Progress(nm, o.r + 1, rec_step(o.r + 1, t.plan.steps, t.plan.n_rec))


@njit(cache=True, error_model="numpy", inline="always")
def _trajectory4(b: int, plan: Plan, mats: Mats, init: Init, rec: Rec,
                 scratch: np.ndarray) -> None:
    p = plant_index(init, b)
    N1 = init.U0.shape[1]
    N = N1 - 1
    cx = make_context(b, plan, mats, p, N)
    pv = plant_view(mats, p)
    n = init.X0.shape[1]
    wk = work_in(scratch, n, N1)  # the worker's region of the outputs (certify.simulate.packed)
    dq = suffixes_in(scratch[3 * N1 + 9 * n:], N1)
    win = _start4(cx, wk, dq, pv, init)
    st = _steady(pv, N, cx.dx, mats.short)
    # borrowed views in the loop (certify.simulate.borrow): wk and dq are views of the
    # output array, a kernel argument
    w, d = borrow_work(wk), borrow_suffixes(dq)
    t = Traj(plan, cx, pv, st, w, d, borrow_rec(rec), zoom_start(cx.zp).mu)
    R, X, Xn, S, Sp, tmp = w.R, w.X, w.Xn, w.S, w.Sp, w.tmp
    E, G, B, K, KeAD, kG = pv.E, pv.G, pv.B, pv.K, pv.KeAD, pv.kG
    G0, short, dx, with_w = borrowed(G[0]), borrowed(mats.short), cx.dx, cx.with_w
    hist = (0.0, 0.0)  # (s_{a-1}, s_{a-2})
    head = 0
    U = R[N]
    since_sync = 0
    o = Progress(0.0, 0, 0)  # the next recorded sample r is at step rec_step(r, ...)
    # at n = 2 the steady steps have their own loop (_steady2)
    last = plan.steps if n != 2 else min(plan.steps, st.start - 1)
    for k in range(last + 1):
        if k > 0:
            old = head  # slot of stream a_ = k - 1: the step covers stream [a_, a_ + 1]
            head = _wrap(old + 1, N1)
            steady = k >= st.start
            if steady:
                _ode_steady(X, Xn, R, pv.Phi, st.g1, old, hist[0])
            else:
                _ode_start(X, Xn, R, pv.Phi, pv.Gam4, old, k - 1, hist)
            for c in range(X.shape[0]):
                X[c] = Xn[c]
            slide(S, Sp, tmp, E, G0, dx * R[old])
            hist = (R[old], hist[0])
            since_sync += 1
            if since_sync >= N:
                full_sum(Sp, G, R, head, N, dx)
                since_sync = 0
            if steady:
                U = _control_steady(R, Sp, X, K, KeAD, st, head)
            else:
                corr, wN = _corrections(R, kG, short, head, k)
                U = _lin_terms(dx * corr, Sp, X, K, KeAD) / (1.0 - dx * wN * kG[N])
            R[old] = U  # node N at t_k reuses the slot just freed
            add_in(S, Sp, B, dx * U)
            win = window_push(R, d.smax, d.smin, win, U)
            if with_w:
                wD = w_entering(cx, X, Sp, K, KeAD, R[head], U)
                win = push_w(d.wr, d.sw, win, abs(wD))
        o = _observe(t, k, norm2(X), Carry(head, hist, U, since_sync, win), o)
    if last < plan.steps:
        head, o = _steady2(t, Carry(head, hist, U, since_sync, win), o)
    finish(t.rb, b, X, R, head, o.nm, -1.0, 0)  # unquantized: no saturation, no event


@njit(cache=True, error_model="numpy", inline="always")
def _steady2(t: Traj, c: Carry, o: Progress) -> tuple[int, Progress]:
    """Steps t.st.start .. t.plan.steps at n = 2 with X, S, Sp and the previous U in
    registers: the steady branch of :func:`_trajectory4`'s loop, the same operations in the
    same order (every output bit-identical), without the round trips through the scratch
    arrays, which the compiler must assume alias (a store-to-load forward per hop of the
    step's loop-carried chain).  X is written back for the records; S, Sp at the end."""
    pv, st, w, d, cx = t.pv, t.st, t.w, t.d, t.cx
    R, X = w.R, w.X
    N1 = R.shape[0]
    N = N1 - 1
    E, G, B, K, KeAD = pv.E, pv.G, pv.B, pv.K, pv.KeAD
    G0, dx = borrowed(G[0]), cx.dx
    x0, x1, s0, s1, p0, p1 = X[0], X[1], w.S[0], w.S[1], w.Sp[0], w.Sp[1]
    head, h1, U, since_sync, win = c.head, c.hist[0], c.U, c.since_sync, c.win
    for k in range(st.start, t.plan.steps + 1):
        old = head  # as in _trajectory4's loop
        head = _wrap(old + 1, N1)
        u_last = U  # node N - 1 at t_k
        h0 = R[old]
        x0, x1 = _ode2(x0, x1, (h1, h0, R[head], R[_wrap(head + 1, N1)]), pv.Phi, st.g1)
        p0, p1 = slide2(s0, s1, E, G0, dx * h0)
        h1 = h0
        since_sync += 1
        if since_sync >= N:  # full_sum, its last node N - 1 from u_last
            p0, p1 = ring_sum2(G, R, head, N - 1, dx)
            v = dx * u_last
            p0 += G[N - 1, 0] * v
            p1 += G[N - 1, 1] * v
            since_sync = 0
        rhs = _ring_terms(R, st, head, u_last)
        rhs += K[0] * p0 + KeAD[0] * x0 + K[1] * p1 + KeAD[1] * x1
        U = float(rhs * st.inv_den)
        R[old] = U
        s0, s1 = add_in2(p0, p1, B, dx * U)
        win = window_push(R, d.smax, d.smin, win, U)
        if cx.with_w:  # w_entering on the scalars
            wD = (U - (KeAD[0] * x0 + KeAD[1] * x1) - (K[0] * p0 + K[1] * p1)
                  + cx.kG02 * R[head] - cx.kB2 * U)
            win = push_w(d.wr, d.sw, win, abs(wD))
        X[0] = x0
        X[1] = x1
        o = _observe(t, k, math.sqrt(x0 * x0 + x1 * x1), Carry(head, (h1, 0.0), U, 0, win), o)
    w.S[0], w.S[1], w.Sp[0], w.Sp[1] = s0, s1, p0, p1
    return head, o


@njit(cache=True, inline="always")
def _start4(cx: Ctx, wk: Work, dq: Suffixes, pv: PlantView, init: Init) -> Window:
    for a in range(wk.X.shape[0]):
        wk.X[a] = init.X0[cx.b, a]
    for i in range(cx.N + 1):
        wk.R[i] = init.U0[cx.b, i]
    full_sum(wk.S, pv.G, wk.R, 0, cx.N + 1, cx.dx)
    win = window_start(dq, wk.R)
    if cx.with_w:
        w_nodes(wk, 0, pv.E, pv.B, pv.K, cx.dx)
        w_start(dq, wk.wbuf)
    return win


@njit(cache=True, error_model="numpy")
def _worker(call: Call, w: int, counter: np.ndarray) -> None:
    """Worker w of a parallel batch (:mod:`certify.simulate.workers`), with _trajectory4
    inlined."""
    plan, mats, init, rec, scratch = views_of(call)
    lo, hi = call[6][0], call[6][1]
    chunk = chunk_size(hi - lo, init.workers)
    first = lo + chunk * claim(counter)
    while first < hi:
        for b in range(first, min(first + chunk, hi)):
            _trajectory4(b, plan, mats, init, rec, scratch[w])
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
def run_characteristics4(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray, plant_of: np.ndarray,
        workers: int, out: np.ndarray,
        rows: tuple[int, int, int, int]) -> int:
    """Trajectories rows[0]..rows[1]-1; ``mats.Gam4[p, o + 2, m]`` are the cubic input weights
    (offset o of the stencil), ``mats.kG[p, i] = K G[p, i]``, ``mats.short`` is :data:`SHORT_W`
    (:data:`WINDOW4_W` at N = 4).
    Arguments packed as :func:`certify.simulate.packed.unpack` reads them; returns the
    largest switch count."""
    plan, mats, init, rec, scratch = unpack(cst, X0, U0, plant_of, workers, out, rows)
    _batch(cst, X0, U0, plant_of, workers, out, rows)
    return close_batch(plan, rec, rows[0], rows[1])


@njit(cache=True, error_model="numpy")
def run_characteristics4_serial(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray,
        plant_of: np.ndarray, workers: int, out: np.ndarray,
        rows: tuple[int, int, int, int]) -> int:
    """:func:`run_characteristics4` on one thread (no thread-pool start-up)."""
    plan, mats, init, rec, scratch = unpack(cst, X0, U0, plant_of, workers, out, rows)
    for b in range(rows[0], rows[1]):
        _trajectory4(b, plan, mats, init, rec, scratch[0])
    return close_batch(plan, rec, rows[0], rows[1])


@njit(cache=True, error_model="numpy")
def run_characteristics4_one(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray,
        out: np.ndarray, maxsw: int) -> int:
    """:func:`run_characteristics4_serial` of trajectory 0 on plant 0 (``run()`` of one trajectory,
    :func:`~certify.simulate.packed.unpack_one`)."""
    plan, mats, init, rec, scratch = unpack_one(cst, X0, U0, out, maxsw)
    _trajectory4(0, plan, mats, init, rec, scratch[0])
    return close_batch(plan, rec, 0, 1)
