"""Acceptance: the DC motor with an LQR gain (examples/dc_motor_lqr.json: position, speed and
current, D = 0.3, step 6e-10) -- a certified but impractical design.

Plain ``certify check`` (no option) prints the practicality notes with their numbers and the
advice naming the gain K and tau with their computed effect.  ``certify simulate`` without a
horizon showing convergence through several zoom-ins is
tests/unit/test_sim_horizon.py::test_motor_example_converges_through_zoom_ins_without_a_horizon.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from certify.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
MOTOR = str(ROOT / "examples" / "dc_motor_lqr.json")
NUM = r"[0-9.]+(?:e[+-][0-9]+)?"


@pytest.fixture(scope="module")
def plain_check() -> tuple[int, str]:
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main(["check", MOTOR])
    return rc, buf.getvalue()


def test_plain_check_is_certified(plain_check: tuple[int, str]) -> None:
    rc, out = plain_check
    assert rc == 0 and "Verdict: CERTIFIED" in out


def test_plain_check_prints_the_notes_with_numbers(plain_check: tuple[int, str]) -> None:
    _, out = plain_check
    assert "Practicality (float estimates; they never change the verdict):" in out
    assert re.search(rf"\[slow_decay\] the guaranteed decay time 1/\|rate\| = {NUM} s is {NUM} x "
                     rf"the plant's time scale 1/\|A\| = 0\.099 s", out)
    assert re.search(rf"\[slow_zoom_in\] the zoom-in period T = 600 s is {NUM} x", out)
    assert re.search(rf"\[vacuous_bound\] gamma = 5\.57e\+11; .* t = ln\(B/N0\)/\|rate\| = {NUM} s",
                     out)
    assert out.count("; change: ") >= 3  # each note says what to change


def test_plain_check_advice_names_K_and_tau_with_their_effect(
        plain_check: tuple[int, str]) -> None:
    _, out = plain_check
    head = "Advice on each lever (float estimates, ranked by effect):"
    assert head in out
    advice = out.split(head, 1)[1]
    effect = rf"gives rate -{NUM}/s, threshold margin {NUM} x \(now rate -{NUM}/s"
    assert re.search(r"estimate: K: the LQR gain K = \[[-0-9., ]+\] \(Q = I, R = [0-9.]+\) "
                     + effect, advice)
    assert re.search(r"estimate: K: the pole-placement gain K = \[[-0-9., ]+\] .*" + effect,
                     advice)
    assert re.search(r"estimate: tau \(auto\) = 0\.2533: gamma is 1e-[0-9.]+ x what tau = 1 "
                     r"gives", advice)
