"""The reports' Practicality and Advice sections: each note with its id, numbers and what to
change; the levers' float estimates, labelled so and ranked; everything escaped."""

from __future__ import annotations

import dataclasses
import re
import shutil
from pathlib import Path

import pytest

from certify.certificate.writer import to_json
from certify.design_help.note import PracticalNote
from certify.report.build import make_report
from certify.report.render import Format, render
from tests.reference.report_examples import advised_result, check_result, rendered

ROOT = Path(__file__).resolve().parents[2]


def _section(text: str, head: str) -> str:
    m = re.search(rf"(?ms)^## {head}\n(.*?)(?=^## )", text)
    assert m is not None, head
    return m.group(1)


def test_motor_markdown_has_every_note_with_numbers_and_a_change() -> None:
    md = rendered("dc_motor_lqr", Format.MD)
    prac = _section(md, "Practicality")
    assert "Float estimates, not proofs; they never change the verdict." in prac
    for note in advised_result("dc_motor_lqr").practical:
        assert f"- `{note.id}`: " in prac
        for name in note.numbers:
            assert f"`{name}` = " in prac, (note.id, name)
    assert prac.count("What to change: ") == 3
    assert "`T` = 600.1" in prac and "`decay_time` = 1135" in prac


def test_motor_markdown_advice_ranked_and_labelled() -> None:
    md = rendered("dc_motor_lqr", Format.MD)
    adv = _section(md, "Advice")
    assert "estimated in floats (not proofs)" in adv and "ranked by effect" in adv
    items = re.findall(r"(?m)^(\d+)\. (.*)$", adv)
    assert [int(i) for i, _ in items] == list(range(1, len(items) + 1))
    texts = [t for _, t in items]
    assert any(t.startswith("K: the LQR gain K = [") and "gives rate -" in t for t in texts)
    assert any(t.startswith("tau (auto) = 0.2533: gamma is 1e-6.6 x") for t in texts)
    rates = [float(m.group(1)) for t in texts if (m := re.search(r"gives rate -([0-9.e+-]+)/s", t))]
    assert rates == sorted(rates, reverse=True)  # best first


def test_no_advice_section_without_advice() -> None:
    r = check_result("dc_motor_lqr")  # run_check alone: no advice computed
    assert not r.advice
    md = render(make_report(r, to_json(r), "x"), Format.MD)
    assert "## Practicality" in md and "## Advice" not in md


@pytest.mark.parametrize("fmt", [Format.MD, Format.TEX])
def test_note_and_advice_text_is_escaped(fmt: Format) -> None:
    evil = r"\input{/etc/passwd} $x$ `rm` | <b>"
    r = dataclasses.replace(advised_result("dc_motor_lqr"),
                            practical=(PracticalNote("slow_decay", evil + "; change: " + evil,
                                                     {"x_y": 1.5}),),
                            advice=("estimate: " + evil,))
    text = render(make_report(r, to_json(r), "x"), fmt)
    if fmt is Format.TEX:
        assert r"\input{/etc/passwd}" not in text
        assert r"\textbackslash{}input\{/etc/passwd\} \$x\$" in text
        assert r"\texttt{x\_y} = 1.5" in text
    else:
        # Markdown: a backslash before a letter is text; math, code and HTML are escaped
        assert r"\input{/etc/passwd} \$x\$ \`rm\` | \<b>" in text
        assert "$x$" not in text.replace(r"\$x\$", "")


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed (CI "
                    "installs it; test_report_compile.py compiles every example's report)")
def test_motor_latex_with_sections_compiles(tmp_path: Path) -> None:
    from certify.report.pdf import compile_pdf

    tex = rendered("dc_motor_lqr", Format.TEX)
    assert r"\subsection*{Practicality}" in tex and r"\subsection*{Advice}" in tex
    exe = shutil.which("pdflatex")
    assert exe is not None
    res = compile_pdf(tex, {}, exe)
    assert res.pdf is not None and res.pdf.startswith(b"%PDF"), res.message


def test_report_command_no_advice(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                  monkeypatch: pytest.MonkeyPatch) -> None:
    from certify.cli.main import main

    monkeypatch.chdir(ROOT)
    assert main(["report", "examples/small_gain_fails.json", "--format", "md"]) == 0
    assert "## Advice" in capsys.readouterr().out
    assert main(["report", "examples/small_gain_fails.json", "--format", "md",
                 "--no-advice"]) == 0
    out = capsys.readouterr().out
    assert "## Advice" not in out and "--no-advice" in out  # the footer quotes the command
