"""``certify.simulate(plant, ...)``: the closed loop of a plant (float estimate, not a proof).

Shared by the API and ``certify simulate``: the law by name, the theorem's switching constants
and resolved tau from one check, the horizon that shows the theorem
(:mod:`certify.design_help.horizon`), and plain warnings (a horizon before the first zoom-in,
a quantizer step below binary64 resolution).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from certify.api.plant import as_spec_plant
from certify.spec.plant import AUTO, Plant

if TYPE_CHECKING:  # the simulator (numba) is imported when a simulation runs
    from certify.simulate.run import Scheme

__all__ = ["SimulationRun", "SimOptions", "simulate", "run_simulation", "LAW_NAMES"]

LAW_NAMES = ("switched", "fixed", "nominal", "unquantized")


@dataclass(frozen=True)
class SimOptions:
    """What to simulate; None means "from the plant (and its check)"."""

    law: str = "switched"
    mu: float | None = None
    horizon: float | None = None
    tau: float | None = None
    scheme: str = "characteristics"
    N: int | None = None
    as_printed: bool = False


@dataclass(frozen=True)
class SimulationRun:
    """The summary (as ``certify simulate --format json`` prints it), the trajectories
    (:class:`certify.simulate.run.Trajectories`), the switching constants used and the
    messages (horizon choice, warnings) the command prints on stderr."""

    summary: dict[str, Any]
    trajectories: Any
    constants: Any
    messages: tuple[str, ...]


def _positive(name: str, v: Any) -> float | None:
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TypeError(f"simulate: {name} must be a number, not {type(v).__name__}")
    if not (v > 0 and math.isfinite(v)):
        raise ValueError(f"{name} = {v}: must be a positive number")
    return float(v)


def _validate(o: SimOptions) -> None:
    if not isinstance(o.law, str) or o.law not in LAW_NAMES:
        raise TypeError(f"simulate: law must be one of {', '.join(LAW_NAMES)} (a str), not "
                        f"{o.law!r}")
    for name in ("mu", "horizon", "tau"):
        _positive(name, getattr(o, name))
    if o.N is not None and (isinstance(o.N, bool) or not isinstance(o.N, int) or o.N < 2):
        raise ValueError(f"N = {o.N}: needs an int of at least 2 cells")
    if o.law in ("fixed", "nominal") and o.mu is None:
        raise ValueError(f"law {o.law} needs mu > 0 (got None)")
    if o.mu is not None and o.law not in ("fixed", "nominal"):
        raise ValueError("mu applies only to law fixed / nominal")


def _cells(plant: Plant, N: int | None, scheme: Scheme) -> int:
    """The grid: a given N of at least ``min_cells(scheme)`` (ValueError otherwise), else the
    file's (:func:`certify.simulate.from_plant.file_cells`, SpecError naming simulation.dt)."""
    from certify.simulate.from_plant import file_cells, too_few_cells

    if N is None:
        return file_cells(plant, scheme)
    why = too_few_cells(N, scheme)
    if why is not None:
        raise ValueError(f"N = {N}: {why}")
    return N


def run_simulation(plant: Plant, o: SimOptions) -> SimulationRun:
    """Simulate ``plant`` (validated) with options ``o``; ValueError / CertifyError on misuse."""
    from certify.design_help.horizon import choose_horizon, step_warning
    from certify.design_help.notes import stated_horizon_of
    from certify.laws.registry import Law
    from certify.simulate.from_plant import simulate_plant, switched_law_for
    from certify.simulate.output import summary_dict
    from certify.simulate.run import Scheme, summarize
    from certify.spec.limits import MAX_SIMULATION_STEPS

    _validate(o)
    scheme = Scheme(o.scheme)
    N = _cells(plant, o.N, scheme)  # before any numerics: a grid too coarse is an input error
    law = (switched_law_for(plant) if o.law == "switched" else
           Law.FIXED if o.law in ("fixed", "nominal") else Law.UNQUANTIZED)
    switched = law in (Law.SWITCHED_STATE, Law.SWITCHED_INPUT)
    result = None
    if switched and not o.as_printed or (plant.design.tau == AUTO and o.tau is None):
        from certify.check import run_check

        result = run_check(plant)
    constants = None
    if switched:
        from certify.simulate.constants import from_overrides, from_theorem
        from certify.simulate.discretize import float_plant

        constants = (from_overrides(plant, float_plant(plant)) if o.as_printed
                     else from_theorem(plant, result=result))
    tau = o.tau if o.tau is not None else (
        float(result.params["tau"]) if result is not None else float(plant.design.tau))
    if o.N is not None:
        step = (float(plant.D) / o.N if scheme is not Scheme.LAX_FRIEDRICHS
                else float(plant.simulation.dt))
    else:
        step = float(plant.simulation.dt)
    t0b = T = None
    if switched and constants is not None:
        T = constants.T
        if result is not None:
            c = result.constants.get("t0_bound")
            t0b = c.mid if c is not None and c.meaningful else None
        else:
            t0b = 0.0
    hc = choose_horizon(o.horizon, stated_horizon_of(plant), t0b, T, step)
    if hc.horizon / step > MAX_SIMULATION_STEPS:
        raise ValueError(f"horizon / dt = {hc.horizon / step:.3g}: at most "
                         f"{MAX_SIMULATION_STEPS} time steps (shorten the horizon or coarsen N)")
    if (scheme is Scheme.LAX_FRIEDRICHS and o.N is not None
            and float(plant.simulation.dt) > float(plant.D) / o.N):
        raise ValueError(f"N = {o.N}: Lax-Friedrichs needs dt <= dx = D/N (CFL)")
    msgs = list(hc.messages)
    warn = step_warning(plant) if law is not Law.UNQUANTIZED else None
    if warn is not None:
        msgs.append(warn)
    tr = simulate_plant(plant, law, constants=constants, mu=o.mu, N=N, scheme=scheme,
                        horizon=hc.horizon, tau=tau)
    name = {Law.SWITCHED_STATE: "switched-state", Law.SWITCHED_INPUT: "switched-input",
            Law.FIXED: "fixed", Law.UNQUANTIZED: "unquantized"}[law]
    d = summary_dict(summarize(tr, 0, name), tr, {
        "plant": plant.name, "plant_sha256": plant.sha256, "tau": tau,
        "horizon_source": hc.source, "notes": list(msgs)})
    return SimulationRun(d, tr, constants, tuple(msgs))


def simulate(plant: Any, *, law: str = "switched", mu: float | None = None,
             horizon: float | None = None, tau: float | None = None,
             scheme: str = "characteristics", N: int | None = None,
             as_printed: bool = False) -> SimulationRun:
    """Simulate the closed loop of ``plant`` (a float estimate; it proves nothing).

    Parameters
    ----------
    plant : str, os.PathLike, dict or certify.Plant
    law : {"switched", "fixed", "nominal", "unquantized"}
        "switched": Theorem 1 or 2's law (by the quantizer's mode), with the theorem's constants.
    mu : float, the fixed zoom of law "fixed" / "nominal"
    horizon : float, optional
        Default: the plant file's, else t0_bound + 3 T (several zoom-ins), capped.
    tau : float, optional; default the design's (``"auto"``: the check's choice)
    scheme, N : the transport scheme and its number of cells

    Returns
    -------
    SimulationRun
        ``summary`` (dict: ``converged``, ``switch_times``, ``norm_final``, ...),
        ``trajectories``, ``constants``, ``messages``.

    Examples
    --------
    >>> import certify
    >>> run = certify.simulate("examples/paper_theorem1_holds.json", law="unquantized",
    ...                        horizon=5.0)
    >>> run.summary["law"], run.summary["converged"]
    ('unquantized', True)
    """
    spec = as_spec_plant(plant, "simulate")
    return run_simulation(spec, SimOptions(law=law, mu=mu, horizon=horizon, tau=tau,
                                           scheme=scheme, N=N, as_printed=as_printed))
