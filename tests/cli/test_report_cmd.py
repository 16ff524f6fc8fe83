"""certify report: formats, outputs, usage errors, hostile names and paths."""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from certify.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_as_printed.json"
HOSTILE_NAME = r"\input{/etc/passwd} ^^5cinput \write18{touch pwned} `$(rm -rf x)` <script>|*_"


def _tree(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def test_markdown_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", str(PAPER)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# certify report: Koudohode & Bekiaris-Liberis")
    assert "## Hypotheses of Theorem 1" in out


def test_out_writes_report_and_certificate_it_quotes(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r"
    assert main(["report", str(PAPER), "--format", "tex", "--out", str(out)]) == 0
    assert sorted(os.listdir(out)) == ["certificate.json", "report.tex"]
    tex = (out / "report.tex").read_text()
    sha = hashlib.sha256((out / "certificate.json").read_bytes()).hexdigest()
    assert sha in tex
    assert json.loads((out / "certificate.json").read_text())["verdict"] == "not-certified"
    assert "-{}-out" in tex and "report.tex" in capsys.readouterr().out


def test_fragment_has_no_preamble(tmp_path: Path) -> None:
    assert main(["report", str(PAPER), "--format", "tex", "--fragment", "--out",
                 str(tmp_path)]) == 0
    frag = (tmp_path / "report-fragment.tex").read_text()
    assert "\\documentclass" not in frag and "\\begin{document}" not in frag
    assert "\\section*{Theorem 1: not-certified}" in frag


@pytest.mark.parametrize("argv, needle", [
    (["--fragment"], "--fragment needs --format tex"),
    (["--pdf"], "--pdf needs --format tex"),
    (["--format", "tex", "--pdf"], "need --out DIR"),
    (["--simulate"], "need --out DIR"),
])
def test_usage_errors_exit_2_in_one_line(argv: list[str], needle: str,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", str(PAPER), *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_bad_plant_exits_2_and_writes_nothing(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    doc = json.loads(PAPER.read_text())
    doc["D"] = -1
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    assert main(["report", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "/D" in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_pdf_without_pdflatex_says_so(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    assert main(["report", str(PAPER), "--format", "tex", "--pdf", "--out",
                 str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    assert "pdflatex is not on PATH" in err and err.count("\n") == 1
    assert (tmp_path / "o" / "report.tex").exists()
    assert not (tmp_path / "o" / "report.pdf").exists()


def _hostile_plant(tmp_path: Path) -> Path:
    doc = json.loads(PAPER.read_text())
    doc["name"] = HOSTILE_NAME
    d = tmp_path / "in $(rm) `x` \\input{y} dir_*"
    d.mkdir()
    p = d / "pl|ant_^^5c.json"
    p.write_text(json.dumps(doc))
    return p


def test_hostile_names_print_as_text_in_markdown(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", str(_hostile_plant(tmp_path))]) == 0
    md = capsys.readouterr().out
    title = md.splitlines()[0]
    assert title == ("# certify report: \\input{/etc/passwd} ^^5cinput \\write18{touch pwned} "
                     "\\`\\$(rm -rf x)\\` \\<script>\\|\\*\\_")
    assert "<script>" not in md.replace("\\<script>", "")


@pytest.mark.skipif(shutil.which("pdflatex") is None or shutil.which("pdftotext") is None,
                    reason="pdflatex/pdftotext not installed (.ci/run installs them)")
def test_hostile_names_print_as_text_in_the_pdf_and_nothing_leaves_out(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    plant = _hostile_plant(tmp_path)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    before = _tree(tmp_path)
    assert main(["report", str(plant), "--format", "tex", "--pdf", "--out", "out"]) == 0
    created = _tree(tmp_path) - before
    assert created == {"work/out", "work/out/report.tex", "work/out/report.pdf",
                       "work/out/certificate.json"}
    text = subprocess.run(["pdftotext", "-layout", "out/report.pdf", "-"], check=True,
                          capture_output=True).stdout.decode()
    flat = re.sub(r"\s+", " ", text)
    assert "\\input{/etc/passwd} ^^5cinput \\write18{touch pwned}" in flat
    assert "$(rm -rf x)" in flat and "<script>|*_" in flat
    assert not (work / "pwned").exists() and not (work / "out" / "pwned").exists()


def test_simulate_adds_claims_and_figures_the_report_links(tmp_path: Path) -> None:
    out = tmp_path / "s"
    plant = ROOT / "examples" / "paper_theorem1_holds.json"
    assert main(["report", str(plant), "--simulate", "--out", str(out)]) == 0
    names = sorted(os.listdir(out))
    assert names == ["certificate.json", "fig-mu.png", "fig-norm-bounds.png", "fig-states.png",
                     "report.md"]
    md = (out / "report.md").read_text()
    assert "## Simulation and validation" in md
    for stem in ("fig-norm-bounds", "fig-mu", "fig-states"):
        assert f"]({stem}.png)" in md
    assert "| thm_bound_corrected |" in md and "| violated |" not in md


def _campaign_dir(tmp_path: Path) -> Path:
    d = tmp_path / "camp"
    (d / "plots").mkdir(parents=True)
    summary = {"format": "certify/campaign-summary@1", "cases": 3, "errors": 0,
               "verdicts": {"certified": 3}, "claims": {"lemma1_t0": {"holds": 3}},
               "findings": [], "campaign": {"seed": 0}}
    (d / "summary.json").write_text(json.dumps(summary))
    (d / "plots" / "verdicts.png").write_bytes(b"\x89PNG\r\n\x1a\nfake")
    (tmp_path / "secret.png").write_bytes(b"secret")
    os.symlink(tmp_path / "secret.png", d / "plots" / "leak.png")
    return d


def test_campaign_symlinked_plot_is_refused(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    d = _campaign_dir(tmp_path)
    assert main(["report", str(PAPER), "--campaign", str(d), "--out", str(tmp_path / "o")]) == 2
    assert "cannot read it" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_campaign_summary_and_plots(tmp_path: Path) -> None:
    d = _campaign_dir(tmp_path)
    os.unlink(d / "plots" / "leak.png")
    out = tmp_path / "o"
    assert main(["report", str(PAPER), "--campaign", str(d), "--out", str(out)]) == 0
    md = (out / "report.md").read_text()
    assert "## Campaign" in md and "| verdicts.certified | 3 |" in md
    assert "| claims.lemma1_t0.holds | 3 |" in md and "| findings | 0 entries |" in md
    assert "](campaign-1.png)" in md
    assert (out / "campaign-1.png").read_bytes().startswith(b"\x89PNG")


def test_campaign_without_summary_exits_2(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", str(PAPER), "--campaign", str(tmp_path), "--out",
                 str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "summary.json" in err and err.count("\n") == 1


def test_check_out_writes_the_report_markdown(tmp_path: Path) -> None:
    out = tmp_path / "c"
    assert main(["check", str(PAPER), "--out", str(out)]) == 1  # not certified
    md = (out / "report.md").read_text()
    sha = hashlib.sha256((out / "certificate.json").read_bytes()).hexdigest()
    assert md.startswith("# certify report: ") and sha in md
    assert "Delta\\_P" not in md and "0\\." not in md and "\\(A, B\\)" not in md
    assert "certify check" in md.split("| command |")[1]
