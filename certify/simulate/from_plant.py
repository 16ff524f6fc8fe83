"""Simulate one plant file: initial data, design (mu0, tau) and constants from the Plant.

The file-driven grid: N = round(D / dt) cells for the characteristics schemes (round(D / (2 dt))
for Lax-Friedrichs).  The second-order characteristics scheme is unstable at N = 2, 3
(docs/simulation.md: relative error 4.8e13 / 3.1e3), so a command that simulates a plant file
refuses a grid of fewer than :data:`MIN_CELLS` cells (:func:`file_cells`, an input error naming
``/simulation/dt``); the low-level :func:`certify.simulate.run.prepare` / ``simulate`` still
accept N >= 2 (the benches measure those grids).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from certify.errors import SpecError
from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import float_plant, sample_u0
from certify.simulate.run import Scheme, Trajectories, simulate
from certify.spec.jsonload import show
from certify.spec.plant import Plant, QuantMode

__all__ = ["simulate_plant", "switched_law_for", "MIN_CELLS", "grid_cells", "min_cells",
           "too_few_cells", "coarse_grid", "file_cells"]

#: fewest cells a plant-file simulation accepts with a characteristics scheme (orders 2 and 4)
MIN_CELLS = 4


def grid_cells(D: float, dt: float, scheme: Scheme = Scheme.CHARACTERISTICS) -> int:
    """N = round(D / dt) (characteristics, dx = dt) or round(D / (2 dt)) (Lax-Friedrichs), >= 2."""
    ratio = 2.0 if scheme is Scheme.LAX_FRIEDRICHS else 1.0
    return max(2, int(round(D / (ratio * dt))))


def min_cells(scheme: Scheme) -> int:
    """:data:`MIN_CELLS` for the characteristics schemes; 2 for Lax-Friedrichs (stable under
    its CFL condition dt <= dx at any N)."""
    return 2 if scheme is Scheme.LAX_FRIEDRICHS else MIN_CELLS


def too_few_cells(N: int, scheme: Scheme) -> str | None:
    """None when a given grid of N cells is accepted with ``scheme``, else what is expected
    (for a message naming the option that gave N)."""
    need = min_cells(scheme)
    if need <= N:
        return None
    return (f"at least {need} cells with the {scheme.value} scheme (the second-order one is "
            f"unstable below {MIN_CELLS})")


def coarse_grid(D: float, N: int, scheme: Scheme) -> str | None:
    """None when N cells are accepted, else what is expected of the time step (for a message).

    N = round(D / dt) >= 4 holds exactly when D / dt >= 3.5 (round half to even: 3.5 -> 4).
    """
    need = min_cells(scheme)
    if need <= N:
        return None
    return (f"a time step of at most D/3.5 = {D / 3.5:.6g} (N = round(D/dt) = {N} cells; the "
            f"characteristics schemes need at least {MIN_CELLS}: the second-order one is "
            "unstable below)")


def _dt_shown(plant: Plant) -> str:
    doc = plant.document
    sim = doc.get("simulation") if isinstance(doc, Mapping) else None
    if isinstance(sim, Mapping) and "dt" in sim:
        return show(sim["dt"])
    return str(plant.simulation.dt)


def file_cells(plant: Plant, scheme: Scheme = Scheme.CHARACTERISTICS) -> int:
    """N from the plant file's simulation.dt (:func:`grid_cells`); a SpecError naming
    ``/simulation/dt`` (exit 2 in the CLI) when it gives fewer than :func:`min_cells`."""
    D = float(plant.D)
    N = grid_cells(D, float(plant.simulation.dt), scheme)
    why = coarse_grid(D, N, scheme)
    if why is not None:
        raise SpecError(plant.source, "/simulation/dt", _dt_shown(plant), why)
    return N


def switched_law_for(plant: Plant) -> Law:
    """Theorem 1 law for state quantization, Theorem 2 law for input quantization."""
    if plant.quantizer.mode is QuantMode.STATE:
        return Law.SWITCHED_STATE
    return Law.SWITCHED_INPUT


def simulate_plant(plant: Plant, law: Law, *, constants: SwitchingConstants | None = None,
                   mu: float | None = None, N: int | None = None,
                   scheme: Scheme = Scheme.CHARACTERISTICS, horizon: float | None = None,
                   tau: float | None = None, samples: int = 2000,
                   want_w: bool = True) -> Trajectories:
    """One trajectory from the plant file's X0, u0, mu0, tau, horizon and dt.

    Characteristics (orders 2 and 4): N defaults to round(D / dt) (dx = dt).  Lax-Friedrichs:
    dt is the file's dt and N defaults to round(D / (2 dt)) (the paper's dt = 0.01, dx = 0.02).
    The default N is :func:`file_cells` (SpecError on a grid that is too coarse); a given N is
    taken as it is.
    """
    fp = float_plant(plant)
    dt_file = float(plant.simulation.dt)
    if N is None:
        N = file_cells(plant, scheme)
    x = np.linspace(0.0, fp.D, N + 1)
    u0 = sample_u0(plant, x)[None, :]
    X0 = np.array([[float(v) for v in plant.initial.X0]])
    H = float(plant.simulation.horizon) if horizon is None else horizon
    tau_v = float(plant.design.tau) if tau is None else tau
    rhs = constants.event_rhs(plant.quantizer.mode) if constants is not None else 0.0
    return simulate([fp], law, N=N, horizon=H, X0=X0, u0_nodes=u0,
                    constants=[constants], mu0=[float(plant.design.mu0)], tau=[tau_v],
                    event_rhs=[rhs], mu=mu, scheme=scheme,
                    dt=dt_file if scheme is Scheme.LAX_FRIEDRICHS else None,
                    samples=samples, want_w=want_w)
