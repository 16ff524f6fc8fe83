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
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import (
    FloatPlant,
    PlantKey,
    cubic_for_key,
    plant_key,
    steps_for_key,
)

__all__ = ["Scheme", "Trajectories", "Prepared", "prepare", "simulate", "Summary", "summarize"]

F64 = npt.NDArray[np.float64]


class Scheme(enum.Enum):
    CHARACTERISTICS = "characteristics"  # second order, every law (the default)
    CHARACTERISTICS4 = "characteristics4"  # fourth order, the unquantized law only
    LAX_FRIEDRICHS = "lax-friedrichs"  # the paper's scheme, first order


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


def _stack_keys(keys: tuple[PlantKey, ...], N: int, h: float | None,
                cubic: bool) -> dict[str, F64]:
    """The per-plant step matrices stacked along a leading plant axis (fresh arrays)."""
    parts = [steps_for_key(k, N, h) for k in keys]
    out = {
        "Phi": np.stack([p.Phi for p in parts]), "Gam0": np.stack([p.Gam0 for p in parts]),
        "Gam1": np.stack([p.Gam1 for p in parts]), "E": np.stack([p.E for p in parts]),
        "G": np.stack([p.G for p in parts]), "KeAD": np.stack([p.KeAD for p in parts]),
        "B": np.stack([np.frombuffer(k[2]) for k in keys]),
        "K": np.stack([np.frombuffer(k[3]) for k in keys]),
    }
    if cubic:
        cub = [cubic_for_key(k, N) for k in keys]
        out["Gam4"] = np.stack([c[0] for c in cub])
        out["kG"] = np.stack([c[1] for c in cub])
    return out


# a few plants, called again and again (benchmarks, campaigns over initial conditions): reuse
# the stacks; the kernels only read them.  Large batches of plants are stacked afresh (memory).
_stack_memo = lru_cache(maxsize=8)(_stack_keys)


def _stack(fps: Sequence[FloatPlant], N: int, h: float | None,
           cubic: bool = False) -> dict[str, F64]:
    keys = tuple(plant_key(fp) for fp in fps)
    return (_stack_memo if len(keys) <= 4 else _stack_keys)(keys, N, h, cubic)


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


def _run_kernel(scheme: Scheme, law: Law, steps: int, rec_every: int, dx: float,
                step_dt: float, mats: dict[str, F64], qpar: F64, zpar: F64,
                po: npt.NDArray[np.int64], X0c: F64, U0c: F64, o: dict[str, F64],
                want_w: bool) -> None:
    """One compiled call on trajectories ``X0c`` (outputs ``o`` filled in place)."""
    many = X0c.shape[0] > 1
    if scheme is Scheme.CHARACTERISTICS4:
        from certify.simulate.kernel4 import (
            SHORT_W,
            run_characteristics4,
            run_characteristics4_serial,
        )
        kern4 = run_characteristics4 if many else run_characteristics4_serial
        kern4(steps, rec_every, dx, mats["Phi"], mats["Gam4"], mats["E"], mats["G"],
              mats["kG"], mats["B"], mats["K"], mats["KeAD"], float(zpar[0, 0]),
              po, X0c, U0c, SHORT_W, o["rec_X"], o["rec_U"],
              o["rec_mu"], o["rec_norm"], o["rec_w"], o["norm_max"], o["X_end"],
              o["u_end"], want_w)
        o["t0"][:] = -1.0
    elif scheme is Scheme.CHARACTERISTICS:
        from certify.simulate.kernel import run_characteristics, run_characteristics_serial
        kern = run_characteristics if many else run_characteristics_serial
        kern(int(law), steps, rec_every, dx, mats["Phi"], mats["Gam0"], mats["Gam1"],
             mats["E"], mats["G"], mats["B"], mats["K"], mats["KeAD"], qpar, zpar,
             po, X0c, U0c, o["rec_X"], o["rec_U"], o["rec_mu"],
             o["rec_norm"], o["rec_w"], o["t0"], o["norm_max"], o["sw_t"], o["sw_mu"],
             o["sw_n"], o["X_end"], o["u_end"], want_w)
    else:
        from certify.simulate.lax_friedrichs import run_lax_friedrichs
        run_lax_friedrichs(int(law), steps, rec_every, dx, step_dt, mats["Phi"],
                           mats["Gam0"], mats["Gam1"], mats["G"], mats["B"], mats["K"],
                           mats["KeAD"], qpar, zpar, po, X0c, U0c,
                           o["rec_X"], o["rec_U"], o["rec_mu"], o["rec_norm"], o["t0"],
                           o["norm_max"], o["sw_t"], o["sw_mu"], o["sw_n"], o["X_end"],
                           o["u_end"])


@dataclass(frozen=True, eq=False)
class Prepared:
    """Everything of a simulation that does not depend on the initial data: the step matrices,
    the law's parameters, the grid and the recording plan (:func:`prepare`).  :meth:`run` then
    costs one compiled call plus the allocation of its outputs, so a campaign over initial
    conditions pays the set-up once (as a compiled jitcdde module is built once)."""

    law: Law
    scheme: Scheme
    N: int
    n: int
    n_plants: int
    dx: float
    step_dt: float
    steps: int
    rec_every: int
    samples_recorded: int
    maxsw: int
    mats: dict[str, F64]
    qpar: F64
    zpar: F64
    constants: SwitchingConstants | None
    mu_fixed: float | None
    want_w: bool

    def run(self, X0: F64, u0_nodes: F64, plant_of: npt.NDArray[np.int64] | None = None,
            progress: bool = False) -> Trajectories:
        """Trajectories from X0 (batch, n) and u0 at the nodes (batch, N + 1); ``plant_of[b]``
        is the plant (index into the prepared plants) of trajectory b (default all 0)."""
        nb = X0.shape[0]
        n, R, maxsw = self.n, self.samples_recorded, self.maxsw
        if X0.shape != (nb, n) or u0_nodes.shape != (nb, self.N + 1):
            raise ValueError(f"X0 must be (batch, {n}) and u0_nodes (batch, {self.N + 1})")
        if plant_of is None:
            po = np.zeros(nb, dtype=np.int64)
        else:
            po = np.ascontiguousarray(plant_of, dtype=np.int64)
            if po.shape != (nb,) or (nb and not 0 <= int(po.min()) <= int(po.max())
                                     < self.n_plants):
                raise ValueError("plant_of must give a prepared plant for every trajectory")
        out = {
            "rec_X": np.empty((nb, R, n)), "rec_U": np.empty((nb, R)),
            "rec_mu": np.empty((nb, R)), "rec_norm": np.empty((nb, R)),
            "rec_w": np.full((nb, R), np.nan), "t0": np.empty(nb), "norm_max": np.empty(nb),
            "sw_t": np.zeros((nb, maxsw)), "sw_mu": np.zeros((nb, maxsw)),
            "sw_n": np.zeros(nb, dtype=np.int64), "X_end": np.empty((nb, n)),
            "u_end": np.empty((nb, self.N + 1)),
        }
        X0c = np.ascontiguousarray(X0, dtype=np.float64)
        U0c = np.ascontiguousarray(u0_nodes, dtype=np.float64)
        # chunks of trajectories only to drive a progress bar; one call otherwise
        nchunks = min(nb, 20) if progress and nb > 1 else 1
        bar = None
        if nchunks > 1:
            from tqdm import tqdm

            bar = tqdm(total=nb, unit="traj", file=sys.stderr, leave=False)
        tk = tc = 0.0
        for c in range(nchunks):
            lo, hi = nb * c // nchunks, nb * (c + 1) // nchunks
            o = {k: v[lo:hi] for k, v in out.items()} if nchunks > 1 else out
            w0, c0 = time.perf_counter(), time.process_time()
            _run_kernel(self.scheme, self.law, self.steps, self.rec_every, self.dx,
                        self.step_dt, self.mats, self.qpar, self.zpar, po[lo:hi],
                        X0c[lo:hi], U0c[lo:hi], o, self.want_w)
            tk += time.perf_counter() - w0
            tc += time.process_time() - c0
            if bar is not None:
                bar.update(hi - lo)
        if bar is not None:
            bar.close()
        t0 = out["t0"]
        sw_t: list[list[float]] = [[] for _ in range(nb)]
        sw_mu: list[list[float]] = [[] for _ in range(nb)]
        notes: tuple[str, ...] = ()
        sw_n = out["sw_n"]
        if self.law not in (Law.SWITCHED_STATE, Law.SWITCHED_INPUT):
            t0.fill(np.nan)  # no event, no switch (the fixed and unquantized laws)
        elif nb:
            t0[t0 < 0] = np.nan
            for b in range(nb):
                m = min(int(sw_n[b]), maxsw)
                sw_t[b] = out["sw_t"][b, :m].tolist()
                sw_mu[b] = out["sw_mu"][b, :m].tolist()
            if int(sw_n.max()) > maxsw:
                notes = ("switch log truncated",)
        return Trajectories(
            law=self.law, scheme=self.scheme, dt=self.step_dt, dx=self.dx, N=self.N,
            steps=self.steps,
            t=np.arange(R, dtype=np.float64) * (self.rec_every * self.step_dt),
            X=out["rec_X"], U=out["rec_U"], mu=out["rec_mu"], norm=out["rec_norm"],
            w_sup=out["rec_w"], t0=t0, norm_max=out["norm_max"], switch_times=sw_t,
            switch_mu=sw_mu, X_end=out["X_end"], u_end=out["u_end"],
            constants=self.constants, mu_fixed=self.mu_fixed, notes=notes,
            kernel_seconds=tk, kernel_cpu_seconds=tc)


def prepare(fps: Sequence[FloatPlant], law: Law, *, N: int, horizon: float,
            constants: Sequence[SwitchingConstants | None] | None = None,
            mu0: Sequence[float] = (), tau: Sequence[float] = (),
            event_rhs: Sequence[float] = (), mu: float | None = None,
            scheme: Scheme = Scheme.CHARACTERISTICS, dt: float | None = None,
            samples: int = 2000, want_w: bool = True) -> Prepared:
    """The initial-data-independent part of :func:`simulate` (same arguments)."""
    if len({fp.n for fp in fps}) != 1 or len({fp.D for fp in fps}) != 1:
        raise ValueError("one batch holds plants of the same n and D")
    D = fps[0].D
    dx = D / N
    if scheme is Scheme.CHARACTERISTICS4:
        if law is not Law.UNQUANTIZED:
            raise ValueError("the fourth-order scheme is for the unquantized law only (a "
                             "quantized integrand is piecewise constant: order 2 is as good)")
        if N < 3:
            raise ValueError("the fourth-order scheme needs N >= 3")
        kB = max(abs(float(fp.K @ fp.B)) for fp in fps)
        if dx * kB > 1.0:  # keeps 1 - dx w_N K B >= 1/2 (w_N <= 1/2) in the implicit end
            raise ValueError(f"the fourth-order scheme needs D/N * |K B| <= 1: take N >= "
                             f"{math.ceil(D * kB)}")
    if scheme is not Scheme.LAX_FRIEDRICHS:
        step_dt = dx
    else:
        if dt is None or not (0 < dt <= dx * (1 + 1e-12)):
            raise ValueError("Lax-Friedrichs needs 0 < dt <= dx (CFL)")
        step_dt = dt
    steps = int(round(horizon / step_dt))
    rec_every = max(1, math.ceil(steps / samples))
    while steps % rec_every:
        rec_every += 1  # record the final time as well
    cs: Sequence[SwitchingConstants | None] = (
        constants if constants is not None else [None] * len(fps))
    qpar, zpar = _params(fps, cs, law, mu, mu0, tau, event_rhs)
    mats = _stack(fps, N, None if scheme is not Scheme.LAX_FRIEDRICHS else step_dt,
                  cubic=scheme is Scheme.CHARACTERISTICS4)
    maxsw = 8
    if law in (Law.SWITCHED_STATE, Law.SWITCHED_INPUT):
        maxsw += int(max(horizon / zpar[p, 3] + horizon / zpar[p, 5] for p in range(len(fps))))
        # (T = inf, no zoom in, adds nothing)
    return Prepared(law=law, scheme=scheme, N=N, n=fps[0].n, n_plants=len(fps), dx=dx,
                    step_dt=step_dt, steps=steps, rec_every=rec_every,
                    samples_recorded=steps // rec_every + 1, maxsw=maxsw, mats=mats,
                    qpar=qpar, zpar=zpar, constants=cs[0], mu_fixed=mu, want_w=want_w)


def _check_arguments(fps: Sequence[FloatPlant], law: object,
                     constants: Sequence[SwitchingConstants | None] | None,
                     mu0: Sequence[float], tau: Sequence[float],
                     event_rhs: Sequence[float]) -> None:
    """Refuse wrong arguments here, with their names, rather than deep in the kernel."""
    if not isinstance(law, Law):
        raise TypeError(f"simulate: law must be a certify.laws.registry.Law (a LawInfo's "
                        f".law), not {type(law).__name__}")
    if law in (Law.SWITCHED_STATE, Law.SWITCHED_INPUT):
        given = {"constants": constants or (), "mu0": mu0, "tau": tau, "event_rhs": event_rhs}
        for name, seq in given.items():
            if len(seq) < len(fps):
                raise ValueError(f"simulate: the switched law needs {name} for each of the "
                                 f"{len(fps)} plant(s), got {len(seq)}")


def simulate(fps: Sequence[FloatPlant], law: Law, *, N: int, horizon: float,
             X0: F64, u0_nodes: F64, plant_of: npt.NDArray[np.int64] | None = None,
             constants: Sequence[SwitchingConstants | None] | None = None,
             mu0: Sequence[float] = (), tau: Sequence[float] = (),
             event_rhs: Sequence[float] = (), mu: float | None = None,
             scheme: Scheme = Scheme.CHARACTERISTICS, dt: float | None = None,
             samples: int = 2000, want_w: bool = True,
             progress: bool = False) -> Trajectories:
    """Simulate ``len(X0)`` trajectories for ``horizon`` time units.

    ``u0_nodes[b]`` are u0 at x_i = i D/N, i = 0..N.  Characteristics: dt = dx = D/N (second
    order; ``Scheme.CHARACTERISTICS4``: fourth order, unquantized law).  Lax-Friedrichs: dx =
    D/N and ``dt`` (<= dx, CFL) given.  ``samples`` bounds the number of recorded times; the
    maxima and the event use every grid time.  ``progress``: a tqdm bar on stderr over chunks
    of trajectories (a single trajectory is one compiled call of a few ms).
    """
    _check_arguments(fps, law, constants, mu0, tau, event_rhs)
    return prepare(fps, law, N=N, horizon=horizon, constants=constants, mu0=mu0, tau=tau,
                   event_rhs=event_rhs, mu=mu, scheme=scheme, dt=dt, samples=samples,
                   want_w=want_w).run(X0, u0_nodes, plant_of, progress)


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
