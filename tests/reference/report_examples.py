"""The bundled examples' reports rendered in-process (shared by the report tests)."""

from __future__ import annotations

import functools
import os
import re
from pathlib import Path

from certify.advice import advice_is_due
from certify.api.check import with_advice
from certify.certificate.writer import to_json
from certify.check import run_check
from certify.report.build import make_report
from certify.report.render import Format, render
from certify.result import CheckResult
from certify.spec.reader import read_plant

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(p.stem for p in (ROOT / "examples").glob("*.json"))


def mask_versions(text: str) -> str:
    """Replace the library versions (environment, not content) by a placeholder."""
    text = re.sub(r"(?m)^(\| libraries \| ).*( \|)$", r"\1versions\2", text)
    return re.sub(r"(?m)^(libraries & ).*( \\\\)$", r"\1versions\2", text)


@functools.cache
def check_result(stem: str) -> CheckResult:
    cwd = os.getcwd()
    os.chdir(ROOT)  # the plant's source name is part of the report: "examples/<stem>.json"
    try:
        return run_check(read_plant(f"examples/{stem}.json"))
    finally:
        os.chdir(cwd)


@functools.cache
def advised_result(stem: str) -> CheckResult:
    """The result ``certify report`` renders: with the advice when it is due."""
    r = check_result(stem)
    return with_advice(r) if advice_is_due(r) else r


def rendered(stem: str, fmt: Format) -> str:
    r = advised_result(stem)
    report = make_report(r, to_json(r), f"certify report examples/{stem}.json")
    return mask_versions(render(report, fmt))
