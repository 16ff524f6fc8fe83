"""Reproduce the paper's Figs. 2-4 (Section simulation) as printed and with the theorem's
constants, for several tau (the paper never states tau), and write a comparison page.

Everything is a float simulation (an estimate).  Used by ``certify reproduce paper``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from certify.errors import CertifyError
from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants, from_overrides, from_theorem
from certify.simulate.discretize import estimate_norm2, float_plant, sample_u0
from certify.simulate.from_plant import simulate_plant
from certify.simulate.output import figure_png, summary_dict
from certify.simulate.run import Scheme, Trajectories, simulate, summarize
from certify.spec.plant import Plant
from certify.spec.reader import parse_plant_bytes

__all__ = ["PAPER_PLANT_JSON", "paper_plant", "Figure", "reproduce", "tau_scan",
           "estimate_printed_constants"]

#: Section simulation of the paper, as printed (same content as examples/paper_as_printed.json).
PAPER_PLANT_JSON = b"""{
  "format": "certify/plant@1",
  "name": "Koudohode & Bekiaris-Liberis, Section 5, as printed",
  "A": [[-1, 1], [0, 1]],
  "B": [0, 1],
  "K": [0, -3],
  "D": 1,
  "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "2/100", "floor": "standard"},
  "design": {"lambda": 12, "sigma": 1, "M_sigma": "0.5", "epsilon": "auto", "nu": "auto",
             "mu0": 1, "tau": 1},
  "initial": {"X0": [10, 0], "u0": 10},
  "simulation": {"horizon": 20, "dt": "0.01",
                 "overrides": {"Mbar": "0.6", "Mbar1": 2, "Omega": "0.63", "T": 2}}
}
"""

TAUS = (0.1, 0.25, 0.5, 0.75, 1.0, 2.0)


def paper_plant() -> Plant:
    return parse_plant_bytes(PAPER_PLANT_JSON, "paper_as_printed.json")


@dataclass(frozen=True)
class Figure:
    key: str  # file stem
    title: str
    tr: Trajectories
    summary: dict[str, Any]
    mbar_line: float | None


def csv_text(tr: Trajectories, every: int = 1) -> str:
    n = tr.X.shape[2]
    head = ["t", *[f"X{i + 1}" for i in range(n)], "U", "mu", "norm", "w_sup"]
    rows = [",".join(head)]
    for r in range(0, tr.t.shape[0], every):
        vals = [tr.t[r], *tr.X[0, r], tr.U[0, r], tr.mu[0, r], tr.norm[0, r], tr.w_sup[0, r]]
        rows.append(",".join(f"{float(v):.9g}" for v in vals))
    return "\n".join(rows) + "\n"


def tau_scan(plant: Plant, c: SwitchingConstants, taus: np.ndarray, horizon: float = 4.0
             ) -> np.ndarray:
    """t0 for each tau (NaN: never), all taus in one batched call."""
    fp = float_plant(plant)
    N = int(round(fp.D / float(plant.simulation.dt)))
    x = np.linspace(0.0, fp.D, N + 1)
    nb = len(taus)
    u0 = np.repeat(sample_u0(plant, x)[None, :], nb, axis=0)
    X0 = np.repeat(np.array([[float(v) for v in plant.initial.X0]]), nb, axis=0)
    tr = simulate([fp] * nb, Law.SWITCHED_STATE, N=N, horizon=horizon, X0=X0, u0_nodes=u0,
                  plant_of=np.arange(nb, dtype=np.int64), constants=[c] * nb,
                  mu0=[float(plant.design.mu0)] * nb, tau=[float(t) for t in taus],
                  event_rhs=[c.event_rhs(plant.quantizer.mode)] * nb, samples=10,
                  want_w=False)
    return tr.t0


def estimate_printed_constants(plant: Plant) -> dict[str, float]:
    """Float estimates of eqs. M1, M2, M3 and Mbar1 for the plant, to compare with the printed
    M1 = 4.5, M2 = 0.2, Mbar1 = 2 (estimates only; the rigorous values are certify check's)."""
    fp = float_plant(plant)
    nK = float(np.linalg.norm(fp.K))
    nB = float(np.linalg.norm(fp.B))
    nA = estimate_norm2(fp.A)
    Acl = fp.A + np.outer(fp.B, fp.K)
    m = max(1.0, fp.D * nB)
    M1 = nK * math.exp(nA * fp.D) * m + 1.0
    M2 = 1.0 / (nK * math.exp(estimate_norm2(Acl) * fp.D) * m + 1.0)
    M3 = nK * math.exp(nA * fp.D) * (1.0 + nB * fp.D)
    return {"norm_A": nA, "M1": M1, "M2": M2, "M3": M3, "Mbar1": 1.0 + fp.D * nB,
            "Mbar_upper_M2_over_M1": M2 / M1}


def _fig(plant: Plant, key: str, title: str, law: Law, c: SwitchingConstants | None,
         mu: float | None, tau: float | None, scheme: Scheme = Scheme.CHARACTERISTICS
         ) -> Figure:
    tr = simulate_plant(plant, law, constants=c, mu=mu, tau=tau, scheme=scheme)
    name = {Law.SWITCHED_STATE: "switched-state", Law.FIXED: "fixed"}.get(law, law.name)
    extra = {"tau": tau if tau is not None else float(plant.design.tau), "figure": key}
    s = summary_dict(summarize(tr, 0, name), tr, extra)
    line = c.M * c.Mbar if c is not None else None
    return Figure(key, title, tr, s, line)


def reproduce(plant: Plant, taus: tuple[float, ...] = TAUS,
              progress: Callable[[str], None] | None = None) -> tuple[list[Figure], dict[str, Any]]:
    """All figures and the facts the comparison page states."""
    say = progress or (lambda _m: None)
    fp = float_plant(plant)
    printed = from_overrides(plant, fp)
    figs: list[Figure] = []
    for tau in taus:
        say(f"Fig. 2 as printed, tau = {tau:g}")
        figs.append(_fig(plant, f"fig2_as_printed_tau{tau:g}",
                         f"Fig. 2 as printed (Mbar=0.6, Mbar1=2, Omega=0.63, T=2), tau = {tau:g}",
                         Law.SWITCHED_STATE, printed, None, tau))
    say("Fig. 2 as printed, Lax-Friedrichs (the paper's scheme)")
    figs.append(_fig(plant, "fig2_as_printed_lax_friedrichs",
                     "Fig. 2 as printed, tau = 1, Lax-Friedrichs dt = 0.01, dx = 0.02",
                     Law.SWITCHED_STATE, printed, None, 1.0, Scheme.LAX_FRIEDRICHS))
    theorem: SwitchingConstants | None = None
    theorem_reason = ""
    try:
        theorem = from_theorem(plant, allow_no_zoom_in=True)
    except CertifyError as exc:
        theorem_reason = str(exc)
    except Exception as exc:  # noqa: BLE001 - certify check is still being built; say why
        theorem_reason = f"certify check failed: {type(exc).__name__}: {exc}"
    if theorem is not None:
        say("Fig. 2 with the theorem's constants")
        figs.append(_fig(plant, "fig2_theorem_tau1",
                         "Fig. 2 with the theorem's constants, tau = 1",
                         Law.SWITCHED_STATE, theorem, None, 1.0))
    say("Figs. 3 and 4 (fixed mu)")
    figs.append(_fig(plant, "fig3_fixed_mu0.1", "Fig. 3: nominal quantized law, fixed mu = 0.1",
                     Law.FIXED, None, 0.1, None))
    figs.append(_fig(plant, "fig4_fixed_mu100", "Fig. 4: nominal quantized law, fixed mu = 100",
                     Law.FIXED, None, 100.0, None))
    say("resolution check of the printed-constants runs that do not converge")
    resolution: dict[str, list[tuple[str, int, bool, float]]] = {}
    for f in figs:
        if f.key.startswith("fig2_as_printed_tau") and not f.summary["converged"]:
            tau = float(f.summary["tau"])
            rows = []
            for sch, N in ((Scheme.CHARACTERISTICS, 1000), (Scheme.CHARACTERISTICS, 5000),
                           (Scheme.LAX_FRIEDRICHS, None)):
                tr = simulate_plant(plant, Law.SWITCHED_STATE, constants=printed, tau=tau,
                                    N=N, scheme=sch, samples=400, want_w=False)
                sm = summarize(tr)
                rows.append((sch.value, tr.N, sm.converged, sm.norm_final))
            resolution[f"{tau:g}"] = rows
    grid = np.round(np.arange(0.05, 2.0001, 0.05), 2)
    say("tau scan")
    t0s = tau_scan(plant, printed, grid)
    facts: dict[str, Any] = {
        "printed": printed.as_dict(),
        "theorem": theorem.as_dict() if theorem is not None else None,
        "theorem_reason": theorem_reason,
        "estimates": estimate_printed_constants(plant),
        "resolution": resolution,
        "tau_scan": [(float(t), None if math.isnan(v) else float(v)) for t, v in zip(grid, t0s,
                                                                                     strict=True)],
    }
    return figs, facts


def figure_bytes(f: Figure) -> bytes:
    return figure_png(f.tr, f.title, 0, f.mbar_line)
