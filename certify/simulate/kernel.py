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

||u||_inf over the window is a sliding max / min (monotone deques, O(1) amortised); since q is
nondecreasing, ||q(u/mu)||_inf = max(|q(max u/mu)|, |q(min u/mu)|), so event first_time_t0 costs
O(n) per step as well.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from certify.laws import fixed, switched_input, switched_state, unquantized
from certify.laws.quantizer import estimate_q, estimate_q_mu_inv
from certify.laws.zoom import (
    GRID_EPS,
    estimate_zoom_in_index,
    estimate_zoom_out_index,
    zoom_in_mu,
    zoom_out_mu,
)
from certify.simulate.ring import (
    finish,
    full_sum,
    push_max,
    push_min,
    record,
    requantize,
    w_sup,
)

__all__ = ["run_characteristics", "run_characteristics_serial"]

_UNQ = unquantized.CODE
_FIX = fixed.CODE
_SWS = switched_state.CODE
_SWI = switched_input.CODE


@njit(cache=True, error_model="numpy")
def _trajectory(b: int, law: int, steps: int, rec_every: int, dx: float,
                        Phi: np.ndarray, Gam0: np.ndarray, Gam1: np.ndarray, E: np.ndarray,
                        G: np.ndarray, Bm: np.ndarray, Km: np.ndarray, KeAD: np.ndarray,
                        qpar: np.ndarray, zpar: np.ndarray, plant_of: np.ndarray,
                        X0: np.ndarray, U0: np.ndarray,
                        rec_X: np.ndarray, rec_U: np.ndarray, rec_mu: np.ndarray,
                        rec_norm: np.ndarray, rec_w: np.ndarray, t0_out: np.ndarray,
                        norm_max: np.ndarray, sw_t: np.ndarray, sw_mu: np.ndarray,
                        sw_n: np.ndarray, X_end: np.ndarray, u_end: np.ndarray,
                        want_w: bool) -> None:
    """One trajectory b of :func:`run_characteristics`."""
    n = X0.shape[1]
    N1 = U0.shape[1]  # N + 1 nodes
    N = N1 - 1
    cap = N1 + 1
    maxsw = sw_t.shape[1]
    p = plant_of[b]
    M = qpar[p, 0]
    step_q = qpar[p, 1]
    pf = qpar[p, 2] > 0.5
    layer = qpar[p, 3]
    mu0 = zpar[p, 0]
    Mbar1 = zpar[p, 1]
    normA = zpar[p, 2]
    tau = zpar[p, 3]
    Omega = zpar[p, 4]
    T = zpar[p, 5]
    rhs = zpar[p, 6]
    kB_half = 0.0  # K B dx/2 and K e^{AD} B dx/2: the trapezoid's end corrections
    kG0_half = 0.0
    for a in range(X0.shape[1]):
        kB_half += 0.5 * dx * Km[p, a] * Bm[p, a]
        kG0_half += 0.5 * dx * Km[p, a] * G[p, 0, a]
    quant_buf = law == _FIX or law == _SWS  # noqa: SIM109 - plain int tests for numba
    switched = law == _SWS or law == _SWI  # noqa: SIM109 - plain int tests for numba
    R = np.empty(N1)
    Q = np.empty(N1)
    dmax = np.empty(cap, dtype=np.int64)
    dmin = np.empty(cap, dtype=np.int64)
    dmaxv = np.empty(cap)
    dminv = np.empty(cap)
    rec_left = 0
    X = np.empty(n)
    Xn = np.empty(n)
    S = np.empty(n)
    Sp = np.empty(n)
    qX = np.empty(n)
    Icum = np.empty(n)
    Y = np.empty(n)
    tmp = np.empty(n)
    for a in range(n):
        X[a] = X0[b, a]
    for i in range(N1):
        R[i] = U0[b, i]
    # zoom state
    closed = not switched
    if switched:
        jz = estimate_zoom_out_index(0.0, tau)
        mu = zoom_out_mu(jz, Mbar1, normA, tau, mu0)
    else:
        jz = 0
        mu = mu0
    iz = 1
    mu_t0 = mu
    t0 = -1.0
    nsw = 0
    if quant_buf:
        requantize(R, Q, mu, M, step_q, pf, layer)
    else:
        for i in range(N1):
            Q[i] = R[i]
    head = 0  # ring slot of node 0 (stream index k); node i sits at (head + i) mod N1
    full_sum(S, G[p], Q, head, N1, dx)
    # monotone deques over the stream: values and stream indices, ring of cap slots
    hmax = 0
    nmax = 0
    hmin = 0
    nmin = 0
    for j in range(N1):
        v = R[j]
        nmax = push_max(dmaxv, dmax, hmax, nmax, v, j)
        nmin = push_min(dminv, dmin, hmin, nmin, v, j)
    U_last = R[N]
    nm = 0.0
    since_sync = 0
    imu = 1.0 / mu
    for k in range(steps + 1):
        if k > 0:
            old = head  # slot of stream k-1 (leaving)
            head = old + 1
            if head == N1:
                head = 0
            # 1. exact ODE step with u(0, .) linear between s_{k-1} and s_k
            u_a = R[old]
            u_b = R[head]
            qout = dx * Q[old]
            if n == 2:  # the common case written out: the compiler cannot unroll a runtime n
                x0 = X[0]
                x1 = X[1]
                X[0] = Gam0[p, 0] * u_a + Gam1[p, 0] * u_b + Phi[p, 0, 0] * x0 + Phi[p, 0, 1] * x1
                X[1] = Gam0[p, 1] * u_a + Gam1[p, 1] * u_b + Phi[p, 1, 0] * x0 + Phi[p, 1, 1] * x1
                s0 = S[0] - G[p, 0, 0] * qout
                s1 = S[1] - G[p, 0, 1] * qout
                Sp[0] = E[p, 0, 0] * s0 + E[p, 0, 1] * s1
                Sp[1] = E[p, 1, 0] * s0 + E[p, 1, 1] * s1
            else:
                for a in range(n):
                    s = Gam0[p, a] * u_a + Gam1[p, a] * u_b
                    for c in range(n):
                        s += Phi[p, a, c] * X[c]
                    Xn[a] = s
                for a in range(n):
                    X[a] = Xn[a]
                # 2. slide the predictor sum: drop node 0 (stream k-1), advance by e^{A dx}
                for a in range(n):
                    tmp[a] = S[a] - G[p, 0, a] * qout
                for a in range(n):
                    s = 0.0
                    for c in range(n):
                        s += E[p, a, c] * tmp[c]
                    Sp[a] = s
            if nmax > 0 and dmax[hmax] < k:
                hmax += 1
                nmax -= 1
                if hmax == cap:
                    hmax = 0
            if nmin > 0 and dmin[hmin] < k:
                hmin += 1
                nmin -= 1
                if hmin == cap:
                    hmin = 0
            t = k * dx
            # 3. zoom schedule (eq. switching_parameter)
            changed = False
            if switched and not closed:
                j_new = jz
                if t >= (jz - GRID_EPS) * tau:  # cheap pre-test of floor(t/tau) + 1 > jz
                    j_new = estimate_zoom_out_index(t, tau)
                if j_new != jz:
                    jz = j_new
                    mu = zoom_out_mu(jz, Mbar1, normA, tau, mu0)
                    changed = True
                    if nsw < maxsw:
                        sw_t[b, nsw] = (jz - 1) * tau
                        sw_mu[b, nsw] = mu
                    nsw += 1
            elif switched and closed:
                i_new = iz
                if t > t0 + (iz + GRID_EPS) * T:  # pre-test of ceil((t - t0)/T) > iz
                    i_new = estimate_zoom_in_index(t, t0, T)
                if i_new != iz:
                    iz = i_new
                    mu = zoom_in_mu(iz, mu_t0, Omega)
                    changed = True
                    if nsw < maxsw:
                        sw_t[b, nsw] = t0 + (iz - 1) * T
                        sw_mu[b, nsw] = mu
                    nsw += 1
            since_sync += 1
            if changed:
                imu = 1.0 / mu
            if changed and quant_buf:
                requantize(R, Q, mu, M, step_q, pf, layer)
                full_sum(Sp, G[p], Q, head, N, dx)
                since_sync = 0
            elif since_sync >= N:
                full_sum(Sp, G[p], Q, head, N, dx)  # re-synchronise the sliding sum
                since_sync = 0
            # 4. the control (trapezoid: Sp minus half the end weights; y = D uses U(t-dt))
            slot = old  # node N at t_k reuses the slot just freed
            prev = slot - 1 if slot > 0 else N  # node N-1: U(t_{k-1})
            q_end = Q[prev]
            Q0 = Q[head]
            KJ = kB_half * q_end - kG0_half * Q0
            KeX = 0.0
            if n == 2:
                KJ = KJ + Km[p, 0] * Sp[0] + Km[p, 1] * Sp[1]  # same order as the loop
            else:
                for a in range(n):
                    KJ += Km[p, a] * Sp[a]
            if law == _SWS or law == _FIX:  # noqa: SIM109 - plain int tests for numba
                for a in range(n):
                    KeX += KeAD[p, a] * estimate_q_mu_inv(X[a], mu, imu, M, step_q, pf,
                                                          layer)
            elif n == 2:
                KeX = KeAD[p, 0] * X[0] + KeAD[p, 1] * X[1]
            else:
                for a in range(n):
                    KeX += KeAD[p, a] * X[a]
            if law == _UNQ:
                U = unquantized.estimate_control(KeX, KJ)
            elif law == _FIX:
                U = fixed.estimate_control(KeX, KJ)
            elif law == _SWS:
                U = switched_state.estimate_control(closed, KeX, KJ)
            else:
                U = switched_input.estimate_control(closed, KeX + KJ, mu, M, step_q, pf,
                                                    layer)
            U_last = U
            # 5. store U(t_k) at node N (stream index k + N)
            R[slot] = U
            if quant_buf:
                Q[slot] = estimate_q_mu_inv(U, mu, imu, M, step_q, pf, layer)
            else:
                Q[slot] = U
            qin = dx * Q[slot]
            if n == 2:
                S[0] = Sp[0] + Bm[p, 0] * qin
                S[1] = Sp[1] + Bm[p, 1] * qin
            else:
                for a in range(n):
                    S[a] = Sp[a] + Bm[p, a] * qin
            jn = k + N
            nmax = push_max(dmaxv, dmax, hmax, nmax, U, jn)
            nmin = push_min(dminv, dmin, hmin, nmin, U, jn)
        t = k * dx
        umax = dmaxv[hmax]
        umin = dminv[hmin]
        sup_u = max(abs(umax), abs(umin))
        if n == 2:
            nx = math.sqrt(X[0] * X[0] + X[1] * X[1])
        else:
            nx = 0.0
            for a in range(n):
                nx += X[a] * X[a]
            nx = math.sqrt(nx)
        # 6. event first_time_t0 / bound_in_time_t0input, from the complete window at t_k
        if switched and not closed:
            if law == _SWS:
                nq = 0.0
                for a in range(n):
                    qX[a] = estimate_q(X[a] / mu, M, step_q, pf, layer)
                    nq += qX[a] * qX[a]
                sup_q = max(abs(estimate_q(umax / mu, M, step_q, pf, layer)),
                            abs(estimate_q(umin / mu, M, step_q, pf, layer)))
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
        if rec_left == 0 or k == 0:
            r = k // rec_every
            record(b, r, X, U_last, mu, norm, rec_X, rec_U, rec_mu, rec_norm)
            if want_w:
                rec_w[b, r] = w_sup(R, head, X, E[p], Bm[p], Km[p], dx, Icum, Y, tmp)
            rec_left = rec_every
        rec_left -= 1
    t0_out[b] = t0
    norm_max[b] = nm
    sw_n[b] = nsw
    finish(b, X, R, head, X_end, u_end)


@njit(cache=True, parallel=True, error_model="numpy")
def run_characteristics(law: int, steps: int, rec_every: int, dx: float,
                        Phi: np.ndarray, Gam0: np.ndarray, Gam1: np.ndarray, E: np.ndarray,
                        G: np.ndarray, Bm: np.ndarray, Km: np.ndarray, KeAD: np.ndarray,
                        qpar: np.ndarray, zpar: np.ndarray, plant_of: np.ndarray,
                        X0: np.ndarray, U0: np.ndarray,
                        rec_X: np.ndarray, rec_U: np.ndarray, rec_mu: np.ndarray,
                        rec_norm: np.ndarray, rec_w: np.ndarray, t0_out: np.ndarray,
                        norm_max: np.ndarray, sw_t: np.ndarray, sw_mu: np.ndarray,
                        sw_n: np.ndarray, X_end: np.ndarray, u_end: np.ndarray,
                        want_w: bool) -> None:
    """Run ``steps`` steps of every trajectory b (initial X0[b], node values U0[b]).

    Per plant p: Phi, Gam0, Gam1 (exact ODE step), E = e^{A dx}, G[p, i] = e^{A(D - x_i)} B,
    Bm = B, Km = K, KeAD = K e^{AD}; qpar[p] = (M, step, paper_floor, layer); zpar[p] =
    (mu_fixed_or_mu0, Mbar1, norm_A, tau, Omega, T, event_rhs).  Outputs are filled in place.
    """
    for b in prange(X0.shape[0]):
        _trajectory(b, law, steps, rec_every, dx, Phi, Gam0, Gam1, E, G, Bm, Km, KeAD, qpar,
                    zpar, plant_of, X0, U0, rec_X, rec_U, rec_mu, rec_norm, rec_w, t0_out,
                    norm_max, sw_t, sw_mu, sw_n, X_end, u_end, want_w)


@njit(cache=True, error_model="numpy")
def run_characteristics_serial(law: int, steps: int, rec_every: int, dx: float,
                        Phi: np.ndarray, Gam0: np.ndarray, Gam1: np.ndarray, E: np.ndarray,
                        G: np.ndarray, Bm: np.ndarray, Km: np.ndarray, KeAD: np.ndarray,
                        qpar: np.ndarray, zpar: np.ndarray, plant_of: np.ndarray,
                        X0: np.ndarray, U0: np.ndarray,
                        rec_X: np.ndarray, rec_U: np.ndarray, rec_mu: np.ndarray,
                        rec_norm: np.ndarray, rec_w: np.ndarray, t0_out: np.ndarray,
                        norm_max: np.ndarray, sw_t: np.ndarray, sw_mu: np.ndarray,
                        sw_n: np.ndarray, X_end: np.ndarray, u_end: np.ndarray,
                        want_w: bool) -> None:
    """:func:`run_characteristics` on one thread (no thread-pool start-up)."""
    for b in range(X0.shape[0]):
        _trajectory(b, law, steps, rec_every, dx, Phi, Gam0, Gam1, E, G, Bm, Km, KeAD, qpar,
                    zpar, plant_of, X0, U0, rec_X, rec_U, rec_mu, rec_norm, rec_w, t0_out,
                    norm_max, sw_t, sw_mu, sw_n, X_end, u_end, want_w)
