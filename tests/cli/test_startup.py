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
print(json.dumps({"rc": rc, "modules": sorted(m for m in sys.modules if "." not in m)}))
"""


def _modules(*argv: str) -> tuple[int, set[str]]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-c", _PROBE, *argv], capture_output=True, text=True,
                          cwd=ROOT, env=env, check=False, timeout=300)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    return out["rc"], set(out["modules"])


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


def test_check_default_precision_cap_is_the_library_one() -> None:
    from certify.check import DEFAULT_PREC_CAP
    from certify.cli import check_cmd

    assert check_cmd.DEFAULT_PREC_CAP == DEFAULT_PREC_CAP


def test_simulate_scheme_choices_are_the_schemes() -> None:
    from certify.cli import simulate_cmd
    from certify.simulate.run import Scheme

    assert simulate_cmd._SCHEMES == tuple(s.value for s in Scheme)
    assert simulate_cmd._SCHEMES[0] == Scheme.CHARACTERISTICS.value  # the default


def test_tune_and_sweep_choices_are_the_library_ones() -> None:
    from certify.cli import sweep_cmd, tune_cmd
    from certify.tuning.problem import Objective
    from certify.tuning.sweep import ALIASES

    assert tune_cmd._OBJECTIVES == tuple(o.value for o in Objective)
    assert sweep_cmd._ALIASES == tuple(ALIASES)


def test_every_command_has_a_light_help() -> None:
    from certify.cli.main import _COMMANDS

    for name in _COMMANDS:
        rc, mods = _modules(name, "--help")
        assert rc == 0, name
        assert not mods & {"numpy", "flint", *HEAVY}, (name, mods & {"numpy", "flint", *HEAVY})
