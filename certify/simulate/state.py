"""The kernels' state: what one compiled call reads and writes, as numba-typed named tuples.

A call of any scheme's kernel takes four arguments, all named tuples of arrays and scalars (so
no two arrays of the same shape can be swapped by position):

- :class:`Plan`: the law, the grid, the recording plan and the recorded-signal flags;
- :class:`Mats`: the discretized plants (step matrices stacked along a leading plant axis), their
  quantizer parameters and zoom schedules;
- :class:`Init`: the initial data of each trajectory and its plant;
- :class:`Rec`: the outputs, filled in place.

Every field has one numba type whatever the scheme, law or flags (an unused array is empty),
so each kernel is compiled once.  :class:`Signal` lists the signals a caller may add to the
always-recorded X, U, mu and |X| + ||u||_inf.
"""

from __future__ import annotations

import enum
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
from numba import njit

from certify.simulate.borrow import borrowed

__all__ = ["Signal", "Plan", "Mats", "Init", "Rec", "SAT_COLUMNS",
           "W_DIRECT", "X_NORM", "U_SUP", "W_SUP", "SATURATION", "PlantView", "plant_view",
           "borrow_rec", "plant_index"]

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]
U8 = npt.NDArray[np.uint8]

# bits of Plan.flags (plain ints: numba tests them at run time, one compiled kernel for all)
W_DIRECT = 1  # ||w||_inf from the whole buffer at the recorded times, O(N n^2) each (w_sup)
X_NORM = 2
U_SUP = 4
W_SUP = 8
SATURATION = 16


class Signal(enum.IntFlag):
    """Optional recorded signals (:attr:`Trajectories` fields, ``None`` when not asked for)."""

    X_NORM = X_NORM  # |X(t)|  -> Trajectories.x_norm
    U_SUP = U_SUP  # ||u(t)||_inf over [0, D]  -> Trajectories.u_sup
    W_SUP = W_SUP  # ||w(t)||_inf, eq. backstepping_direct_transformation, sliding  -> w_inf
    SATURATION = SATURATION  # each quantizer's saturation flag  -> Trajectories.saturated


#: Columns of ``Trajectories.saturated``: the argument of that quantizer left [-M, M] at some
#: grid time since the previous recorded sample (q1, q2: laws quantizing the measurements;
#: qbar: the input quantizer of Theorem 2, where it is applied, t > t0).
SAT_COLUMNS = ("q1(X/mu)", "q2(u/mu)", "qbar(U_nom/mu)")


class Plan(NamedTuple):
    """The law code, the grid and the recording plan of one call."""

    law: int
    steps: int
    n_rec: int  # recorded samples r = 0..n_rec at steps (r steps) // n_rec (recording.rec_step)
    dx: float
    dt: float  # the time step (= dx for the characteristics schemes)
    flags: int  # W_DIRECT | X_NORM | U_SUP | W_SUP | SATURATION


class Mats(NamedTuple):
    """Per plant p (leading axis): the exact one-step matrices, the quantizer and the zoom.

    Phi, Gam0, Gam1: X+ = Phi X + Gam0 u(0, t) + Gam1 u(0, t + dt); E = e^{A dx};
    G[p, i] = e^{A(D - x_i)} B; B, K; KeAD = K e^{AD}; Gam4, kG: the fourth-order scheme's
    cubic input weights and K G_i (zeros for the others); short: its short-piece weights;
    qpar[p] = (M, step, paper_floor, layer); zpar[p] = (mu_fixed_or_mu0, Mbar1, norm_A, tau,
    Omega, T, event_rhs).
    """

    Phi: F64
    Gam0: F64
    Gam1: F64
    E: F64
    G: F64
    B: F64
    K: F64
    KeAD: F64
    Gam4: F64
    kG: F64
    short: F64
    qpar: F64
    zpar: F64


class Init(NamedTuple):
    """Initial data: X0 (batch, n), u0 at the nodes (batch, N + 1), the plant of each (empty:
    plant 0 for all, :func:`plant_index`); and the parallel kernels' number of workers
    (:mod:`certify.simulate.workers`)."""

    X0: F64
    U0: F64
    plant_of: I64
    workers: int = 1


@njit(cache=True, inline="always")
def plant_index(init: Init, b: int) -> int:
    """The plant of trajectory b (0 when ``plant_of`` is empty: one plant for all)."""
    return init.plant_of[b] if init.plant_of.shape[0] else 0


class Rec(NamedTuple):
    """Outputs per trajectory b (recorded sample r; empty arrays for signals not asked for)."""

    X: F64  # (batch, R, n)
    U: F64  # (batch, R)
    mu: F64
    norm: F64  # |X| + ||u||_inf
    w_sup: F64  # ||w||_inf from the whole buffer (W_DIRECT), NaN otherwise
    x_norm: F64
    u_sup: F64
    w_inf: F64  # ||w||_inf by the sliding update (W_SUP)
    sat: U8  # (batch, R, 3): SAT_COLUMNS
    t0: F64  # (batch,): -1 when the event never held
    norm_max: F64
    sw_t: F64  # (batch, maxsw): switch times and the new mu
    sw_mu: F64
    sw_n: I64  # (batch,): switches (may exceed maxsw: the log is then truncated)
    X_end: F64
    u_end: F64  # (batch, N + 1)


@njit(cache=True, inline="always")
def borrow_rec(r: Rec) -> Rec:
    """The outputs as borrowed views (:func:`certify.simulate.borrow.borrowed`): ``r`` is a
    kernel argument, alive for the whole call."""
    return Rec(borrowed(r.X), borrowed(r.U), borrowed(r.mu), borrowed(r.norm),
               borrowed(r.w_sup), borrowed(r.x_norm), borrowed(r.u_sup), borrowed(r.w_inf),
               borrowed(r.sat), borrowed(r.t0), borrowed(r.norm_max), borrowed(r.sw_t),
               borrowed(r.sw_mu), borrowed(r.sw_n), borrowed(r.X_end), borrowed(r.u_end))


class PlantView(NamedTuple):
    """One plant's rows of :class:`Mats` (views taken once per trajectory)."""

    Phi: F64
    Gam0: F64
    Gam1: F64
    E: F64
    G: F64
    B: F64
    K: F64
    KeAD: F64
    Gam4: F64
    kG: F64


@njit(cache=True, inline="always")
def plant_view(m: Mats, p: int) -> PlantView:
    """Plant p's rows, borrowed (:func:`certify.simulate.borrow.borrowed`): ``m`` is a
    kernel argument, alive for the whole call."""
    return PlantView(borrowed(m.Phi[p]), borrowed(m.Gam0[p]), borrowed(m.Gam1[p]),
                     borrowed(m.E[p]), borrowed(m.G[p]), borrowed(m.B[p]), borrowed(m.K[p]),
                     borrowed(m.KeAD[p]), borrowed(m.Gam4[p]), borrowed(m.kG[p]))
