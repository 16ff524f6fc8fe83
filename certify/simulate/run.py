"""Closed-loop simulation of the paper's laws: batched, with a summary.

:func:`simulate` runs many trajectories (initial conditions, and plants of the same n and D) in
one call of the numba kernel (:mod:`certify.simulate.kernel`, method of characteristics) or of
the Lax-Friedrichs kernel (:mod:`certify.simulate.lax_friedrichs`, the paper's scheme).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache
from time import perf_counter
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from certify.laws.registry import Law
from certify.simulate.call import F64_DTYPE, INPUT_FLAGS, KernelCall, as_input
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import (
    FloatPlant,
    PlantKey,
    cubic_for_key,
    plant_key,
    steps_for_key,
)
from certify.simulate.packed import NO_PLANTS, pack_constants, rec_offsets, scratch_size
from certify.simulate.recent import IdentityMemo, LastCall
from certify.simulate.state import SAT_COLUMNS, W_DIRECT, Mats, Plan, Signal
from certify.simulate.trajectories import (
    Header,
    PackedTrajectories,
    Scheme,
    Trajectories,
    packed_trajectories,
)
from certify.simulate.workers import n_workers

__all__ = ["Scheme", "Trajectories", "Prepared", "prepare", "simulate", "Summary", "summarize",
           "Signal", "SAT_COLUMNS"]

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]
NO_SIGNALS = Signal(0)
# a batch runs on numba's threads when it has at least this many trajectory-steps (~1 ms of
# work); below, waking the thread pool costs more than it saves (and on a loaded machine the
# whole call waits until the other thread gets a core): the serial kernel, same outputs
PARALLEL_MIN_STEPS = 30_000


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
    else:  # one numba type for every scheme: small zero arrays the kernel does not read
        n = keys[0][1]
        out["Gam4"] = np.zeros((len(keys), 3, 4, n))
        out["kG"] = np.zeros((len(keys), N + 1))
    for arr in out.values():
        arr.setflags(write=False)  # shared between calls (memoised)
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


_CALLS: dict[tuple[Scheme, bool | None], KernelCall] = {}


def _kernel(scheme: Scheme, many: bool | None) -> KernelCall:
    """The compiled entry point (the serial one for a single trajectory: no thread pool;
    ``many`` None: the entry of one trajectory on plant 0, ``run_*_one``, 5 arguments)."""
    call = _CALLS.get((scheme, many))
    if call is not None:
        return call
    if scheme is Scheme.CHARACTERISTICS4:
        from certify.simulate import kernel4
        disp = (kernel4.run_characteristics4_one if many is None else
                kernel4.run_characteristics4 if many else kernel4.run_characteristics4_serial)
    elif scheme is Scheme.CHARACTERISTICS:
        from certify.simulate import kernel
        disp = (kernel.run_characteristics_one if many is None else
                kernel.run_characteristics if many else kernel.run_characteristics_serial)
    else:
        from certify.simulate import lax_friedrichs
        disp = (lax_friedrichs.run_lax_friedrichs_one if many is None
                else lax_friedrichs.run_lax_friedrichs)
    call = _CALLS[(scheme, many)] = KernelCall(disp)
    return call


def _short_weights(N: int) -> F64:
    """The fourth-order scheme's weights of short pieces: at N = 4 the whole window's 4-cell
    piece takes the rule without Simpson's parasitic root (:data:`kernel4.WINDOW4_W`); the
    pieces of a split window have at most 3 cells there, where both tables agree."""
    from certify.simulate.kernel4 import SHORT_W, WINDOW4_W
    return WINDOW4_W if N == 4 else SHORT_W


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
    plan: Plan
    mats: Mats
    samples_recorded: int
    maxsw: int
    t: F64  # the recorded times (read-only, shared by the runs)
    constants: SwitchingConstants | None
    mu_fixed: float | None
    signals: Signal

    @property
    def dx(self) -> float:
        return self.plan.dx

    @property
    def step_dt(self) -> float:
        return self.plan.dt

    @property
    def steps(self) -> int:
        return self.plan.steps

    @property
    def rec_every(self) -> int:
        """The largest spacing of the recorded samples, in steps (the others are one less)."""
        return max(1, -(-self.plan.steps // self.plan.n_rec)) if self.plan.n_rec else 1

    @property
    def want_w(self) -> bool:
        return bool(self.plan.flags & W_DIRECT)

    def _plant_of(self, nb: int, plant_of: npt.NDArray[np.int64] | None) -> I64:
        if plant_of is None:
            return np.zeros(nb, dtype=np.int64)
        po = as_input(np.asarray(plant_of), np.int64)
        if po.shape != (nb,) or (nb and not 0 <= int(po.min()) <= int(po.max())
                                 < self.n_plants):
            raise ValueError("plant_of must give a prepared plant for every trajectory")
        return po

    @cached_property
    def header(self) -> Header:
        """The fields every run's :class:`Trajectories` shares."""
        return Header(law=self.law, scheme=self.scheme, dt=self.step_dt, dx=self.dx, N=self.N,
                      steps=self.steps, t=self.t, constants=self.constants,
                      mu_fixed=self.mu_fixed, R=self.samples_recorded, n=self.n,
                      maxsw=self.maxsw, flags=self.plan.flags)

    @cached_property
    def cst(self) -> F64:
        """:attr:`plan` and :attr:`mats` packed for the kernels (:mod:`certify.simulate.packed`)."""
        return pack_constants(self.plan, self.mats)

    def out_size(self, nb: int, workers: int = 1) -> int:
        """Length of the one output array of a run of ``nb`` trajectories on ``workers``
        workers: the outputs, then each worker's scratch buffers."""
        key = (nb, workers)
        size = self._sizes.get(key)
        if size is None:
            size = rec_offsets(nb, self.samples_recorded, self.n, self.N + 1, self.maxsw,
                               self.plan.flags)[-1] + workers * scratch_size(self.n, self.N + 1)
            if len(self._sizes) < 16:
                self._sizes[key] = size
        return size

    @cached_property
    def _sizes(self) -> dict[tuple[int, int], int]:
        return {}

    @cached_property
    def _one(self) -> tuple[tuple[int, int], tuple[int, int], int, KernelCall, F64, Header,
                            int]:
        """What a run of one trajectory on plant 0 passes and checks, formed once: the shapes
        of X0 and u0, the output's length, the kernel of one trajectory (``run_*_one``),
        ``cst``, the header and the switch log's room."""
        return ((1, self.n), (1, self.N + 1), self.out_size(1, 1), _kernel(self.scheme, None),
                self.cst, self.header, self.maxsw)

    def run(self, X0: F64, u0_nodes: F64, plant_of: npt.NDArray[np.int64] | None = None,
            progress: bool = False, cpu_time: bool = False) -> Trajectories:
        """Trajectories from X0 (batch, n) and u0 at the nodes (batch, N + 1); ``plant_of[b]``
        is the plant (index into the prepared plants) of trajectory b (default all 0).
        ``cpu_time``: also measure ``kernel_cpu_seconds`` (for benchmarks)."""
        if plant_of is None and not cpu_time:
            tr = _run_one(self._one, X0, u0_nodes)
            if tr is not None:
                return tr
        return self._run_batch(X0, u0_nodes, plant_of, progress, cpu_time)

    def _run_batch(self, X0: F64, u0_nodes: F64, plant_of: npt.NDArray[np.int64] | None,
                   progress: bool, cpu_time: bool) -> Trajectories:
        """:meth:`run` in general: a batch, several plants, a progress bar or CPU time."""
        nb = X0.shape[0]
        if X0.shape != (nb, self.n) or u0_nodes.shape != (nb, self.N + 1):
            raise ValueError(f"X0 must be (batch, {self.n}) and u0_nodes (batch, "
                             f"{self.N + 1})")
        workers = n_workers(nb) if nb > 1 else 1
        X0c, U0c = as_input(X0, np.float64), as_input(u0_nodes, np.float64)
        po = NO_PLANTS if plant_of is None else self._plant_of(nb, plant_of)
        out = np.empty(self.out_size(nb, workers))
        if progress and nb > 1:
            most, tk, tc = self._call_chunks(_Args(X0c, U0c, po, workers, out), cpu_time)
        elif cpu_time:
            most, tk, tc = self._call(_Args(X0c, U0c, po, workers, out), 0, nb, True)
        else:
            kern = self.kernel_for(nb)
            entry = kern.entry or kern
            rows = (0, nb, self.samples_recorded, self.maxsw)
            w0 = perf_counter()
            most = entry(self.cst, X0c, U0c, po, workers, out, rows)
            tk, tc = perf_counter() - w0, 0.0
        return packed_trajectories(self.header, out, nb, most, tk, tc)

    @cached_property
    def _kernels(self) -> tuple[KernelCall, KernelCall]:
        return _kernel(self.scheme, False), _kernel(self.scheme, True)

    def kernel_for(self, nb: int) -> KernelCall:
        """The kernel a batch of ``nb`` runs on: on numba's threads from
        :data:`PARALLEL_MIN_STEPS` trajectory-steps, else the serial one."""
        return self._kernels[nb > 1 and nb * self.plan.steps >= PARALLEL_MIN_STEPS]

    def _call(self, a: _Args, lo: int, hi: int, cpu_time: bool) -> tuple[int, float, float]:
        """The compiled call for trajectories lo..hi-1: (largest switch count, wall, CPU
        seconds)."""
        kern = self.kernel_for(hi - lo)
        rows = (lo, hi, self.samples_recorded, self.maxsw)
        c0 = time.process_time() if cpu_time else 0.0
        w0 = perf_counter()
        most = kern(self.cst, a.X0, a.U0, a.plant_of, a.workers, a.out, rows)
        tk = perf_counter() - w0
        return most, tk, time.process_time() - c0 if cpu_time else 0.0

    def _call_chunks(self, a: _Args, cpu_time: bool) -> tuple[int, float, float]:
        """Chunks of trajectories, only to drive a progress bar."""
        from tqdm import tqdm

        nb = a.X0.shape[0]
        nchunks = min(nb, 20)
        most = 0
        tk = tc = 0.0
        with tqdm(total=nb, unit="traj", file=sys.stderr, leave=False) as bar:
            for c in range(nchunks):
                lo, hi = nb * c // nchunks, nb * (c + 1) // nchunks
                part = a._replace(workers=n_workers(hi - lo) if hi - lo > 1 else 1)
                m, dk, dc = self._call(part, lo, hi, cpu_time)
                most = max(most, m)
                tk += dk
                tc += dc
                bar.update(hi - lo)
        return most, tk, tc


def _run_one(one: tuple[tuple[int, int], tuple[int, int], int, KernelCall, F64, Header, int],
             X0: F64, u0_nodes: F64) -> PackedTrajectories | None:
    """:meth:`Prepared.run` of one trajectory on plant 0 (``one``: :attr:`Prepared._one`),
    the common case written out (a short run's overhead: :func:`simulate` calls it directly
    on its last-call path); None when X0 and u0 are not of one trajectory's shapes."""
    xs, us, size, kern, cst, head, maxsw = one
    if X0.shape != xs or u0_nodes.shape != us:
        return None
    # the checks of as_input inline, then the one output array, the compiled call, the result
    if not (X0.dtype is F64_DTYPE and X0.flags.num & INPUT_FLAGS == INPUT_FLAGS):
        X0 = as_input(X0, np.float64)
    if not (u0_nodes.dtype is F64_DTYPE and u0_nodes.flags.num & INPUT_FLAGS == INPUT_FLAGS):
        u0_nodes = as_input(u0_nodes, np.float64)
    out = np.empty(size)
    entry = kern.entry or kern
    w0 = perf_counter()
    most = entry(cst, X0, u0_nodes, out, maxsw)
    return packed_trajectories(head, out, 1, most, perf_counter() - w0)


class _Args(NamedTuple):
    """A run's arrays as the kernels take them (:mod:`certify.simulate.packed`)."""

    X0: F64
    U0: F64
    plant_of: I64
    workers: int
    out: F64


def _grid(scheme: Scheme, law: Law, fps: Sequence[FloatPlant], N: int,
          dt: float | None) -> tuple[float, float]:
    """(dx, the time step), after the scheme's own checks."""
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
        return dx, dx
    if dt is None or not (0 < dt <= dx * (1 + 1e-12)):
        raise ValueError("Lax-Friedrichs needs 0 < dt <= dx (CFL)")
    return dx, dt


def prepare(fps: Sequence[FloatPlant], law: Law, *, N: int, horizon: float,
            constants: Sequence[SwitchingConstants | None] | None = None,
            mu0: Sequence[float] = (), tau: Sequence[float] = (),
            event_rhs: Sequence[float] = (), mu: float | None = None,
            scheme: Scheme = Scheme.CHARACTERISTICS, dt: float | None = None,
            samples: int = 2000, want_w: bool = True,
            signals: Signal = NO_SIGNALS) -> Prepared:
    """The initial-data-independent part of :func:`simulate` (same arguments).

    Memoised for a few plants (campaigns call it again and again with the same arguments): the
    result is immutable and its arrays read-only."""
    if len(fps) != 1 and (len({fp.n for fp in fps}) != 1 or len({fp.D for fp in fps}) != 1):
        raise ValueError("one batch holds plants of the same n and D")
    cs = tuple(constants) if constants is not None else (None,) * len(fps)
    req = _PrepareRequest(law, N, float(horizon), cs, tuple(mu0), tuple(tau), tuple(event_rhs),
                          mu, scheme, dt, samples, want_w,
                          signals if type(signals) is Signal else Signal(signals))
    if len(fps) > 4:
        return _prepare(tuple(fps), req)
    keys = tuple([(plant_key(fp), fp.M, fp.step, fp.paper_floor, fp.layer) for fp in fps])
    return _prepare_memo(keys, req)


@dataclass(frozen=True)
class _Key:
    """Hashable stand-in for a FloatPlant in the memo of :func:`prepare`."""

    key: tuple[PlantKey, float, float, bool, float]

    def plant(self) -> FloatPlant:
        (Ab, n, Bb, Kb, D), M, step, pf, layer = self.key
        return FloatPlant(A=np.frombuffer(Ab).reshape(n, n), B=np.frombuffer(Bb),
                          K=np.frombuffer(Kb), D=D, M=M, step=step, paper_floor=pf,
                          layer=layer)


class _PrepareRequest(NamedTuple):
    """Everything :func:`prepare` needs besides the plants (hashable: the memo's key; a named
    tuple, whose construction and hashing cost a fraction of a frozen dataclass's)."""

    law: Law
    N: int
    horizon: float
    cs: tuple[SwitchingConstants | None, ...]
    mu0: tuple[float, ...]
    tau: tuple[float, ...]
    event_rhs: tuple[float, ...]
    mu: float | None
    scheme: Scheme
    dt: float | None
    samples: int
    want_w: bool
    signals: Signal


@lru_cache(maxsize=32)
def _prepare_memo(keys: tuple[tuple[PlantKey, float, float, bool, float], ...],
                  req: _PrepareRequest) -> Prepared:
    return _prepare(tuple(_Key(k).plant() for k in keys), req)


def _record_grid(steps: int, samples: int, step_dt: float) -> tuple[int, F64]:
    """(n_rec, the recorded times): samples r = 0..n_rec at the grid steps (r steps) // n_rec
    (:func:`certify.simulate.recording.rec_step`), at most ``samples`` + 1 of them, the final
    time included.  Uniform, every e steps, when some e in [ceil(steps / samples), twice that]
    divides the step count (the smallest such e: the grid of earlier versions); otherwise
    (a prime step count, say) spaced ceil(steps / samples) steps apart or one step less,
    where the divisor search used to end at e = steps: the two end points only."""
    every = max(1, math.ceil(steps / samples))
    e = every
    while e <= 2 * every and steps % e:
        e += 1
    if e <= 2 * every:  # uniform: t_r = r (e dt), as always
        t = np.arange(steps // e + 1, dtype=np.float64) * (e * step_dt)
        t.setflags(write=False)
        return steps // e, t
    n_rec = -(-steps // every)  # ceil(steps / every)
    r = np.arange(n_rec + 1, dtype=np.int64)
    t = ((r * steps) // n_rec).astype(np.float64) * step_dt
    t.setflags(write=False)
    return n_rec, t


def _prepare(fps: tuple[FloatPlant, ...], req: _PrepareRequest) -> Prepared:
    law, N, horizon, cs, mu, scheme = req.law, req.N, req.horizon, req.cs, req.mu, req.scheme
    samples, signals = req.samples, req.signals
    dt = req.dt
    dx, step_dt = _grid(scheme, law, fps, N, dt)
    steps = int(round(horizon / step_dt))
    n_rec, t = _record_grid(steps, samples, step_dt)
    qpar, zpar = _params(fps, cs, law, mu, req.mu0, req.tau, req.event_rhs)
    m = _stack(fps, N, None if scheme is not Scheme.LAX_FRIEDRICHS else step_dt,
               cubic=scheme is Scheme.CHARACTERISTICS4)
    qpar.setflags(write=False)
    zpar.setflags(write=False)
    mats = Mats(Phi=m["Phi"], Gam0=m["Gam0"], Gam1=m["Gam1"], E=m["E"], G=m["G"], B=m["B"],
                K=m["K"], KeAD=m["KeAD"], Gam4=m["Gam4"], kG=m["kG"], short=_short_weights(N),
                qpar=qpar, zpar=zpar)
    maxsw = 8
    if law in (Law.SWITCHED_STATE, Law.SWITCHED_INPUT):
        maxsw += int(max(horizon / zpar[p, 3] + horizon / zpar[p, 5] for p in range(len(fps))))
        # (T = inf, no zoom in, adds nothing)
    flags = int(signals) | (W_DIRECT if req.want_w else 0)
    plan = Plan(law=int(law), steps=steps, n_rec=n_rec, dx=dx, dt=step_dt, flags=flags)
    return Prepared(law=law, scheme=scheme, N=N, n=fps[0].n, n_plants=len(fps), plan=plan,
                    mats=mats, samples_recorded=n_rec + 1, maxsw=maxsw, t=t, constants=cs[0],
                    mu_fixed=mu, signals=signals)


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
             progress: bool = False, signals: Signal = NO_SIGNALS) -> Trajectories:
    """Simulate ``len(X0)`` trajectories for ``horizon`` time units.

    ``u0_nodes[b]`` are u0 at x_i = i D/N, i = 0..N.  Characteristics: dt = dx = D/N (second
    order; ``Scheme.CHARACTERISTICS4``: fourth order, unquantized law).  Lax-Friedrichs: dx =
    D/N and ``dt`` (<= dx, CFL) given.  ``samples`` bounds the number of recorded times; the
    maxima and the event use every grid time.  ``want_w``: ||w||_inf from the whole buffer at
    the recorded times (``w_sup``).  ``signals``: the optional recorded signals
    (:class:`Signal`; fields ``x_norm``, ``u_sup``, ``w_inf``, ``saturated``).  ``progress``: a
    tqdm bar on stderr over chunks of trajectories (a single trajectory is one compiled call
    of a few ms).
    """
    # the last single-plant call first (certify.simulate.recent.LastCall: the same plant
    # object holding the same numbers, the same law member and equal settings), then the
    # identity-keyed memo of a few
    settings = (N, horizon, scheme, dt, samples, want_w, signals, mu,
                None if constants is None else tuple(constants), tuple(mu0), tuple(tau),
                tuple(event_rhs))
    law1, fp1, settings1, A1, B1, K1, pr = _LAST.entry
    if law is law1 and pr is not None and len(fps) == 1:
        fp = fps[0]
        if (fp is fp1 and settings == settings1 and fp.A.tobytes() == A1
                and fp.B.tobytes() == B1 and fp.K.tobytes() == K1):
            if plant_of is None:
                tr = _run_one(pr._one, X0, u0_nodes)
                if tr is not None:
                    return tr
            return pr.run(X0, u0_nodes, plant_of, progress)
    # law and scheme are enum members (singletons; an enum's hash is a Python-level call),
    # the plants and constants are kept alive by the entry
    cids = None if constants is None else tuple(map(id, constants))
    key = (id(law), N, horizon, id(scheme), dt, samples, want_w, int(signals), mu,
           tuple(map(id, fps)), cids, tuple(mu0), tuple(tau), tuple(event_rhs))
    pr = _RECENT.get(key, fps)
    if pr is None:
        _check_arguments(fps, law, constants, mu0, tau, event_rhs)
        pr = prepare(fps, law, N=N, horizon=horizon, constants=constants, mu0=mu0, tau=tau,
                     event_rhs=event_rhs, mu=mu, scheme=scheme, dt=dt, samples=samples,
                     want_w=want_w, signals=signals)
        if len(fps) <= 4:
            _RECENT.put(key, fps, (law, scheme, tuple(constants or ())), pr)
    if len(fps) == 1:
        _LAST.put(law, fps[0], settings, pr)
    return pr.run(X0, u0_nodes, plant_of, progress)


_RECENT: IdentityMemo[Prepared] = IdentityMemo(8)
_LAST: LastCall[Prepared] = LastCall()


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
