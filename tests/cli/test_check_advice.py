"""When ``certify check`` shows advice: by default in the text format whenever the verdict is
not "certified" or a practicality note fires; ``--no-advice`` never, ``--advice`` always.
The advice modules are imported only when advice is shown: the certificate (``--format
json``), ``--format md`` and ``--no-advice`` never load them (nor scipy, which the advice loads
only when numpy's Riccati solution fails its residual test).

Module loading is probed in a fresh interpreter (this test process has everything loaded).
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from certify.cli.check_cmd import ADVICE_DUE, ADVICE_OFF, ADVICE_ON, wants_advice
from certify.cli.main import main
from certify.result import CheckResult
from tests.reference.report_examples import check_result

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "examples" / "paper_theorem1_holds.json")
SMALL_GAIN = str(ROOT / "examples" / "small_gain_fails.json")
ADVICE_MODULES = ("certify.design_help.levers", "scipy")
HEAD = "Advice on each lever (float estimates, ranked by effect):"

_PROBE = """
import contextlib, io, json, sys
from certify.cli.main import main
buf = io.StringIO()
with contextlib.redirect_stdout(buf):
    rc = main(sys.argv[1:])
print(json.dumps({"rc": rc, "out": buf.getvalue(), "modules": sorted(sys.modules)}))
"""


def _run(*argv: str) -> tuple[int, str, set[str]]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-c", _PROBE, *argv], capture_output=True, text=True,
                          cwd=ROOT, env=env, check=False, timeout=300)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    return out["rc"], out["out"], set(out["modules"])


def test_text_default_shows_advice_when_a_note_fires_and_loads_it_only_then() -> None:
    rc, out, mods = _run("check", PAPER)  # certified, with a vacuous_bound note
    assert rc == 0 and "[vacuous_bound]" in out
    assert HEAD in out and "estimate: " in out
    assert "certify.design_help.levers" in mods  # the probe does see the advice modules
    # the LQR gains come from numpy (Hamiltonian eigenvectors): scipy only as a fallback
    assert "scipy" not in mods


@pytest.mark.parametrize("argv", [["--no-advice"], ["--format", "json"], ["--format", "md"]])
def test_no_advice_json_and_md_never_load_the_advice_machinery(argv: list[str]) -> None:
    rc, out, mods = _run("check", PAPER, *argv)
    assert rc == 0
    assert "certify.design_help.suggestions" in mods  # the cheap part of every check ran
    assert not mods & set(ADVICE_MODULES), mods & set(ADVICE_MODULES)
    assert HEAD not in out and "estimate: K:" not in out


def test_not_certified_shows_advice_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", SMALL_GAIN]) == 1
    out = capsys.readouterr().out
    assert "What would make it pass:" in out and HEAD in out
    assert main(["check", SMALL_GAIN, "--no-advice"]) == 1
    assert HEAD not in capsys.readouterr().out


def test_advice_and_no_advice_are_exclusive(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", PAPER, "--advice", "--no-advice"]) == 2  # a usage error
    assert "not allowed with" in capsys.readouterr().err


def _no_notes(r: CheckResult) -> CheckResult:
    return dataclasses.replace(r, practical=())


def test_the_rule_itself() -> None:
    ok = check_result("paper_theorem1_holds")
    assert ok.verdict.value == "certified" and ok.practical
    quiet = _no_notes(ok)
    bad = _no_notes(check_result("paper_as_printed"))
    assert bad.verdict.value == "not-certified"
    # default: text only, when not certified or a note fires
    assert wants_advice(ok, "text", False, ADVICE_DUE)
    assert wants_advice(bad, "text", False, ADVICE_DUE)
    assert not wants_advice(quiet, "text", False, ADVICE_DUE)
    for fmt in ("json", "md"):
        assert not wants_advice(ok, fmt, True, ADVICE_DUE)
    # --no-advice: never; --advice: always, except for a bare certificate on stdout
    assert not any(wants_advice(ok, f, w, ADVICE_OFF) for f in ("text", "json", "md")
                   for w in (False, True))
    assert wants_advice(quiet, "text", False, ADVICE_ON)
    assert wants_advice(quiet, "md", False, ADVICE_ON)
    assert wants_advice(quiet, "json", True, ADVICE_ON)  # the --out reports get it
    assert not wants_advice(quiet, "json", False, ADVICE_ON)  # the certificate never carries it


def test_out_reports_carry_the_advice_the_text_shows(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", SMALL_GAIN, "--out", str(tmp_path / "o")]) == 1
    shown = capsys.readouterr().out
    assert HEAD in shown
    assert HEAD in (tmp_path / "o" / "report.txt").read_text(encoding="utf-8")
    md = (tmp_path / "o" / "report.md").read_text(encoding="utf-8")
    assert "## Advice" in md
    assert "estimate: " not in (tmp_path / "o" / "certificate.json").read_text(encoding="utf-8")
