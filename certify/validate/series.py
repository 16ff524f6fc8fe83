"""What the claims read off one simulated trajectory: norms, zoom, intervals (float estimates).

Everything comes from the recorded samples (every grid time is recorded): ||u(t)||_inf is the
recorded |X| + ||u||_inf minus |X|; ||w(t)||_inf is the simulator's sup over the nodes of eq.
backstepping_direct_transformation; under input quantization U_nom(t) of eq. nominalU is
rebuilt from the recorded inputs (u(y, t) = U(t + y - D), the transport's exact solution) with
the simulator's own rule (trapezoid on the nodes, end point y = D the previous input).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from certify.simulate.discretize import FloatPlant, plant_key, steps_for_key
from certify.simulate.run import Trajectories

__all__ = ["Series", "series_of", "Interval"]

F64 = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Interval:
    """Zoom-in interval i: (start, start + T], mu = mu_i there; samples k_first..k_last; the
    last grid time <= start is k_start."""

    i: int
    start: float
    end: float
    k_start: int
    k_first: int
    k_last: int
    complete: bool  # start + T within the horizon


@dataclass(frozen=True)
class Series:
    t: F64
    dt: float
    X: F64  # (R, n)
    norm_X: F64
    norm_u: F64  # ||u(t)||_inf
    norm_w: F64  # ||w(t)||_inf
    mu: F64
    U: F64
    U_nom: F64 | None  # input mode only
    t0: float  # NaN: the event never held
    k0: int  # index of t0 (-1 if none)
    T: float  # the simulated zoom-in period (inf: no zoom in)
    intervals: tuple[Interval, ...]

    @property
    def norm(self) -> F64:
        out: F64 = self.norm_X + self.norm_u
        return out

    @property
    def norm_Xw(self) -> F64:  # noqa: N802 - the paper's |X| + ||w||
        out: F64 = self.norm_X + self.norm_w
        return out


def _intervals(t: F64, dt: float, t0: float, T: float) -> tuple[Interval, ...]:
    if math.isnan(t0) or not math.isfinite(T) or T <= 0:
        return ()
    H = float(t[-1])
    out = []
    i = 1
    while True:
        s = t0 + (i - 1) * T
        if s >= H:
            break
        e = s + T
        # grid times: the tolerance absorbs the rounding of k dt (the kernel's own rule: a new
        # mu is used from the first grid time strictly after the switch instant)
        k_start = int(math.floor(s / dt + 1e-9))
        k_first = k_start + 1
        k_last = min(int(math.floor(e / dt + 1e-9)), len(t) - 1)
        if k_first <= k_last:
            out.append(Interval(i, s, e, k_start, k_first, k_last, e <= H + 1e-9 * dt))
        i += 1
    return tuple(out)


def _u_nom(tr: Trajectories, fp: FloatPlant, u0_nodes: F64) -> F64:
    """U_nom(t_k) = K e^{AD} X(t_k) + int_0^D K e^{A(D-y)} B u(y, t_k) dy at every grid time."""
    N, dx = tr.N, tr.dx
    st = steps_for_key(plant_key(fp), N, None)  # the simulator's own (memoised) matrices
    g = st.G @ fp.K  # g_j = K e^{A (D - j dx)} B
    c = g * dx
    c[0] *= 0.5
    c[N] *= 0.5
    stream = np.concatenate([u0_nodes, tr.U[0, 1:]])  # u(j dx, t_k) = stream[k + j]
    c_exp = c[:N].copy()
    c_exp[N - 1] += c[N]  # explicit end point: u(D^-, t_k) = U(t_{k-1}), as in the kernel
    integral = np.correlate(stream[:-1], c_exp, mode="valid")
    integral = np.concatenate([[float(stream[: N + 1] @ c)], integral[1:]])
    out: F64 = tr.X[0] @ st.KeAD + integral
    return out


def series_of(tr: Trajectories, fp: FloatPlant, u0_nodes: F64, input_mode: bool) -> Series:
    """The series of trajectory 0 of ``tr`` (recorded at every grid time)."""
    if tr.steps + 1 != tr.t.shape[0]:
        raise ValueError("validation needs every grid time recorded")
    norm_X = np.linalg.norm(tr.X[0], axis=1)
    norm_u = np.maximum(tr.norm[0] - norm_X, 0.0)
    t0 = float(tr.t0[0])
    k0 = -1 if math.isnan(t0) else int(round(t0 / tr.dt))
    T = tr.constants.T if tr.constants is not None else math.inf
    return Series(
        t=tr.t, dt=tr.dt, X=tr.X[0], norm_X=norm_X, norm_u=norm_u, norm_w=tr.w_sup[0],
        mu=tr.mu[0], U=tr.U[0], U_nom=_u_nom(tr, fp, u0_nodes) if input_mode else None,
        t0=t0, k0=k0, T=T, intervals=_intervals(tr.t, tr.dt, t0, T))
