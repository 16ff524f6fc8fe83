"""Closed-loop simulation of the paper's laws: batched, with a summary.

:func:`simulate` runs many trajectories (initial conditions, and plants of the same n and D) in
one call of the numba kernel (:mod:`certify.simulate.kernel`, method of characteristics) or of
the Lax-Friedrichs kernel (:mod:`certify.simulate.lax_friedrichs`, the paper's scheme).
"""

from __future__ import annotations

import enum
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant, exact_steps

__all__ = ["Scheme", "Trajectories", "simulate", "Summary", "summarize"]

F64 = npt.NDArray[np.float64]


class Scheme(enum.Enum):
    CHARACTERISTICS = "characteristics"
    LAX_FRIEDRICHS = "lax-friedrichs"


@dataclass(frozen=True)
class Trajectories:
    """Recorded samples (every ``rec_every`` steps) of each trajectory b."""

    law: Law
    scheme: Scheme
    dt: float
    dx: float
    N: int
    steps: int
    t: F64  # (R,)
    X: F64  # (batch, R, n)
    U: F64  # (batch, R): U(t) = u(D, t)
    mu: F64  # (batch, R)
    norm: F64  # (batch, R): |X| + ||u||_inf
    w_sup: F64  # (batch, R): ||w||_inf (eq. backstepping_direct_transformation), NaN if off
    t0: F64  # (batch,): NaN when the event never held (or the law has none)
    norm_max: F64  # (batch,): max over every grid time
    switch_times: list[list[float]]
    switch_mu: list[list[float]]
    X_end: F64
    u_end: F64  # (batch, N+1) node values at the final time
    constants: SwitchingConstants | None
    mu_fixed: float | None = None
    notes: tuple[str, ...] = field(default=())
    kernel_seconds: float = 0.0  # wall time of the compiled loop alone (for benchmarks)
    kernel_cpu_seconds: float = 0.0  # CPU time of the process (all threads) over that loop

    @property
    def horizon(self) -> float:
        return self.steps * self.dt


def _stack(fps: Sequence[FloatPlant], N: int, h: float | None) -> dict[str, F64]:
    parts = [exact_steps(fp, N, h) for fp in fps]
    return {
        "Phi": np.stack([p.Phi for p in parts]), "Gam0": np.stack([p.Gam0 for p in parts]),
        "Gam1": np.stack([p.Gam1 for p in parts]), "E": np.stack([p.E for p in parts]),
        "G": np.stack([p.G for p in parts]), "KeAD": np.stack([p.KeAD for p in parts]),
        "B": np.stack([fp.B for fp in fps]), "K": np.stack([fp.K for fp in fps]),
    }


def _params(fps: Sequence[FloatPlant], consts: Sequence[SwitchingConstants | None], law: Law,
            mu: float | None, mu0: Sequence[float], tau: Sequence[float],
            event_rhs: Sequence[float]) -> tuple[F64, F64]:
    qpar = np.array([[fp.M, fp.step, 1.0 if fp.paper_floor else 0.0, fp.layer] for fp in fps])
    z = np.zeros((len(fps), 7))
    for p, c in enumerate(consts):
        if law in (Law.SWITCHED_STATE, Law.SWITCHED_INPUT):
            if c is None:
                raise ValueError("a switched law needs SwitchingConstants")
            z[p] = (mu0[p], c.Mbar1, c.norm_A, tau[p], c.Omega, c.T, event_rhs[p])
        else:
            z[p, 0] = mu if mu is not None else 1.0
    return qpar, z


def simulate(fps: Sequence[FloatPlant], law: Law, *, N: int, horizon: float,
             X0: F64, u0_nodes: F64, plant_of: npt.NDArray[np.int64] | None = None,
             constants: Sequence[SwitchingConstants | None] | None = None,
             mu0: Sequence[float] = (), tau: Sequence[float] = (),
             event_rhs: Sequence[float] = (), mu: float | None = None,
             scheme: Scheme = Scheme.CHARACTERISTICS, dt: float | None = None,
             samples: int = 2000, want_w: bool = True,
             progress: bool = False) -> Trajectories:
    """Simulate ``len(X0)`` trajectories for ``horizon`` time units.

    ``u0_nodes[b]`` are u0 at x_i = i D/N, i = 0..N.  Characteristics: dt = dx = D/N.
    Lax-Friedrichs: dx = D/N and ``dt`` (<= dx, CFL) given.  ``samples`` bounds the number of
    recorded times; the maxima and the event use every grid time.  ``progress``: a tqdm bar on
    stderr over chunks of trajectories (a single trajectory is one compiled call of a few ms).
    """
    if len({fp.n for fp in fps}) != 1 or len({fp.D for fp in fps}) != 1:
        raise ValueError("one batch holds plants of the same n and D")
    nb = X0.shape[0]
    D = fps[0].D
    dx = D / N
    if scheme is Scheme.CHARACTERISTICS:
        step_dt = dx
    else:
        if dt is None or not (0 < dt <= dx * (1 + 1e-12)):
            raise ValueError("Lax-Friedrichs needs 0 < dt <= dx (CFL)")
        step_dt = dt
    steps = int(round(horizon / step_dt))
    rec_every = max(1, math.ceil(steps / samples))
    while steps % rec_every:
        rec_every += 1  # record the final time as well
    R = steps // rec_every + 1
    po = np.zeros(nb, dtype=np.int64) if plant_of is None else plant_of.astype(np.int64)
    cs: Sequence[SwitchingConstants | None] = (
        constants if constants is not None else [None] * len(fps))
    qpar, zpar = _params(fps, cs, law, mu, mu0, tau, event_rhs)
    mats = _stack(fps, N, None if scheme is Scheme.CHARACTERISTICS else step_dt)
    n = fps[0].n
    maxsw = 8
    if law in (Law.SWITCHED_STATE, Law.SWITCHED_INPUT):
        maxsw += int(max(horizon / zpar[p, 3] + horizon / zpar[p, 5] for p in range(len(fps))))
        # (T = inf, no zoom in, adds nothing)
    out = {
        "rec_X": np.zeros((nb, R, n)), "rec_U": np.zeros((nb, R)), "rec_mu": np.zeros((nb, R)),
        "rec_norm": np.zeros((nb, R)), "rec_w": np.full((nb, R), np.nan),
        "t0": np.zeros(nb), "norm_max": np.zeros(nb), "sw_t": np.zeros((nb, maxsw)),
        "sw_mu": np.zeros((nb, maxsw)), "sw_n": np.zeros(nb, dtype=np.int64),
        "X_end": np.zeros((nb, n)), "u_end": np.zeros((nb, N + 1)),
    }
    X0c = np.ascontiguousarray(X0, dtype=np.float64)
    U0c = np.ascontiguousarray(u0_nodes, dtype=np.float64)
    tk = time.perf_counter()
    tc = time.process_time()
    # chunks of trajectories only to drive a progress bar; one call otherwise
    nchunks = min(nb, 20) if progress and nb > 1 else 1
    bounds = np.linspace(0, nb, nchunks + 1).astype(np.int64)
    bar = None
    if nchunks > 1:
        from tqdm import tqdm

        bar = tqdm(total=nb, unit="traj", file=sys.stderr, leave=False)
    for c in range(nchunks):
        lo, hi = int(bounds[c]), int(bounds[c + 1])
        o = {k: v[lo:hi] for k, v in out.items()}
        if scheme is Scheme.CHARACTERISTICS:
            from certify.simulate.kernel import run_characteristics, run_characteristics_serial
            kern = run_characteristics if hi - lo > 1 else run_characteristics_serial
            kern(int(law), steps, rec_every, dx, mats["Phi"], mats["Gam0"], mats["Gam1"],
                 mats["E"], mats["G"], mats["B"], mats["K"], mats["KeAD"], qpar, zpar,
                 po[lo:hi], X0c[lo:hi], U0c[lo:hi], o["rec_X"], o["rec_U"], o["rec_mu"],
                 o["rec_norm"], o["rec_w"], o["t0"], o["norm_max"], o["sw_t"], o["sw_mu"],
                 o["sw_n"], o["X_end"], o["u_end"], want_w)
        else:
            from certify.simulate.lax_friedrichs import run_lax_friedrichs
            run_lax_friedrichs(int(law), steps, rec_every, dx, step_dt, mats["Phi"],
                               mats["Gam0"], mats["Gam1"], mats["G"], mats["B"], mats["K"],
                               mats["KeAD"], qpar, zpar, po[lo:hi], X0c[lo:hi], U0c[lo:hi],
                               o["rec_X"], o["rec_U"], o["rec_mu"], o["rec_norm"], o["t0"],
                               o["norm_max"], o["sw_t"], o["sw_mu"], o["sw_n"], o["X_end"],
                               o["u_end"])
        if bar is not None:
            bar.update(hi - lo)
    if bar is not None:
        bar.close()
    tk = time.perf_counter() - tk
    tc = time.process_time() - tc
    t0 = np.where(out["t0"] < 0, np.nan, out["t0"])
    sw_n = out["sw_n"]
    sw_t = [list(map(float, out["sw_t"][b, : min(int(sw_n[b]), maxsw)])) for b in range(nb)]
    sw_mu = [list(map(float, out["sw_mu"][b, : min(int(sw_n[b]), maxsw)])) for b in range(nb)]
    notes: tuple[str, ...] = ()
    if any(int(v) > maxsw for v in sw_n):
        notes = ("switch log truncated",)
    return Trajectories(
        law=law, scheme=scheme, dt=step_dt, dx=dx, N=N, steps=steps,
        t=np.arange(R, dtype=np.float64) * (rec_every * step_dt), X=out["rec_X"],
        U=out["rec_U"], mu=out["rec_mu"],
        norm=out["rec_norm"], w_sup=out["rec_w"], t0=t0, norm_max=out["norm_max"],
        switch_times=sw_t, switch_mu=sw_mu, X_end=out["X_end"], u_end=out["u_end"],
        constants=cs[0], mu_fixed=mu, notes=notes, kernel_seconds=tk,
        kernel_cpu_seconds=tc)


@dataclass(frozen=True)
class Summary:
    law: str
    t0: float | None
    switch_times: list[float]
    mu_final: float
    norm_max: float
    norm_final: float
    horizon: float
    dt: float
    converged: bool


def summarize(tr: Trajectories, b: int = 0, law_name: str | None = None) -> Summary:
    """``converged`` is a heuristic reading of the trajectory, not a proof: every sample is
    finite, and the largest norm over the last quarter of the horizon is below half the largest
    over the second quarter and below the initial norm."""
    norm = tr.norm[b]
    R = norm.shape[0]
    q = max(1, R // 4)
    final = float(norm[-1])
    finite = bool(np.all(np.isfinite(norm)))
    last = float(np.max(norm[R - q:]))
    second = float(np.max(norm[q:2 * q])) if 2 * q <= R - q else last
    converged = finite and last <= 0.5 * second and last < float(norm[0])
    t0v = float(tr.t0[b])
    return Summary(
        law=law_name or tr.law.name.lower(), t0=None if math.isnan(t0v) else t0v,
        switch_times=tr.switch_times[b], mu_final=float(tr.mu[b, -1]),
        norm_max=float(tr.norm_max[b]), norm_final=final, horizon=tr.horizon, dt=tr.dt,
        converged=converged)
