"""Simulate one plant file: initial data, design (mu0, tau) and constants from the Plant."""

from __future__ import annotations

import numpy as np

from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import float_plant, sample_u0
from certify.simulate.run import Scheme, Trajectories, simulate
from certify.spec.plant import Plant, QuantMode

__all__ = ["simulate_plant", "switched_law_for"]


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
    """
    fp = float_plant(plant)
    dt_file = float(plant.simulation.dt)
    if N is None:
        ratio = 2.0 if scheme is Scheme.LAX_FRIEDRICHS else 1.0
        N = max(2, int(round(fp.D / (ratio * dt_file))))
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
