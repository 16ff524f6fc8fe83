"""The validation's simulations: the switched law with the check's constants, every grid time
recorded, at the step dt and (error estimate) at dt/2."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from certify.laws.registry import Law
from certify.result import CheckResult
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import float_plant, sample_u0
from certify.simulate.from_plant import switched_law_for
from certify.simulate.run import Trajectories, simulate
from certify.spec.plant import AUTO, Plant, QuantMode
from certify.validate.series import Series, series_of

__all__ = ["switching_constants", "Run", "run_switched", "auto_horizon"]

F64 = npt.NDArray[np.float64]


def switching_constants(result: CheckResult) -> tuple[SwitchingConstants | None, str]:
    """The simulator's constants from ``result`` (mid values, as ``certify simulate`` uses).

    A meaningless Omega or T (Omega < 1 not proved) gives T = inf: mu is held after t0, so a
    plant the theorem does not cover is still simulated.  None (and the reason) when Mbar,
    Mbar1, |A|, M3 or Delta_P is meaningless: then the law itself cannot be formed."""
    vals: dict[str, float] = {}
    for name in ("Mbar", "Mbar1", "Omega", "T", "norm_A", "M3", "Delta_P"):
        e = result.constants.get(name)
        if e is None or e.mid is None:
            if name in ("Omega", "T"):
                vals[name] = 1.0 if name == "Omega" else math.inf
                continue
            return None, f"the switched law needs {name}, meaningless here " \
                         f"({e.reason if e is not None else 'not computed'})"
        vals[name] = float(e.mid)
    if not vals["Omega"] < 1.0 or not vals["T"] > 0:
        vals["T"] = math.inf
    return SwitchingConstants(Mbar=vals["Mbar"], Mbar1=vals["Mbar1"], Omega=vals["Omega"],
                              T=vals["T"], norm_A=vals["norm_A"], M3=vals["M3"],
                              M=float(result.plant.quantizer.M), Delta=vals["Delta_P"],
                              source="theorem"), ""


def auto_horizon(result: CheckResult, k: int, t0_bound: float | None, fallback: float
                 ) -> tuple[float, str]:
    """t0_bound + k T (the bound on t0, then k zoom-in intervals); the plant file's horizon
    when T is meaningless."""
    T = result.constants.get("T")
    if T is None or T.mid is None or t0_bound is None or not math.isfinite(T.mid):
        return fallback, "auto horizon: T or the t0 bound is meaningless; the plant file's " \
                         "simulation.horizon is used"
    return t0_bound + k * float(T.mid), f"auto horizon: t0_bound + {k} T"


@dataclass(frozen=True)
class Run:
    trajectory: Trajectories
    series: Series


def run_switched(plant: Plant, sc: SwitchingConstants, N: int, horizon: float,
                 tau: float | None = None) -> Run:
    """One run of the switched law with N cells (dt = D/N), every grid time recorded.
    ``tau``: the dwell time of the zoom out, the check's (``CheckResult.params["tau"]``, the
    resolved value of ``"tau": "auto"``); None: the plant file's, which must be a number."""
    if tau is None:
        if plant.design.tau == AUTO:
            raise ValueError('tau = "auto": pass the check\'s resolved tau')
        tau = float(plant.design.tau)
    fp = float_plant(plant)
    law: Law = switched_law_for(plant)
    x = np.linspace(0.0, fp.D, N + 1)
    u0 = sample_u0(plant, x)
    X0 = np.array([[float(v) for v in plant.initial.X0]])
    steps = int(round(horizon / (fp.D / N)))
    tr = simulate([fp], law, N=N, horizon=horizon, X0=X0, u0_nodes=u0[None, :],
                  constants=[sc], mu0=[float(plant.design.mu0)],
                  tau=[tau], event_rhs=[sc.event_rhs(plant.quantizer.mode)],
                  samples=steps + 1, want_w=True)
    return Run(tr, series_of(tr, fp, u0, plant.quantizer.mode is QuantMode.INPUT))
