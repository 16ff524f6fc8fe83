"""Markdown report of ``certify check`` (escaped user text; deterministic)."""

from __future__ import annotations

from certify.render.escape import md_safe
from certify.render.text import MARK, fmt_interval, fmt_q
from certify.result import CheckResult

__all__ = ["render_markdown"]


def render_markdown(r: CheckResult) -> str:
    p = r.plant
    lines = [
        f"# certify check: {md_safe(p.name) or md_safe(p.source)}",
        "",
        f"Theorem {r.theorem}; n = {p.n}; D = {fmt_q(p.D)}; file SHA-256 `{p.sha256}`.",
        "",
        f"**Verdict: {r.verdict.value}** — {md_safe(r.reason)}",
        "",
        "## Parameters",
        "",
        "| parameter | value | source |",
        "|---|---|---|",
    ]
    for k, v in r.params.items():
        lines.append(f"| {k} | {fmt_q(v)} | {r.param_sources.get(k, '')} |")
    lines += ["", "## Hypotheses", "", "| | check | paper | margin | detail |",
              "|---|---|---|---|---|"]
    for c in r.checks:
        lines.append(f"| {MARK[c.verdict]} | {c.id} | {md_safe(c.paper_ref)} | "
                     f"{fmt_interval(c.margin_lower, c.margin_upper, 6)} | {md_safe(c.detail)} |")
    lines += ["", f"## Constants (rigorous enclosures, decided at {r.precision_bits} bits)", "",
              "| constant | value | enclosure | paper |", "|---|---|---|---|"]
    for e in r.constants.values():
        if e.meaningful and e.mid is not None:
            lines.append(f"| {e.name} | {e.mid:.10g} | {fmt_interval(e.lower, e.upper)} | "
                         f"{md_safe(e.paper_ref)} |")
        else:
            lines.append(f"| {e.name} | — | meaningless: {md_safe(e.reason)} | "
                         f"{md_safe(e.paper_ref)} |")
    if r.notes:
        lines += ["", "## Notes", ""] + [f"- {md_safe(n)}" for n in r.notes]
    if r.practical:
        lines += ["", "## Practicality (float estimates; they never change the verdict)", ""]
        lines += [f"- `{n.id}`: {md_safe(n.message)}" for n in r.practical]
    if r.suggestions:
        lines += ["", "## What would make it pass", ""] + [f"- {md_safe(s)}" for s in r.suggestions]
    if r.advice:
        lines += ["", "## Advice on each lever (float estimates, ranked by effect)", ""]
        lines += [f"- {md_safe(s)}" for s in r.advice]
    return "\n".join(lines) + "\n"
