"""The report's simulation section: closed-loop figures of the switched law (float estimate).

Uses the theorem's switching constants when certify can compute them, else the plant file's
``simulation.overrides`` (the paper's printed values), and says which.
"""

from __future__ import annotations

from certify.errors import CertifyError
from certify.report.escape import Trusted
from certify.report.model import Figure, Section
from certify.result import CheckResult

__all__ = ["simulation_section", "validation_section", "FIGURE_KINDS"]

_NORM_BOUNDS_CAPTION = Trusted(
    r"The norm $|X(t)|+\|u(t)\|_\infty$ (log scale) against the printed bound "
    r"$\gamma N_0^{p} e^{(\ln\Omega/T)t}$ and the corrected bound (erratum E4), with "
    r"$\mu(t) M \overline{M}$, $t_0$ and the zoom-in switches (certify validate's figure).")
_CLAIM_HEADER = ("claim", "paper", "status", "max lhs/rhs", "at t", "error estimate", "reason")
_CLAIM_WIDTHS = ("2.8cm", "2.4cm", "1.3cm", "1.5cm", "1.0cm", "1.5cm", "3.4cm")

#: (file stem, kind, caption) of the simulation figures, in report order.
FIGURE_KINDS = (
    ("fig-norm", "norm", Trusted(
        r"The norm $|X(t)|+\|u(t)\|_\infty$ (log scale) with the switching signal "
        r"$\mu(t) M \overline{M}$; $t_0$ and the switches of $\mu$ marked.")),
    ("fig-mu", "mu", Trusted(
        r"The zoom variable $\mu(t)$ (log scale): zoom out until $t_0$, then zoom in.")),
    ("fig-states", "states", Trusted(
        r"The states $X_i(t)$ and the input $U(t) = u(D, t)$ (symlog when they grow by "
        r"decades).")),
)


def _g(v: float | None) -> str:
    return "—" if v is None else f"{v:.4g}"


def validation_section(r: CheckResult, vector: bool) -> tuple[Section, dict[str, bytes]]:
    """``certify validate``'s claims table and figures; the plain simulation section when the
    validation has no trajectory (the theorem's constants are not available)."""
    from certify.figures.norm_bounds import norm_bounds_figure
    from certify.figures.trajectory import figure_bytes
    from certify.validate import validate_plant

    vr = validate_plant(r.plant, r)
    rows = tuple((c.id, c.paper_ref, c.status.value, _g(c.max_ratio), _g(c.worst_t),
                  _g(c.error_estimate), c.reason) for c in vr.claims)
    tr, curves = vr.trajectory, vr.curves
    if tr is None or curves is None:
        sec, figs = simulation_section(r, vector)
        return Section(sec.title, (*sec.lead, "Claims of certify validate (no trajectory of "
                                   "the theorem's law):"), _CLAIM_HEADER,
                       tuple(Trusted(w) for w in _CLAIM_WIDTHS), rows, sec.figures), figs
    ext = "pdf" if vector else "png"
    figs = {f"fig-norm-bounds.{ext}": norm_bounds_figure(curves, r.theorem, "",
                                                         "pdf" if vector else "png")}
    figures = [Figure(Trusted("fig-norm-bounds"), _NORM_BOUNDS_CAPTION)]
    for stem, kind, cap in FIGURE_KINDS[1:]:
        figs[f"{stem}.{ext}"] = figure_bytes(kind, tr, vector)
        figures.append(Figure(Trusted(stem), cap))
    lead = (f"Float simulation (an estimate, not a proof) of the switched law with the "
            f"theorem's constants over t in [0, {vr.horizon:g}], dt = {vr.dt:g}; each claim of "
            f"the theorem and its lemmas is evaluated along the trajectory (certify validate: "
            f"holds, or violated, only by more than the error estimate, within-error "
            f"otherwise; {vr.error_source}).", *(f"Note: {n}." for n in vr.notes))
    return Section("Simulation and validation", lead, _CLAIM_HEADER,
                   tuple(Trusted(w) for w in _CLAIM_WIDTHS), rows, tuple(figures)), figs


def simulation_section(r: CheckResult, vector: bool) -> tuple[Section, dict[str, bytes]]:
    from certify.figures.trajectory import figure_bytes
    from certify.simulate.constants import SwitchingConstants, from_overrides, from_theorem
    from certify.simulate.discretize import float_plant
    from certify.simulate.from_plant import simulate_plant, switched_law_for
    from certify.simulate.run import summarize

    plant = r.plant
    source = "the theorem's constants (mid values of certify's enclosures)"
    constants: SwitchingConstants | None = None
    try:
        constants = from_theorem(plant)
    except CertifyError as exc:
        why = str(exc)
        if plant.simulation.overrides:
            try:
                constants = from_overrides(plant, float_plant(plant))
                source = ("the plant file's simulation.overrides (as printed), because the "
                          f"theorem's constants are not available: {why}")
            except CertifyError as exc2:
                why = f"{why}; {exc2}"
        if constants is None:
            return Section("Simulation", (f"No simulation: {why}.",)), {}
    tr = simulate_plant(plant, switched_law_for(plant), constants=constants)
    s = summarize(tr)
    lead = (
        f"Float simulation (an estimate, not a proof) of the switched law over t in [0, "
        f"{s.horizon:g}] with dt = {s.dt:g}, using {source}.",
        f"Event time t0 = {'never' if s.t0 is None else f'{s.t0:.6g}'}; {len(s.switch_times)} "
        f"switches of mu; max norm {s.norm_max:.6g}; final norm {s.norm_final:.6g}; "
        f"{'converged' if s.converged else 'not converged'} (heuristic reading).",
    )
    line = constants.M * constants.Mbar
    ext = "pdf" if vector else "png"
    figs = {f"{stem}.{ext}": figure_bytes(kind, tr, vector, 0, line)
            for stem, kind, _ in FIGURE_KINDS}
    return Section("Simulation", lead, figures=tuple(
        Figure(Trusted(stem), cap) for stem, _, cap in FIGURE_KINDS)), figs
