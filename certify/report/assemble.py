"""Run what a report needs (check; simulation and campaign when asked) and build its files."""

from __future__ import annotations

from dataclasses import dataclass

from certify.report.build import ReportFiles, make_report, report_files
from certify.report.model import Section
from certify.report.render import Format

__all__ = ["ReportRequest", "assemble"]


@dataclass(frozen=True)
class ReportRequest:
    plant_file: str
    fmt: Format
    max_prec: int
    command: str  # the command line quoted in the footer
    simulate: bool = False
    campaign_dir: str | None = None
    tune: bool = False
    advice: bool = True  # each lever's estimated effect, when due (certify.advice.advice_is_due)


def assemble(req: ReportRequest) -> ReportFiles:
    from certify.certificate.writer import to_json
    from certify.check import run_check
    from certify.spec.reader import read_plant

    plant = read_plant(req.plant_file)
    if req.simulate:  # before any numerics: a simulation grid too coarse is an input error
        from certify.simulate.from_plant import file_cells

        file_cells(plant)
    result = run_check(plant, prec_cap=req.max_prec)
    cert = to_json(result)  # the certificate never carries the advice
    if req.advice:
        from certify.api.check import with_advice

        result = with_advice(result, only_if_due=True)
    sections: list[Section] = []
    figures: dict[str, bytes] = {}
    if req.simulate:
        from certify.report.simulation import validation_section

        sec, figs = validation_section(result, vector=req.fmt is not Format.MD)
        sections.append(sec)
        figures.update(figs)
    if req.campaign_dir is not None:
        from certify.report.campaign import campaign_section

        sec, figs = campaign_section(req.campaign_dir, vector=req.fmt is not Format.MD)
        sections.append(sec)
        figures.update(figs)
    if req.tune:
        from certify.tuning.report_section import tuning_section

        sections.append(tuning_section(plant))
    report = make_report(result, cert, req.command, tuple(sections))
    return report_files(report, req.fmt, cert, figures)
