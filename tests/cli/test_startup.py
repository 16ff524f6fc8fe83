"""Start-up: ``certify --help`` and ``certify check`` import only what they use.

Each case runs in a fresh interpreter (sys.modules of this test process is full of everything)
and prints the heavy modules that got imported.  Speed itself is measured by bench/check.py.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "examples" / "paper_theorem1_holds.json")
HEAVY = ("scipy", "numba", "matplotlib", "sympy", "mpmath", "tqdm")

_PROBE = """
import contextlib, io, json, sys
from certify.cli.main import main
with contextlib.redirect_stdout(io.StringIO()):
    try:
        rc = main(sys.argv[1:])
    except SystemExit as exc:  # argparse's --help
        rc = exc.code
print(json.dumps({"rc": rc, "modules": sorted(sys.modules)}))
"""


def _modules(*argv: str, dotted: bool = False) -> tuple[int, set[str]]:
    """Exit code and the top-level modules imported (``dotted``: every module)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-c", _PROBE, *argv], capture_output=True, text=True,
                          cwd=ROOT, env=env, check=False, timeout=300)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    mods = set(out["modules"])
    return out["rc"], mods if dotted else {m for m in mods if "." not in m}


@pytest.mark.parametrize("argv", [["--help"], ["check", "--help"], ["verify", "--help"],
                                  ["simulate", "--help"]])
def test_help_loads_no_numerics(argv: list[str]) -> None:
    rc, mods = _modules(*argv)
    assert rc == 0
    assert not mods & {"numpy", "flint", *HEAVY}, mods & {"numpy", "flint", *HEAVY}


@pytest.mark.parametrize("fmt", ["text", "json", "md"])
def test_check_loads_no_scipy_numba_matplotlib(fmt: str) -> None:
    rc, mods = _modules("check", PAPER, "--format", fmt)
    assert rc == 0  # certified, so the whole check path (exp_bound's Lyapunov tail included) ran
    assert "numpy" in mods and "flint" in mods  # the probe does see what is imported
    assert not mods & set(HEAVY), mods & set(HEAVY)


#: the lever advice and the design search: never on the certificate's path
ADVICE = ("certify.advice", "certify.design_help.levers", "certify.design_help.floats",
          "certify.design_help.gains", "certify.tuning.search", "certify.api.simulate")
#: cheap to do without, costly to import (importlib.metadata ~20 ms; numpy imports platform)
SLOW_STDLIB = ("importlib.metadata", "secrets")


@pytest.mark.parametrize("argv", [["--format", "json"], ["--format", "md"], ["--no-advice"]])
def test_check_of_a_stated_design_loads_no_advice(argv: list[str]) -> None:
    rc, mods = _modules("check", PAPER, *argv, dotted=True)
    assert rc == 0 and "certify.check" in mods
    assert not mods & {*ADVICE, *SLOW_STDLIB}, mods & {*ADVICE, *SLOW_STDLIB}
    if "json" in argv:  # the certificate alone: no renderer
        assert not mods & {"certify.render.markdown"}


#: what the certificate's path does without (each a few ms): dataclass code generation (records
#: are certify.record.Record), OpenSSL's hashlib (certify.spec.digest), shutil with bz2 and
#: lzma (argparse's terminal width), numpy.typing (annotations only)
LAZY_ON_JSON = ("dataclasses", "hashlib", "_hashlib", "shutil", "bz2", "lzma", "numpy.typing")


def test_check_json_loads_no_dataclasses_hashlib_shutil() -> None:
    rc, mods = _modules("check", PAPER, "--format", "json", dotted=True)
    assert rc == 0 and "certify.record" in mods
    assert not mods & set(LAZY_ON_JSON), mods & set(LAZY_ON_JSON)


def test_check_json_of_an_auto_design_loads_only_the_search() -> None:
    """"auto" parameters need the design search (a float estimate), not the lever advice."""
    rc, mods = _modules("check", str(ROOT / "examples" / "dc_motor_lqr.json"), "--format",
                        "json", dotted=True)
    assert rc in (0, 1, 3) and "certify.tuning.search" in mods
    assert not mods & {"certify.advice", "certify.design_help.levers", *SLOW_STDLIB}


def test_help_loads_nothing_it_does_not_print() -> None:
    """``certify --help`` imports every command's parser module: those keep what only their
    ``run`` needs (subprocess, xml, fractions, dataclasses ...) out of their top level."""
    rc, mods = _modules("--help", dotted=True)
    assert rc == 0
    lazy = {"subprocess", "tempfile", "xml.etree.ElementTree", "shlex", "fractions", "decimal",
            "dataclasses", "inspect", "pathlib", *SLOW_STDLIB, "certify.spec.numbers"}
    # pathlib: the editable install's finder imports it in site, before certify runs
    assert not mods & lazy - {"pathlib"}, mods & lazy


def test_check_default_precision_cap_is_the_library_one() -> None:
    from certify.check import DEFAULT_PREC_CAP
    from certify.cli import check_cmd

    assert check_cmd.DEFAULT_PREC_CAP == DEFAULT_PREC_CAP


def test_simulate_scheme_choices_are_the_schemes() -> None:
    from certify.cli import simulate_cmd
    from certify.simulate.run import Scheme

    assert tuple(s.value for s in Scheme) == simulate_cmd._SCHEMES
    assert simulate_cmd._SCHEMES[0] == Scheme.CHARACTERISTICS.value  # the default


def test_tune_and_sweep_choices_are_the_library_ones() -> None:
    from certify.cli import sweep_cmd, tune_cmd
    from certify.tuning.problem import Objective
    from certify.tuning.sweep import ALIASES

    assert tuple(o.value for o in Objective) == tune_cmd._OBJECTIVES
    assert tuple(ALIASES) == sweep_cmd._ALIASES


def test_every_command_has_a_light_help() -> None:
    from certify.cli.main import _COMMANDS

    for name in _COMMANDS:
        rc, mods = _modules(name, "--help")
        assert rc == 0, name
        assert not mods & {"numpy", "flint", *HEAVY}, (name, mods & {"numpy", "flint", *HEAVY})


@pytest.mark.parametrize("columns", [50, 200])
def test_help_is_as_wide_as_columns_says(columns: int, monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    """argparse's width rule (``$COLUMNS``, else the terminal, else 80) without shutil."""
    from certify.cli.main import main

    monkeypatch.setenv("COLUMNS", str(columns))
    assert main(["check", "--help"]) == 0
    widest = max(len(line) for line in capsys.readouterr().out.splitlines())
    assert widest <= columns - 2
    assert (widest > 80) == (columns > 80)  # the long help lines do use a wide terminal
