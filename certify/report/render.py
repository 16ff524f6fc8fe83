"""Fill the report templates (jinja2, package data under ``templates/``) for Markdown or LaTeX.

Every ``{{ value }}`` that is not :class:`~certify.report.escape.Trusted` is escaped for the
output format by the environment's ``finalize`` hook; the filters that emit math or numbers
accept only certify-generated values, so user text can reach the output only as text.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from typing import Any

import jinja2

from certify.report.escape import Trusted, md_code, md_prose, md_text, tex_text
from certify.report.model import Report
from certify.report.numbers import Decimal, Interval, Rational

__all__ = ["Format", "render"]


class Format(enum.Enum):
    MD = "md"
    TEX = "tex"  # standalone document
    FRAGMENT = "fragment"  # LaTeX section and tables to \input, no preamble


_Number = Interval | Rational | Decimal


def _trusted(s: object, what: str) -> Trusted:
    if not isinstance(s, Trusted):
        raise TypeError(f"{what} accepts only certify-generated source, got {type(s).__name__}")
    return s


def _finalize(escape: Callable[[str], Trusted],
              number: Callable[[_Number], Trusted]) -> Callable[[Any], str]:
    def fin(v: Any) -> str:
        if v is None:
            return ""
        if isinstance(v, Trusted):
            return v
        if isinstance(v, Interval | Rational | Decimal):
            return number(v)
        if isinstance(v, bool | int):
            return str(v)
        if isinstance(v, str):
            return escape(v)
        raise TypeError(f"a template printed a {type(v).__name__}; format it first")
    return fin


def _md_math(s: object) -> Trusted:
    # GitHub splits table cells at '|' before it sees math: use \vert / \Vert.
    src = _trusted(s, "math").replace(r"\|", r"\Vert ").replace("|", r"\vert ")
    return Trusted(f"${src}$")


def _md_display(s: object) -> Trusted:
    return Trusted("```math\n" + _trusted(s, "display math") + "\n```")


def _tex_math(s: object) -> Trusted:
    return Trusted(f"${_trusted(s, 'math')}$")


def _tex_display(s: object) -> Trusted:
    return Trusted(r"\[" + _trusted(s, "display math") + r"\]")


def _md_num(x: _Number) -> Trusted:
    return Trusted(x.md)


def _tex_num(x: _Number) -> Trusted:
    return Trusted(f"${x.tex}$")


def _prose(escape: Callable[[str], Trusted]) -> Callable[[str], Trusted]:
    """Paragraph text: escaped unless certify generated it (Trusted, e.g. a caption with math:
    ``$...$`` is the same in GitHub Markdown and LaTeX)."""
    def prose(s: str) -> Trusted:
        return s if isinstance(s, Trusted) else escape(s)
    return prose


def _tex_code(s: str) -> Trusted:
    return Trusted(r"\texttt{" + tex_text(s) + "}")


def _env(fmt: Format) -> jinja2.Environment:
    # HTML autoescaping does not apply (Markdown, LaTeX): finalize escapes for the format.
    common: dict[str, Any] = {
        "loader": jinja2.PackageLoader("certify.report", "templates"), "trim_blocks": True,
        "lstrip_blocks": True, "keep_trailing_newline": True, "autoescape": False,
        "undefined": jinja2.StrictUndefined}
    if fmt is Format.MD:
        env = jinja2.Environment(finalize=_finalize(md_text, _md_num), **common)  # noqa: S701
        env.filters.update(m=_md_math, dm=_md_display, num=_md_num, code=md_code,
                           prose=_prose(md_prose))
        return env
    env = jinja2.Environment(  # noqa: S701 - LaTeX: finalize escapes every value
        finalize=_finalize(tex_text, _tex_num), block_start_string="<%", block_end_string="%>",
        variable_start_string="<<", variable_end_string=">>", comment_start_string="<#",
        comment_end_string="#>", **common)
    env.filters.update(m=_tex_math, dm=_tex_display, num=_tex_num, code=_tex_code,
                       prose=_prose(tex_text))
    return env


_TEMPLATE = {Format.MD: "report.md.j2", Format.TEX: "report.tex.j2",
             Format.FRAGMENT: "fragment.tex.j2"}


def render(report: Report, fmt: Format) -> str:
    """The report as Markdown, a standalone LaTeX document, or a LaTeX fragment."""
    tmpl = _env(fmt).get_template(_TEMPLATE[fmt])
    return tmpl.render(r=report, figure_ext=Trusted("png" if fmt is Format.MD else "pdf"))
