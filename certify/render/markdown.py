"""Markdown report of ``certify check``: the report of :mod:`certify.report` (check only).

Kept as the entry point ``certify check --format md`` and ``--out`` (``report.md``) call; the
content, escaping and layout are those of ``certify report`` (docs/reports.md).
"""

from __future__ import annotations

import shlex

from certify.result import CheckResult

__all__ = ["render_markdown"]


def render_markdown(r: CheckResult) -> str:
    from certify.certificate.writer import to_json
    from certify.report.build import make_report
    from certify.report.render import Format, render

    command = shlex.join(["certify", "check", r.plant.source])
    return render(make_report(r, to_json(r), command), Format.MD)
