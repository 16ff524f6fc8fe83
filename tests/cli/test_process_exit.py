"""``certify`` ends without the interpreter's teardown only when the teardown has nothing to do:
outputs complete, atexit handlers and tracers honoured (certify/cli/process_exit.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "examples" / "paper_theorem1_holds.json")
FAILS = str(ROOT / "examples" / "small_gain_fails.json")

#: runs ``entry()`` as the console script does; os._exit is wrapped to say it was taken
_PROBE = """
import os, sys
real_exit = os._exit
def marked_exit(code):
    sys.stderr.write("FAST-EXIT\\n"); sys.stderr.flush()
    real_exit(code)
os._exit = marked_exit
{setup}
from certify.cli.main import entry
entry()
"""


def _run(setup: str, *argv: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-c", _PROBE.format(setup=setup), *argv],
                          capture_output=True, text=True, cwd=ROOT, env=env, check=False,
                          timeout=300)


@pytest.mark.parametrize("path, code", [(PAPER, 0), (FAILS, 1)])
def test_fast_exit_keeps_the_output_and_the_exit_code(path: str, code: int) -> None:
    proc = _run("", "check", path, "--format", "json")
    assert proc.returncode == code, proc.stderr
    assert "FAST-EXIT" in proc.stderr
    cert = json.loads(proc.stdout)  # complete: flushed before the exit
    assert cert["verdict"] == ("certified" if code == 0 else "not-certified")


def test_an_atexit_handler_gets_the_normal_exit() -> None:
    setup = "import atexit\natexit.register(lambda: sys.stderr.write('ATEXIT-RAN\\n'))"
    proc = _run(setup, "check", PAPER, "--format", "json")
    assert proc.returncode == 0, proc.stderr
    assert "ATEXIT-RAN" in proc.stderr and "FAST-EXIT" not in proc.stderr
    assert json.loads(proc.stdout)["verdict"] == "certified"


def test_a_profiler_gets_the_normal_exit() -> None:
    setup = "sys.setprofile(lambda *a: None)"
    proc = _run(setup, "--help")
    assert proc.returncode == 0 and "FAST-EXIT" not in proc.stderr
    assert "usage: certify" in proc.stdout


def test_a_usage_error_exits_2_by_the_fast_path() -> None:
    proc = _run("", "check", "--format", "nope", PAPER)
    assert proc.returncode == 2 and "FAST-EXIT" in proc.stderr
    assert proc.stderr.count("certify:") == 1
