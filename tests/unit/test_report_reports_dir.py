"""reports/ is not stale: regenerating each example's report gives the committed text.

Regenerate with ``make reports`` (Markdown, LaTeX and PDF for every file in examples/).  The
PDFs are not byte-compared; the library-versions line is masked (environment, not content).
"""

from __future__ import annotations

import argparse
import os

import pytest

from certify.check import DEFAULT_PREC_CAP
from certify.cli.report_cmd import command_line
from certify.report.assemble import ReportRequest, assemble
from certify.report.render import Format
from tests.reference.report_examples import EXAMPLES, ROOT, mask_versions

#: The examples ``make reports`` also simulates (Makefile: SIMULATED_REPORTS).
SIMULATED = ("paper_theorem1_holds", "input_theorem2_holds")


def _args(stem: str, fmt: str) -> argparse.Namespace:
    """The options ``make reports`` passes."""
    return argparse.Namespace(file=f"examples/{stem}.json", format=fmt, fragment=False,
                              pdf=fmt == "tex", simulate=stem in SIMULATED, campaign=None,
                              max_prec=None, out=f"reports/{stem}")


@pytest.mark.parametrize("fmt", ["md", "tex"])
@pytest.mark.parametrize("stem", EXAMPLES)
def test_committed_report_is_current(stem: str, fmt: str, monkeypatch: pytest.MonkeyPatch
                                     ) -> None:
    monkeypatch.chdir(ROOT)
    args = _args(stem, fmt)
    files = assemble(ReportRequest(args.file, Format.MD if fmt == "md" else Format.TEX,
                                   DEFAULT_PREC_CAP, command_line(args), args.simulate))
    committed = ROOT / "reports" / stem / files.document_name
    assert committed.exists(), f"{committed} missing: run make reports"
    assert mask_versions(files.document) == mask_versions(committed.read_text()), (
        f"reports/{stem}/{files.document_name} is stale: run make reports")
    if fmt == "tex":
        assert (ROOT / "reports" / stem / "report.pdf").exists()
    cert = (ROOT / "reports" / stem / "certificate.json").read_text()
    assert cert == files.certificate, f"reports/{stem}/certificate.json is stale"


def test_makefile_simulates_the_same_examples() -> None:
    make = (ROOT / "Makefile").read_text()
    assert f"SIMULATED_REPORTS := {' '.join(SIMULATED)}" in make


def test_every_example_has_a_report() -> None:
    dirs = {d for d in os.listdir(ROOT / "reports") if (ROOT / "reports" / d / "report.md")
            .exists()}
    assert dirs == set(EXAMPLES)
