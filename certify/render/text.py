"""The default human output of ``certify check``: hypotheses table, constants, bound, verdict."""

from __future__ import annotations

from fractions import Fraction

from certify.numeric.balls import decimal_down, decimal_up
from certify.numeric.truth import Truth
from certify.render.escape import text_safe
from certify.result import Basis, CheckResult, Enclosure

__all__ = ["render_text", "fmt_interval", "fmt_q", "MARK"]

MARK = {Truth.TRUE: "✓", Truth.FALSE: "✗", Truth.UNKNOWN: "?"}


def fmt_q(q: Fraction) -> str:
    """An exact rational, short: integers and small fractions as such, else a decimal."""
    if q.denominator == 1 or (len(str(q.numerator)) + len(str(q.denominator)) <= 12):
        return str(q)
    return f"{decimal_down(q, 12)}..."


def fmt_interval(lo: Fraction | None, hi: Fraction | None, digits: int = 10) -> str:
    if lo is None or hi is None:
        return "—"
    a, b = decimal_down(lo, digits), decimal_up(hi, digits)
    return a if a == b else f"[{a}, {b}]"


def _const_line(c: Enclosure) -> str:
    if not c.meaningful:
        return f"  {c.name:<18} — meaningless: {c.reason}"
    val = f"{c.mid:.10g}" if c.mid is not None else "?"
    return f"  {c.name:<18} {val:<18} {fmt_interval(c.lower, c.upper):<48} {c.paper_ref}"


def render_text(r: CheckResult) -> str:
    p = r.plant
    q = p.quantizer
    mode = "state quantization" if r.theorem == 1 else "input quantization"
    lines = [
        f"certify check {text_safe(p.source)}: {text_safe(p.name)}",
        f"Theorem {r.theorem} ({mode}); n = {p.n}, D = {fmt_q(p.D)}",
        "",
        "Parameters (exact):",
    ]
    for k, v in r.params.items():
        src = r.param_sources.get(k, "")
        lines.append(f"  {k:<8} = {fmt_q(v):<24} ({src})")
    dp = r.constants.get("Delta_P")
    lines.append(f"  quantizer: {q.type.value}, floor {q.floor.value}; Delta_P (P1-P3 constant "
                 f"of the pair) = {dp.mid:.10g}" if dp is not None and dp.mid is not None else "")
    lines += ["", "Hypotheses:"]
    for c in r.checks:
        how = {Basis.EXACT: "exact", Basis.BALL: "ball", Basis.ASSUMED: "assumed",
               Basis.SKIPPED: "skipped"}[c.basis]
        margin = fmt_interval(c.margin_lower, c.margin_upper, 6)
        margin = f"margin {margin}" if margin != "—" else ""
        lines.append(f"  {MARK[c.verdict]} {c.id:<16} {how:<8} {margin:<34} {c.paper_ref}")
        lines.append(f"      {c.detail}")
    lines += ["", f"Constants (rigorous enclosures; decided at {r.precision_bits} bits):"]
    for e in r.constants.values():
        lines.append(_const_line(e))
    g, pc, rate = r.constants.get("gamma"), r.constants.get("p"), r.constants.get("rate")
    n0, bc = r.constants.get("norm_initial"), r.constants.get("bound_coefficient")
    lines.append("")
    lines.append(f"Bound (Theorem {r.theorem}): |X(t)| + ||u(t)||_inf <= gamma "
                 "(|X0| + ||u0||_inf)^p e^{(ln Omega / T) t}")
    if g is not None and g.meaningful and pc is not None and rate is not None and n0 is not None:
        lines.append(f"  gamma = {g.mid:.6g}, p = {pc.mid:.6g}, ln(Omega)/T = {rate.mid:.6g}, "
                     f"|X0| + ||u0|| = {n0.mid:.6g}")
        if bc is not None and bc.meaningful:
            lines.append(f"  for this initial condition: |X(t)| + ||u(t)|| <= {bc.mid:.6g} "
                         f"e^{{{rate.mid:.6g} t}} (corrected bound, proofs/errata.md)")
    else:
        why = g.reason if g is not None else "not computed"
        lines.append(f"  not available: {why}")
    lines += ["", f"Verdict: {r.verdict.value.upper()} — {r.reason}"]
    for n in r.notes:
        lines.append(f"  note: {n}")
    if r.suggestions:
        lines.append("What would make it pass:")
        lines += [f"  - {s}" for s in r.suggestions]
    return "\n".join(x for x in lines) + "\n"
