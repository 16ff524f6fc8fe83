"""Snapshot tests: the Markdown, LaTeX and fragment reports of every bundled example.

Regenerate after an intended change (then review the diff)::

    CERTIFY_UPDATE_SNAPSHOTS=1 .venv/bin/python -m pytest tests/unit/test_report_snapshots.py

The library-versions line of the footer is masked: it describes the environment, not the
report's content.
"""

from __future__ import annotations

import os
import re

import pytest

from certify.report.render import Format
from tests.reference.report_examples import EXAMPLES, ROOT, rendered

SNAP = ROOT / "tests" / "snapshots"
EXT = {Format.MD: "md", Format.TEX: "tex", Format.FRAGMENT: "fragment.tex"}


@pytest.mark.parametrize("fmt", list(EXT), ids=[f.value for f in EXT])
@pytest.mark.parametrize("stem", EXAMPLES)
def test_snapshot(stem: str, fmt: Format) -> None:
    text = rendered(stem, fmt)
    path = SNAP / f"report_{stem}.{EXT[fmt]}"
    if os.environ.get("CERTIFY_UPDATE_SNAPSHOTS") == "1":
        path.write_text(text, encoding="utf-8")
    assert path.exists(), f"no snapshot {path.name}: run with CERTIFY_UPDATE_SNAPSHOTS=1"
    assert text == path.read_text(encoding="utf-8"), (
        f"{path.name} differs: review, then regenerate with CERTIFY_UPDATE_SNAPSHOTS=1")


def test_render_is_deterministic() -> None:
    assert rendered(EXAMPLES[0], Format.TEX) == rendered(EXAMPLES[0], Format.TEX)


def test_report_content_in_order() -> None:
    text = rendered("paper_as_printed", Format.MD)
    heads = [h for h in re.findall(r"(?m)^## (.*)$", text)]
    assert heads == ["Plant and quantizer", "Parameters", "Hypotheses of Theorem 1",
                     "Constants", "The bound", "Stated vs computed", "Notes", "Advice",
                     "Errata that apply", "Reproducibility"]
    assert r"\begin{bmatrix} -1 & 1 \\ 0 & 1 \end{bmatrix}" in text
    # numbers read as written (no backslash before '.', '-', '_' inside words)
    assert "[16.12949693, 16.12949694]" in text and "\\." not in text
    # Mbar depends on the auto epsilon, nu (docs/advice.md: the search prefers a short T)
    assert "| $\\overline{M}$ | 0.6 | [0.0002910631763, 0.0002910631764] | ✗ disagrees |" in text
    assert "**E1**" in text and "**E11**" not in text


def test_certified_report_writes_the_bound_with_numbers() -> None:
    text = rendered("input_theorem2_holds", Format.MD)
    assert "**Verdict: certified** — every hypothesis of Theorem 2 is proved" in text
    assert r"|X(t)|+\|u(t)\|_\infty \le 2.97912\times 10^{16}\, e^{-0.227367\, t}" in text
    assert "Chosen by `auto`:" in text


def test_math_filters_refuse_untrusted_text() -> None:
    """A plain str reaching a math slot (e.g. user text by mistake) is an error, not output."""
    import dataclasses

    from certify.certificate.writer import to_json
    from certify.report.build import make_report
    from certify.report.render import render
    from tests.reference.report_examples import check_result

    r = check_result("paper_as_printed")
    report = make_report(r, to_json(r), "certify report x")
    p0 = dataclasses.replace(report.parameters[0], symbol="\\input{/etc/passwd}")
    bad = dataclasses.replace(report, parameters=(p0, *report.parameters[1:]))
    for fmt in (Format.MD, Format.TEX):
        with pytest.raises(TypeError, match="certify-generated"):
            render(bad, fmt)


def test_every_registered_constant_has_a_latex_symbol() -> None:
    from certify.constants.registry import CONSTANTS
    from certify.report.symbols import CONSTANTS as SYMBOLS

    assert [c.name for c in CONSTANTS if c.name not in SYMBOLS] == []
