"""Float model of a plant and the exact one-step matrices of the characteristics scheme.

Everything here is an *estimate* (IEEE doubles) for simulation; nothing is decided from it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import numpy.typing as npt

from certify.errors import SpecError
from certify.numeric.float_expm import estimate_expm
from certify.spec.plant import Floor, Plant, U0Constant, U0Expression, U0Samples

__all__ = ["FloatPlant", "float_plant", "Steps", "exact_steps", "cubic_steps",
           "PlantKey", "plant_key", "steps_for_key", "cubic_for_key",
           "sample_u0", "estimate_norm2", "estimate_expm"]

F64 = npt.NDArray[np.float64]


@dataclass(frozen=True)
class FloatPlant:
    """A, B, K, D and the quantizer of a plant file as doubles (for simulation only)."""

    A: F64
    B: F64
    K: F64
    D: float
    M: float
    step: float  # the step Delta of eq. quantizer_simus (not the P1 constant Delta_P)
    paper_floor: bool
    layer: float

    @property
    def n(self) -> int:
        return int(self.A.shape[0])


def float_plant(plant: Plant) -> FloatPlant:
    q = plant.quantizer
    return FloatPlant(
        A=np.array([[float(v) for v in row] for row in plant.A], dtype=np.float64),
        B=np.array([float(v) for v in plant.B], dtype=np.float64),
        K=np.array([float(v) for v in plant.K], dtype=np.float64),
        D=float(plant.D), M=float(q.M), step=float(q.Delta),
        paper_floor=q.floor is Floor.PAPER,
        layer=float(q.layer) if q.layer is not None else 0.0)


def estimate_norm2(A: F64) -> float:
    """Induced 2-norm (largest singular value), float estimate."""
    return float(np.linalg.norm(A, 2))


@dataclass(frozen=True)
class Steps:
    """One step of length h: X+ = Phi X + Gam0 u(0,t) + Gam1 u(0,t+h) (u linear in between);
    E = e^{A h}; G[i] = e^{A(D - i h)} B for i = 0..N; KeAD = K e^{AD}."""

    Phi: F64
    Gam0: F64
    Gam1: F64
    E: F64
    G: F64
    KeAD: F64


def exact_steps(fp: FloatPlant, N: int, h: float | None = None) -> Steps:
    """Exact ODE step for a piecewise-linear input via the augmented matrix exponential.

    With tau = s/h in [0, 1], (X, v, w)' = (h A X + h B v, w, 0) and v(0) = u_a, w = u_b - u_a
    gives X(h) = e^{Ah} X + P_v u_a + P_w (u_b - u_a).  ``h`` defaults to dx = D/N.
    """
    n = fp.n
    dx = fp.D / N
    if h is None:
        h = dx
    Maug = np.zeros((n + 2, n + 2))
    Maug[:n, :n] = fp.A * h
    Maug[:n, n] = fp.B * h
    Maug[n, n + 1] = 1.0
    Ex = estimate_expm(Maug)
    Phi = Ex[:n, :n].copy()
    Pv = Ex[:n, n].copy()
    Pw = Ex[:n, n + 1].copy()
    E = estimate_expm(fp.A * dx)
    # G[N - m] = e^{A m dx} B, m = 0..N, by doubling: rows m in [L, 2L) are e^{A L dx} times
    # rows [0, L); log2(N) matrix exponentials, each row through at most log2(N) products
    rows = fp.B[None, :].copy()
    power = E  # e^{A L dx} for the current L = rows.shape[0], by repeated squaring of E
    while rows.shape[0] < N + 1:
        rows = np.vstack([rows, rows @ power.T])
        power = power @ power
    G = np.ascontiguousarray(rows[N::-1])
    KeAD = fp.K @ estimate_expm(fp.A * fp.D)
    return Steps(Phi=Phi, Gam0=Pv - Pw, Gam1=Pw, E=E, G=G, KeAD=KeAD)


PlantKey = tuple[bytes, int, bytes, bytes, float]


def plant_key(fp: FloatPlant) -> PlantKey:
    """(A, n, B, K, D) as a hashable memo key: the bytes of float64 copies (the readers
    :func:`steps_for_key`, :func:`cubic_for_key` take them back as float64, so a plant built
    from integer or float32 arrays must not hand over its own dtype's bytes)."""
    return (_f64_bytes(fp.A), fp.n, _f64_bytes(fp.B), _f64_bytes(fp.K), float(fp.D))


def _f64_bytes(a: F64) -> bytes:
    return np.ascontiguousarray(a, dtype=np.float64).tobytes()


@lru_cache(maxsize=64)
def steps_for_key(key: PlantKey, N: int, h: float | None) -> Steps:
    """:func:`exact_steps` of the plant with this :func:`plant_key` (memoised, read-only)."""
    Ab, n, Bb, Kb, D = key
    fp = FloatPlant(A=np.frombuffer(Ab).reshape(n, n), B=np.frombuffer(Bb),
                    K=np.frombuffer(Kb), D=D, M=0.0, step=0.0, paper_floor=False, layer=0.0)
    st = exact_steps(fp, N, h)
    for arr in (st.Phi, st.Gam0, st.Gam1, st.E, st.G, st.KeAD):
        arr.setflags(write=False)  # shared between calls
    return st


@lru_cache(maxsize=64)
def cubic_for_key(key: PlantKey, N: int) -> tuple[F64, F64]:
    """:func:`cubic_steps` of the plant with this :func:`plant_key` (memoised, read-only)."""
    Ab, n, Bb, Kb, D = key
    A = np.frombuffer(Ab).reshape(n, n)
    B = np.frombuffer(Bb)
    K = np.frombuffer(Kb)
    h = D / N
    # (X, v0..v3)' = (h A X + h B v0, v1, v2, v3, 0) on theta in [0, 1]: the top-right block of
    # the exponential is int_0^1 e^{hA(1-theta)} h B (1, theta, theta^2/2, theta^3/6) dtheta
    Maug = np.zeros((n + 4, n + 4))
    Maug[:n, :n] = A * h
    Maug[:n, n] = B * h
    for j in range(3):
        Maug[n + j, n + j + 1] = 1.0
    Ex = estimate_expm(Maug)
    moments = np.stack([Ex[:n, n + j] * math.factorial(j) for j in range(4)])  # (4, n)
    gam = np.empty((3, 4, n))
    for o in (-2, -1, 0):
        nodes = np.arange(o, o + 4, dtype=np.float64)
        V = np.vander(nodes, 4, increasing=True)  # V[i, j] = nodes_i^j
        C = np.linalg.inv(V).T  # Lagrange basis l_m(theta) = sum_j C[m, j] theta^j
        gam[o + 2] = C @ moments
    st = steps_for_key(key, N, None)
    kG = st.G @ K
    gam.setflags(write=False)
    kG.setflags(write=False)
    return gam, kG


def cubic_steps(fp: FloatPlant, N: int) -> tuple[F64, F64]:
    """Input weights of the fourth-order ODE step and K G_i (memoised).

    ``gam[o + 2, m]`` (o = -2, -1, 0): X+ = e^{A h} X + sum_m gam[o + 2, m] s_{a + o + m} is
    exact when u(0, t_a + theta h) is the cubic through the stream values s_{a+o} ..
    s_{a+o+3} at theta = o .. o + 3.  ``kG[i] = K e^{A(D - i h)} B``, i = 0..N."""
    return cubic_for_key(plant_key(fp), N)


def _expr_evaluator() -> Callable[[object, F64], F64] | None:
    try:
        from certify.spec import expr as expr_mod
    except ImportError:  # pragma: no cover - the module ships with the reader
        return None
    fn: Any = getattr(expr_mod, "evaluate_float", None)
    return fn if callable(fn) else None


def sample_u0(plant: Plant, x: F64) -> F64:
    """u0 at the points x in [0, D] (constant, piecewise-linear samples, or an expression)."""
    u0 = plant.initial.u0
    if isinstance(u0, U0Constant):
        return np.full(x.shape, float(u0.value))
    if isinstance(u0, U0Samples):
        xs = np.array([float(v) for v in u0.x])
        us = np.array([float(v) for v in u0.u])
        return np.asarray(np.interp(x, xs, us), dtype=np.float64)
    if isinstance(u0, U0Expression):
        ev = _expr_evaluator()
        if ev is None:
            raise SpecError(plant.source, "/initial/u0", repr(u0.text)[:60],
                            "a number or samples: this build cannot evaluate u0 expressions yet")
        vals = np.asarray(ev(u0.tree, x), dtype=np.float64)
        if vals.shape != x.shape:
            vals = np.broadcast_to(vals, x.shape).astype(np.float64)
        if not np.all(np.isfinite(vals)):
            raise SpecError(plant.source, "/initial/u0", repr(u0.text)[:60],
                            "an expression finite on [0, D]")
        return vals
    raise TypeError(type(u0))  # pragma: no cover - Plant only holds the three kinds
