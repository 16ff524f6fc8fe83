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
  (1 cell, at only two steps).  While 0 < k < N the junction sits at node N - k and splits the
  window in two pieces.  The end point y = D is U(t) itself: the law is linear, so the implicit
  equation U = c + h w_N K B U is solved exactly instead of reusing U(t - dt).

Cost O(n^2) per step (the sliding sum with at most 11 corrected nodes).  Quantized laws are not
offered: their integrand q(u/mu) is piecewise constant, where a higher order gains nothing.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from certify.simulate.ring import finish, full_sum, push_max, push_min, record, w_sup

__all__ = ["run_characteristics4", "run_characteristics4_serial", "piece_weight", "SHORT_W"]

# weights (in units of h) of the nodes of a piece of L = 1..4 cells (row L, entries 0..L)
SHORT_W = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [0.5, 0.5, 0.0, 0.0, 0.0],
    [1.0 / 3.0, 4.0 / 3.0, 1.0 / 3.0, 0.0, 0.0],
    [3.0 / 8.0, 9.0 / 8.0, 9.0 / 8.0, 3.0 / 8.0, 0.0],
    [1.0 / 3.0, 4.0 / 3.0, 2.0 / 3.0, 4.0 / 3.0, 1.0 / 3.0],
])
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


@njit(cache=True, error_model="numpy")
def _trajectory4(b: int, steps: int, rec_every: int, dx: float, Phi: np.ndarray,
                 Gam4: np.ndarray, E: np.ndarray, G: np.ndarray, kG: np.ndarray,
                 Bm: np.ndarray, Km: np.ndarray, KeAD: np.ndarray, mu_rec: float,
                 plant_of: np.ndarray, X0: np.ndarray, U0: np.ndarray, short: np.ndarray,
                 rec_X: np.ndarray, rec_U: np.ndarray, rec_mu: np.ndarray,
                 rec_norm: np.ndarray, rec_w: np.ndarray, norm_max: np.ndarray,
                 X_end: np.ndarray, u_end: np.ndarray, want_w: bool) -> None:
    n = X0.shape[1]
    N1 = U0.shape[1]
    N = N1 - 1
    cap = N1 + 1
    p = plant_of[b]
    kB = kG[p, N]
    R = np.empty(N1)
    dmax = np.empty(cap, dtype=np.int64)
    dmin = np.empty(cap, dtype=np.int64)
    dmaxv = np.empty(cap)
    dminv = np.empty(cap)
    X = np.empty(n)
    Xn = np.empty(n)
    S = np.empty(n)
    Sp = np.empty(n)
    tmp = np.empty(n)
    Icum = np.empty(n)
    Y = np.empty(n)
    v = np.empty(4)
    for a in range(n):
        X[a] = X0[b, a]
    for i in range(N1):
        R[i] = U0[b, i]
    head = 0
    full_sum(S, G[p], R, head, N1, dx)
    hmax = 0
    nmax = 0
    hmin = 0
    nmin = 0
    for j in range(N1):
        nmax = push_max(dmaxv, dmax, hmax, nmax, R[j], j)
        nmin = push_min(dminv, dmin, hmin, nmin, R[j], j)
    hist1 = 0.0  # s_{a-1}
    hist2 = 0.0  # s_{a-2}
    Php = Phi[p]
    Ep = E[p]
    Gp = G[p]
    kGp = kG[p]
    # steady state (k > N + 1, N >= 5): centred stencil (o = -1), one piece [0, N] with the
    # corrected nodes 0, 1, 2, N - 2, N - 1 (premultiplied by (w - 1) dx K G_i) and w_N = 3/8
    g1 = Gam4[p, 1]
    ck0 = (_END0 - 1.0) * dx * kGp[0]
    ck1 = (_END1 - 1.0) * dx * kGp[1]
    ck2 = (_END2 - 1.0) * dx * kGp[2]
    ck3 = (_END2 - 1.0) * dx * kGp[N - 2] if N >= 5 else 0.0
    ck4 = (_END1 - 1.0) * dx * kGp[N - 1] if N >= 5 else 0.0
    inv_den = 1.0 / (1.0 - dx * _END0 * kB)
    steady_from = N + 2 if N >= 5 else steps + 1
    U_last = R[N]
    nm = 0.0
    since_sync = 0
    rec_left = 0
    for k in range(steps + 1):
        if k > 0:
            a_ = k - 1  # the step covers stream [a_, a_ + 1]
            old = head  # slot of stream a_
            head = old + 1
            if head == N1:
                head = 0
            steady = k >= steady_from
            # 1. exact ODE step for the cubic through s_lo .. s_lo+3
            if steady:
                s1 = old + 1
                if s1 == N1:
                    s1 = 0
                s2 = s1 + 1
                if s2 == N1:
                    s2 = 0
                u1 = R[old]
                u2 = R[s1]
                u3 = R[s2]
                if n == 2:  # the common case written out: a runtime n is not unrolled
                    x0 = X[0]
                    x1 = X[1]
                    Xn[0] = (g1[0, 0] * hist1 + g1[1, 0] * u1 + g1[2, 0] * u2 + g1[3, 0] * u3
                             + Php[0, 0] * x0 + Php[0, 1] * x1)
                    Xn[1] = (g1[0, 1] * hist1 + g1[1, 1] * u1 + g1[2, 1] * u2 + g1[3, 1] * u3
                             + Php[1, 0] * x0 + Php[1, 1] * x1)
                else:
                    for c in range(n):
                        acc = (g1[0, c] * hist1 + g1[1, c] * u1 + g1[2, c] * u2
                               + g1[3, c] * u3)
                        for e in range(n):
                            acc += Php[c, e] * X[e]
                        Xn[c] = acc
            elif a_ + 1 <= N:
                lo = a_ - 1 if a_ - 1 < N - 3 else N - 3
                if lo < 0:
                    lo = 0
            else:
                lo = a_ - 1 if a_ - 1 > N else N
            if not steady:
                o = lo - a_
                for m in range(4):
                    d = o + m
                    if d == -2:
                        v[m] = hist2
                    elif d == -1:
                        v[m] = hist1
                    else:
                        s = old + d
                        if s >= N1:
                            s -= N1
                        v[m] = R[s]
                for c in range(n):
                    acc = 0.0
                    for m in range(4):
                        acc += Gam4[p, o + 2, m, c] * v[m]
                    for e in range(n):
                        acc += Php[c, e] * X[e]
                    Xn[c] = acc
            for c in range(n):
                X[c] = Xn[c]
            # 2. slide the unit-weight sum (nodes 0..N-1 at t_k)
            qout = dx * R[old]
            if n == 2:
                s0 = S[0] - Gp[0, 0] * qout
                s1 = S[1] - Gp[0, 1] * qout
                Sp[0] = Ep[0, 0] * s0 + Ep[0, 1] * s1
                Sp[1] = Ep[1, 0] * s0 + Ep[1, 1] * s1
            else:
                for c in range(n):
                    tmp[c] = S[c] - Gp[0, c] * qout
                for c in range(n):
                    acc = 0.0
                    for e in range(n):
                        acc += Ep[c, e] * tmp[e]
                    Sp[c] = acc
            hist2 = hist1
            hist1 = R[old]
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
            since_sync += 1
            if since_sync >= N:
                full_sum(Sp, Gp, R, head, N, dx)
                since_sync = 0
            # 3. the control: order-4 weights on the pieces, node N solved for
            jn = N - k  # node of the junction stream index N
            if steady:
                i3 = head + N - 2
                if i3 >= N1:
                    i3 -= N1
                i4 = i3 + 1
                if i4 == N1:
                    i4 = 0
                i1 = head + 1
                if i1 == N1:
                    i1 = 0
                i2 = i1 + 1
                if i2 == N1:
                    i2 = 0
                rhs = ck0 * R[head] + ck1 * R[i1] + ck2 * R[i2] + ck3 * R[i3] + ck4 * R[i4]
                if n == 2:
                    rhs += (Km[p, 0] * Sp[0] + KeAD[p, 0] * X[0] + Km[p, 1] * Sp[1]
                            + KeAD[p, 1] * X[1])
                else:
                    for c in range(n):
                        rhs += Km[p, c] * Sp[c] + KeAD[p, c] * X[c]
                U = rhs * inv_den
            else:
                if 0 < jn < N:
                    c1, w1 = _piece(0, jn, N, head, N1, R, kGp, short)
                    c2, wN = _piece(jn, N - jn, N, head, N1, R, kGp, short)
                    s = head + jn
                    if s >= N1:
                        s -= N1
                    corr = c1 + c2 + kGp[jn] * R[s]  # the shared node counted once
                else:
                    corr, wN = _piece(0, N, N, head, N1, R, kGp, short)
                rhs = dx * corr
                for c in range(n):
                    rhs += Km[p, c] * Sp[c] + KeAD[p, c] * X[c]
                U = rhs / (1.0 - dx * wN * kB)
            U_last = U
            R[old] = U  # node N at t_k reuses the slot just freed
            qin = dx * U
            if n == 2:
                S[0] = Sp[0] + Bm[p, 0] * qin
                S[1] = Sp[1] + Bm[p, 1] * qin
            else:
                for c in range(n):
                    S[c] = Sp[c] + Bm[p, c] * qin
            nmax = push_max(dmaxv, dmax, hmax, nmax, U, k + N)
            nmin = push_min(dminv, dmin, hmin, nmin, U, k + N)
        umax = dmaxv[hmax]
        umin = dminv[hmin]
        sup_u = max(abs(umax), abs(umin))
        if n == 2:
            nx = X[0] * X[0] + X[1] * X[1]
        else:
            nx = 0.0
            for c in range(n):
                nx += X[c] * X[c]
        norm = math.sqrt(nx) + sup_u
        if norm > nm or k == 0:
            nm = norm
        if rec_left == 0:
            r = k // rec_every
            record(b, r, X, U_last, mu_rec, norm, rec_X, rec_U, rec_mu, rec_norm)
            if want_w:
                rec_w[b, r] = w_sup(R, head, X, E[p], Bm[p], Km[p], dx, Icum, Y, tmp)
            rec_left = rec_every
        rec_left -= 1
    norm_max[b] = nm
    finish(b, X, R, head, X_end, u_end)


@njit(cache=True, parallel=True, error_model="numpy")
def run_characteristics4(steps: int, rec_every: int, dx: float, Phi: np.ndarray,
                         Gam4: np.ndarray, E: np.ndarray, G: np.ndarray, kG: np.ndarray,
                         Bm: np.ndarray, Km: np.ndarray, KeAD: np.ndarray, mu_rec: float,
                         plant_of: np.ndarray, X0: np.ndarray, U0: np.ndarray,
                         short: np.ndarray, rec_X: np.ndarray, rec_U: np.ndarray,
                         rec_mu: np.ndarray, rec_norm: np.ndarray, rec_w: np.ndarray,
                         norm_max: np.ndarray, X_end: np.ndarray, u_end: np.ndarray,
                         want_w: bool) -> None:
    """Every trajectory b; per plant p: Phi = e^{A dx}, Gam4[p, o + 2, m] (cubic input weights,
    offset o of the stencil), E = e^{A dx}, G[p, i] = e^{A(D - x_i)} B, kG[p, i] = K G[p, i],
    Bm, Km, KeAD = K e^{AD}.  ``short`` is :data:`SHORT_W`.  Outputs filled in place."""
    for b in prange(X0.shape[0]):
        _trajectory4(b, steps, rec_every, dx, Phi, Gam4, E, G, kG, Bm, Km, KeAD, mu_rec,
                     plant_of, X0, U0, short, rec_X, rec_U, rec_mu, rec_norm, rec_w, norm_max,
                     X_end, u_end, want_w)


@njit(cache=True, error_model="numpy")
def run_characteristics4_serial(steps: int, rec_every: int, dx: float, Phi: np.ndarray,
                                Gam4: np.ndarray, E: np.ndarray, G: np.ndarray,
                                kG: np.ndarray, Bm: np.ndarray, Km: np.ndarray,
                                KeAD: np.ndarray, mu_rec: float, plant_of: np.ndarray,
                                X0: np.ndarray, U0: np.ndarray, short: np.ndarray,
                                rec_X: np.ndarray, rec_U: np.ndarray, rec_mu: np.ndarray,
                                rec_norm: np.ndarray, rec_w: np.ndarray, norm_max: np.ndarray,
                                X_end: np.ndarray, u_end: np.ndarray, want_w: bool) -> None:
    """:func:`run_characteristics4` on one thread (no thread-pool start-up)."""
    for b in range(X0.shape[0]):
        _trajectory4(b, steps, rec_every, dx, Phi, Gam4, E, G, kG, Bm, Km, KeAD, mu_rec,
                     plant_of, X0, U0, short, rec_X, rec_U, rec_mu, rec_norm, rec_w, norm_max,
                     X_end, u_end, want_w)
