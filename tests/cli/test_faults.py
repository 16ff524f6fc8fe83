"""Faults while writing: ENOSPC / EIO / EACCES, Ctrl-C, kill -9 and SIGTERM during ``check``
and ``simulate`` with ``--out``.  Never a torn or partial output; earlier outputs intact.

Outputs go through certify.io.output.OutputDir (tests/unit/test_io_output.py covers it alone);
here the whole command runs, in-process for injected errors and as a real process for kills.
"""

from __future__ import annotations

import errno
import io
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import zipfile
from pathlib import Path

import pytest

from certify.cli.main import EXIT_INTERRUPTED, EXIT_OUTPUT, main
from certify.io import output as output_mod
from certify.io.output import TEMP_PREFIX

ROOT = Path(__file__).resolve().parents[2]
PLANT_A = str(ROOT / "examples" / "small_gain_fails.json")  # an earlier run's input
PLANT_B = str(ROOT / "examples" / "paper_theorem1_holds.json")  # the faulty run's input
CHECK_FILES = ("certificate.json", "report.md", "report.txt")


def listing(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def finals(d: Path) -> dict[str, bytes]:
    return {k: v for k, v in listing(d).items() if not k.startswith(TEMP_PREFIX)}


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict[str, bytes]]:
    """The outputs of a clean run on each plant (check output is deterministic)."""
    out = {}
    for key, plant in (("A", PLANT_A), ("B", PLANT_B)):
        d = tmp_path_factory.mktemp(f"ref{key}")
        rc = main(["check", plant, "--out", str(d)])
        assert rc in (0, 1)
        out[key] = listing(d)
        assert set(out[key]) == set(CHECK_FILES)
    assert out["A"]["certificate.json"] != out["B"]["certificate.json"]
    return out


def _earlier(tmp_path: Path, reference: dict[str, dict[str, bytes]]) -> Path:
    d = tmp_path / "out"
    d.mkdir()
    for k, v in reference["A"].items():
        (d / k).write_bytes(v)
    (d / "notes.txt").write_text("a user's file next to the outputs\n")
    return d


# -- injected I/O errors, in-process --------------------------------------------------------------

@pytest.mark.parametrize(("fn", "code"), [
    ("write", errno.ENOSPC), ("write", errno.EIO), ("fsync", errno.EIO),
    ("replace", errno.EIO), ("replace", errno.EACCES), ("open", errno.EACCES),
    ("open", errno.EROFS),
])
def test_check_io_error_exit_4(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                               capsys: pytest.CaptureFixture[str],
                               reference: dict[str, dict[str, bytes]], fn: str,
                               code: int) -> None:
    d = _earlier(tmp_path, reference)
    before = listing(d)
    real = getattr(os, fn)

    def faulty(*args: object, **kwargs: object) -> object:
        if fn == "open" and not str(args[0]).startswith(TEMP_PREFIX):
            return real(*args, **kwargs)  # only the staging files fail to open
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(output_mod.os, fn, faulty)
    rc = main(["check", PLANT_B, "--out", str(d)])
    monkeypatch.undo()
    err = capsys.readouterr().err
    assert rc == EXIT_OUTPUT, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert os.strerror(code) in err and "earlier outputs are intact" in err
    if fn == "replace":
        # a failed rename publishes nothing, but the old certificate was already withdrawn:
        # it must never vouch for a mixture; the other earlier files are intact
        assert finals(d) == {k: v for k, v in before.items() if k != "certificate.json"}
    else:
        assert listing(d) == before
    assert not [k for k in listing(d) if k.startswith(TEMP_PREFIX)]


def test_simulate_disk_full_exit_4(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    d = tmp_path / "sim"
    d.mkdir()
    (d / "summary.json").write_text('{"earlier": true}\n')

    def full(*args: object) -> int:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(output_mod.os, "write", full)
    rc = main(["simulate", PLANT_B, "--horizon", "1", "--out", str(d)])
    monkeypatch.undo()
    err = capsys.readouterr().err
    assert rc == EXIT_OUTPUT and "No space left on device" in err and "Traceback" not in err
    assert listing(d) == {"summary.json": b'{"earlier": true}\n'}


def test_ctrl_c_while_publishing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                 capsys: pytest.CaptureFixture[str],
                                 reference: dict[str, dict[str, bytes]]) -> None:
    d = _earlier(tmp_path, reference)
    real = os.replace
    calls = {"n": 0}

    def interrupted(*args: object, **kwargs: object) -> None:
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(output_mod.os, "replace", interrupted)
    rc = main(["check", PLANT_B, "--out", str(d)])
    monkeypatch.undo()
    err = capsys.readouterr().err
    assert rc == EXIT_INTERRUPTED and "interrupted" in err and "Traceback" not in err
    files = finals(d)
    assert "certificate.json" not in files  # no certificate vouches for a partial run
    for k, v in files.items():
        assert v in (reference["A"].get(k), reference["B"].get(k)) or k == "notes.txt", k
    assert not [k for k in listing(d) if k.startswith(TEMP_PREFIX)]


# -- kill -9 and SIGTERM of a real process ------------------------------------------------------

_SLOW_CHILD = textwrap.dedent("""
    import os, sys, time
    real_write, real_replace = os.write, os.replace
    said = []

    def announce():
        if not said:
            said.append(1)
            sys.stderr.write("WRITING\\n")
            sys.stderr.flush()

    def slow_write(fd, data):
        announce()
        time.sleep(0.004)
        return real_write(fd, bytes(data[:2048]))   # short writes, slowly

    def slow_replace(*a, **k):
        announce()
        time.sleep(0.04)
        return real_replace(*a, **k)

    import certify.io.output as o
    o.os.write = slow_write
    o.os.replace = slow_replace
    from certify.cli.main import main
    sys.exit(main(sys.argv[1:]))
""")


def _run_and_kill(args: list[str], delay: float, sig: int) -> int:
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_CHILD, *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()  # blocks until the child starts writing its outputs
        assert line == "WRITING\n", line
        time.sleep(delay)
        proc.send_signal(sig)
        return proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


@pytest.mark.parametrize(("sig", "delay"), [
    (signal.SIGKILL, 0.0), (signal.SIGKILL, 0.03), (signal.SIGKILL, 0.08),
    (signal.SIGKILL, 0.16), (signal.SIGTERM, 0.03), (signal.SIGTERM, 0.12),
])
def test_kill_during_check(tmp_path: Path, reference: dict[str, dict[str, bytes]],
                           delay: float, sig: int) -> None:
    d = _earlier(tmp_path, reference)
    _run_and_kill(["check", PLANT_B, "--out", str(d)], delay, sig)
    files = finals(d)
    assert files.pop("notes.txt") == b"a user's file next to the outputs\n"
    for k, v in files.items():  # every file whole: from the earlier run or from this one
        assert v == reference["A"][k] or v == reference["B"][k], k
    if "certificate.json" in files:  # a certificate vouches for exactly the files beside it
        run = "A" if files["certificate.json"] == reference["A"]["certificate.json"] else "B"
        assert files == reference[run]
    if delay != 0.03:
        return
    # the next run sweeps what the killed one left behind and publishes normally
    assert main(["check", PLANT_B, "--out", str(d)]) == 0
    assert finals(d) == {**reference["B"], "notes.txt": b"a user's file next to the outputs\n"}
    assert not [k for k in listing(d) if k.startswith(TEMP_PREFIX)]


@pytest.mark.parametrize("delay", [0.0, 0.05])
def test_kill_9_during_simulate(tmp_path: Path, delay: float) -> None:
    d = tmp_path / "sim"
    _run_and_kill(["simulate", PLANT_B, "--horizon", "1", "--out", str(d), "--format", "json"],
                  delay, signal.SIGKILL)
    files = finals(d) if d.exists() else {}
    assert set(files) <= {"summary.json", "trajectory.npz"}
    if "summary.json" in files:
        json.loads(files["summary.json"])  # whole, or it would not parse
    if "trajectory.npz" in files:
        with zipfile.ZipFile(io.BytesIO(files["trajectory.npz"])) as z:
            assert z.testzip() is None  # every member's CRC checks: not torn
