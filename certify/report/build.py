"""From a check result to the files of a report: the document, its figures, the certificate."""

from __future__ import annotations

from dataclasses import dataclass, field

import certify
from certify.check import REPORT_PREC
from certify.report.model import Report, Section, build_report
from certify.report.provenance import Provenance, library_versions
from certify.report.render import Format, render
from certify.result import CheckResult
from certify.spec.digest import sha256_hex

__all__ = ["ReportFiles", "report_files", "make_report"]


@dataclass(frozen=True)
class ReportFiles:
    """What a report writes: file name -> content (the certificate is published last)."""

    document_name: str
    document: str
    figures: dict[str, bytes] = field(default_factory=dict)
    certificate: str = ""


def make_report(result: CheckResult, certificate_json: str, command: str,
                sections: tuple[Section, ...] = ()) -> Report:
    prov = Provenance(
        certify_version=certify.__version__, libraries=library_versions(),
        precision_bits=result.precision_bits,
        report_bits=max(REPORT_PREC, result.precision_bits), plant_sha256=result.plant.sha256,
        certificate_sha256=sha256_hex(certificate_json.encode("utf-8")),
        command=command)
    return build_report(result, prov, sections)


def report_files(report: Report, fmt: Format, certificate_json: str,
                 figures: dict[str, bytes]) -> ReportFiles:
    name = "report.md" if fmt is Format.MD else (
        "report.tex" if fmt is Format.TEX else "report-fragment.tex")
    return ReportFiles(name, render(report, fmt), figures, certificate_json)
