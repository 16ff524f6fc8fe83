"""The default human output of ``certify check``: hypotheses table, constants, bound, verdict."""

from __future__ import annotations

from fractions import Fraction

from certify.numeric.balls import decimal_down, decimal_up
from certify.numeric.truth import Truth
from certify.render.escape import text_safe
from certify.result import Basis, CheckResult, Enclosure

__all__ = ["render_text", "fmt_interval", "fmt_q", "exact_decimal", "MARK"]

MARK = {Truth.TRUE: "✓", Truth.FALSE: "✗", Truth.UNKNOWN: "?"}


def exact_decimal(q: Fraction) -> str | None:
    """The exact decimal of ``q`` when it has one (denominator 2^a 5^b), shortest form
    (``2.5e-16``, ``0.01``, ``1e+399``), else None."""
    d, a, b = q.denominator, 0, 0
    while d % 2 == 0:
        d, a = d // 2, a + 1
    while d % 5 == 0:
        d, b = d // 5, b + 1
    if d != 1:
        return None
    k = max(a, b)
    m = abs(q.numerator) * (q.denominator and (10**k // q.denominator))
    e = -k
    if m == 0:
        return "0"
    while m % 10 == 0:
        m, e = m // 10, e + 1
    digits = str(m)
    sign = "-" if q < 0 else ""
    adjusted = len(digits) - 1 + e
    if -6 <= adjusted < 16:
        if e >= 0:
            return sign + digits + "0" * e
        point = len(digits) + e
        if point > 0:
            return f"{sign}{digits[:point]}.{digits[point:]}"
        return f"{sign}0.{'0' * -point}{digits}"
    mant = digits[0] + (f".{digits[1:]}" if len(digits) > 1 else "")
    return f"{sign}{mant}e{adjusted:+d}"


def fmt_q(q: Fraction, exact: bool = False) -> str:
    """A rational for display: an integer or a short fraction as such, a terminating decimal
    exactly; otherwise the full rational when ``exact`` (a user's value), else 12 digits
    followed by "..." (a computed value; the certificate has it exactly)."""
    if q.denominator == 1 and abs(q.numerator) < 10**16:
        return str(q)
    dec = exact_decimal(q)
    short = len(str(q.numerator)) + len(str(q.denominator)) <= 12
    if dec is not None and (len(dec) <= len(str(q)) or not short):
        return dec
    if short or exact:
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
        lines.append(f"  {k:<8} = {fmt_q(v, exact=src == 'user'):<24} ({src})")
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
    if r.practical:
        lines += ["", "Practicality (float estimates; they never change the verdict):"]
        lines += [f"  - [{n.id}] {n.message}" for n in r.practical]
    if r.suggestions:
        lines += ["", "What would make it pass:"]
        lines += [f"  - {s}" for s in r.suggestions]
    if r.advice:
        lines += ["", "Advice on each lever (float estimates, ranked by effect):"]
        lines += [f"  - {s}" for s in r.advice]
    return "\n".join(x for x in lines) + "\n"
