"""Every malformed-input category of docs/input-errors.md is refused by ``certify check``, exit 2.

Each case asserts: exit code 2, exactly one stderr line naming the file and the JSON pointer,
no traceback, nothing on stdout, and an untouched ``--out`` directory (both an existing one with
an earlier output in it, and one that does not exist yet).  The table of categories is
docs/input-errors.md.
"""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from certify.cli.main import main

BASE: dict[str, Any] = {
    "format": "certify/plant@1",
    "name": "malformed-input test",
    "A": [[-1, 1], [0, 1]],
    "B": [0, 1],
    "K": [0, -3],
    "D": 1,
    "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1e-9"},
    "design": {"lambda": 265, "sigma": 1, "M_sigma": "3/2", "epsilon": 1, "nu": 1,
               "mu0": 1, "tau": 1},
    "initial": {"X0": [10, 0], "u0": 10},
    "simulation": {"horizon": 60, "dt": "0.01"},
}


def setin(path: str, value: Any) -> Callable[[dict[str, Any]], None]:
    """A mutation setting the value at a JSON-pointer-like path ("/a/0/b")."""
    parts = [int(p) if p.isdigit() else p for p in path.strip("/").split("/")]

    def f(d: dict[str, Any]) -> None:
        t: Any = d
        for p in parts[:-1]:
            t = t[p]
        t[parts[-1]] = value
    return f


def delete(path: str) -> Callable[[dict[str, Any]], None]:
    parts = path.strip("/").split("/")

    def f(d: dict[str, Any]) -> None:
        t: Any = d
        for p in parts[:-1]:
            t = t[p]
        del t[parts[-1]]
    return f


def dumps(mutate: Callable[[dict[str, Any]], None] | None) -> bytes:
    d = copy.deepcopy(BASE)
    if mutate is not None:
        mutate(d)
    return json.dumps(d).encode()


def text_sub(old: str, new: str) -> bytes:
    """The base document with one literal piece of its JSON text replaced (raw literals)."""
    t = json.dumps(BASE)
    assert old in t
    return t.replace(old, new, 1).encode()


# (id, file bytes, JSON pointer, a fragment of the message)
CASES: list[tuple[str, bytes, str, str]] = [
    # the document itself
    ("not-json", b'{"format": ', "", "valid JSON"),
    ("not-json-garbage", b"hello", "", "valid JSON"),
    ("empty-file", b"", "", "valid JSON"),
    ("not-utf8", b'{"name": "\xff"}', "", "UTF-8"),
    ("bom", b"\xef\xbb\xbf" + dumps(None), "", "byte-order mark"),
    ("utf16", "{}".encode("utf-16"), "", "UTF-8"),
    ("several-documents", dumps(None) + b"\n" + dumps(None), "", "exactly one JSON document"),
    ("not-an-object-list", b"[1, 2]", "", "an object"),
    ("not-an-object-null", b"null", "", "an object"),
    ("too-deep", dumps(setin("/name", [[[[[[[[["x"]]]]]]]]])), "/name/0/0/0/0/0/0/0",
     "nested at most"),
    ("too-deep-raw", b"[" * 5000 + b"]" * 5000, "", "nested at most"),
    ("too-big", dumps(None)[:-1] + b" " * (1 << 20) + b"}", "", "at most 1048576 bytes"),
    # keys
    ("duplicate-key", text_sub('"D": 1', '"D": 1, "D": 2'), "/D", "appears twice"),
    ("duplicate-nested-key", text_sub('"M": 2', '"M": 2, "M": 3'), "/quantizer/M",
     "appears twice"),
    ("unknown-key-hint", dumps(setin("/Dd", 1)), "/Dd", "did you mean 'D'"),
    ("unknown-nested-key", dumps(setin("/design/lamda", 1)), "/design/lamda",
     "did you mean 'lambda'"),
    ("unknown-key-escaped", dumps(lambda d: d.__setitem__("a/b", 1)), "/a~1b", "a known key"),
    ("missing-A", dumps(delete("/A")), "/A", "a required key"),
    ("missing-quantizer-M", dumps(delete("/quantizer/M")), "/quantizer/M", "a required key"),
    ("missing-u0", dumps(delete("/initial/u0")), "/initial/u0", "a required key"),
    ("missing-M_hat-abstract", dumps(setin("/quantizer/type", "abstract")), "/quantizer/M_hat",
     "required"),
    # types
    ("bool-D", dumps(setin("/D", True)), "/D", "a number"),
    ("bool-entry", dumps(setin("/A/0/0", False)), "/A/0/0", "a number"),
    ("null-D", dumps(setin("/D", None)), "/D", "a number"),
    ("string-A", dumps(setin("/A", "[[1]]")), "/A", "nested list"),
    ("object-quantizer", dumps(setin("/quantizer", "uniform")), "/quantizer", "an object"),
    ("bad-format", dumps(setin("/format", "certify/plant@2")), "/format", "certify/plant@1"),
    ("bad-mode", dumps(setin("/quantizer/mode", "State")), "/quantizer/mode", "one of"),
    ("name-not-string", dumps(setin("/name", 5)), "/name", "a string"),
    # numbers
    ("nan", text_sub('"D": 1', '"D": NaN'), "/D", "a finite number"),
    ("infinity", text_sub('"M": 2', '"M": Infinity'), "/quantizer/M", "a finite number"),
    ("minus-infinity", text_sub('[[-1, 1]', '[[-Infinity, 1]'), "/A/0/0", "a finite number"),
    ("huge-exponent", text_sub('"D": 1', '"D": 1e999999'), "/D", "exponent"),
    ("huge-exponent-string", dumps(setin("/D", "1e999999")), "/D", "exponent"),
    ("too-many-digits", dumps(setin("/initial/X0/0", "1" * 3000)), "/initial/X0/0",
     "at most 2000 characters"),
    ("malformed-rational", dumps(setin("/quantizer/Delta", "1//50")), "/quantizer/Delta",
     "a decimal number"),
    ("malformed-rational-letters", dumps(setin("/D", "a/b")), "/D", "a decimal number"),
    ("unicode-digits", dumps(setin("/D", "\u0661")), "/D", "a decimal number"),
    ("zero-denominator", dumps(setin("/D", "1/0")), "/D", "non-zero denominator"),
    # matrices
    ("ragged", dumps(setin("/A", [[-1, 1], [0]])), "/A/1", "a row of 2 numbers"),
    ("non-square", dumps(setin("/A", [[-1, 1, 0], [0, 1, 0]])), "/A/0", "square"),
    ("empty-A", dumps(setin("/A", [])), "/A", "non-empty"),
    ("empty-row", dumps(setin("/A", [[]])), "/A/0", "a row of 1 numbers"),
    ("mismatched-B", dumps(setin("/B", [0, 1, 2])), "/B", "a list of 2 numbers"),
    ("mismatched-K", dumps(setin("/K", [0])), "/K", "a list of 2 numbers"),
    ("mismatched-X0", dumps(setin("/initial/X0", [1])), "/initial/X0", "a list of 2 numbers"),
    ("multi-input-B", dumps(setin("/B", [[0, 1], [1, 0]])), "/B/0", "scalar input"),
    ("multi-input-K", dumps(setin("/K", [[0, -3], [1, 1]])), "/K", "scalar input"),
    ("too-large-dimension", dumps(setin("/A", [[0] * 65] * 65)), "/A", "at most 64"),
    # ranges
    ("D-negative", dumps(setin("/D", -0.1)), "/D", "the delay must be > 0"),
    ("D-zero", dumps(setin("/D", 0)), "/D", "the delay must be > 0"),
    ("Delta-zero", dumps(setin("/quantizer/Delta", 0)), "/quantizer/Delta", "must be > 0"),
    ("M-negative", dumps(setin("/quantizer/M", "-2")), "/quantizer/M", "must be > 0"),
    ("mu0-zero", dumps(setin("/design/mu0", 0)), "/design/mu0", "must be > 0"),
    ("tau-negative", dumps(setin("/design/tau", -1)), "/design/tau", "must be > 0"),
    ("epsilon-zero", dumps(setin("/design/epsilon", 0)), "/design/epsilon", "must be > 0"),
    ("dt-zero", dumps(setin("/simulation/dt", 0)), "/simulation/dt", "must be > 0"),
    ("horizon-negative", dumps(setin("/simulation/horizon", -5)), "/simulation/horizon",
     "must be > 0"),
    ("too-many-steps", dumps(setin("/simulation/dt", "1e-9")), "/simulation/dt",
     "time steps"),
    ("M_hat-ge-M", dumps(setin("/quantizer/M_hat", 2)), "/quantizer/M_hat", "must be < M"),
    ("layer-ge-Delta", dumps(setin("/quantizer/layer", 1)), "/quantizer/layer", "narrower"),
    ("samples-not-increasing", dumps(setin("/initial/u0", {"x": [0, 0.5, 0.5, 1],
                                                            "u": [1, 2, 3, 4]})),
     "/initial/u0/x/2", "strictly increasing"),
    ("samples-not-to-D", dumps(setin("/initial/u0", {"x": [0, 0.5], "u": [1, 2]})),
     "/initial/u0/x", "from 0 to D"),
    # u0 expressions
    ("u0-unknown-name", dumps(setin("/initial/u0", "y + 1")), "/initial/u0", "unknown name"),
    ("u0-call-outside", dumps(setin("/initial/u0", "__import__(x)")), "/initial/u0",
     "not an allowed function"),
    ("u0-eval-attempt", dumps(setin("/initial/u0", "__import__('os').system('true')")),
     "/initial/u0", "unexpected character"),
    ("u0-attribute", dumps(setin("/initial/u0", "x.__class__")), "/initial/u0",
     "attribute access"),
    ("u0-tower", dumps(setin("/initial/u0", "2^3^4")), "/initial/u0", "exponent towers"),
    ("u0-real-exponent", dumps(setin("/initial/u0", "x^0.5")), "/initial/u0",
     "integer exponent"),
    ("u0-deep", dumps(setin("/initial/u0", "(" * 70 + "x" + ")" * 70)), "/initial/u0",
     "nesting at most"),
    ("u0-log-x", dumps(setin("/initial/u0", "log(x)")), "/initial/u0", "bounded on [0, D]"),
    ("u0-one-over-x", dumps(setin("/initial/u0", "1/x")), "/initial/u0", "bounded on [0, D]"),
    ("u0-sqrt-undefined", dumps(setin("/initial/u0", "sqrt(x - 1/2)")), "/initial/u0",
     "bounded on [0, D]"),
    ("u0-pole-inside", dumps(setin("/initial/u0", "tan(2*x)")), "/initial/u0",
     "bounded on [0, D]"),
    ("u0-control-chars", dumps(setin("/initial/u0", "x\n\x1b[2J")), "/initial/u0",
     "unexpected character"),
    ("u0-bool", dumps(setin("/initial/u0", True)), "/initial/u0", "a number"),
]


def listing(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def run_check(capsys: pytest.CaptureFixture[str], path: str, out: Path) -> tuple[int, str, str]:
    rc = main(["check", path, "--out", str(out)])
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def assert_refused(rc: int, out: str, err: str, source: str, pointer: str,
                   fragment: str) -> None:
    assert rc == 2, err
    assert out == ""
    assert "Traceback" not in err
    assert err.endswith("\n") and err.count("\n") == 1, repr(err)
    assert err.isprintable() or err[:-1].isprintable(), repr(err)
    assert err.startswith(f"certify: {source}: {pointer or '(document)'} = "), err
    assert fragment in err, err


@pytest.mark.parametrize(("data", "pointer", "fragment"),
                         [pytest.param(*c[1:], id=c[0]) for c in CASES])
def test_malformed_file(tmp_path: Path, capsys: pytest.CaptureFixture[str], data: bytes,
                        pointer: str, fragment: str) -> None:
    f = tmp_path / "plant.json"
    f.write_bytes(data)
    out = tmp_path / "out"
    out.mkdir()
    (out / "certificate.json").write_text("earlier certificate\n")
    before = listing(out)
    rc, stdout, err = run_check(capsys, str(f), out)
    assert_refused(rc, stdout, err, str(f), pointer, fragment)
    assert listing(out) == before
    assert sorted(os.listdir(out)) == ["certificate.json"]  # no temporary files either
    fresh = tmp_path / "fresh"
    rc, stdout, err = run_check(capsys, str(f), fresh)
    assert rc == 2 and not fresh.exists()


def test_the_base_document_is_valid(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The control: without a mutation the same file is certified and written."""
    f = tmp_path / "plant.json"
    f.write_bytes(dumps(None))
    rc, _, err = run_check(capsys, str(f), tmp_path / "out")
    assert rc == 0, err
    assert (tmp_path / "out" / "certificate.json").exists()


def _special(tmp_path: Path, kind: str) -> str:
    if kind == "directory":
        return str(tmp_path)
    if kind == "fifo":
        p = tmp_path / "fifo.json"
        os.mkfifo(p)
        return str(p)
    if kind == "device":
        return "/dev/zero"
    return str(tmp_path / "missing.json")


@pytest.mark.parametrize(("kind", "fragment"), [
    ("directory", "a directory"), ("fifo", "a FIFO"), ("device", "a device"),
    ("missing", "No such file"),
])
def test_refused_paths(tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str,
                       fragment: str) -> None:
    path = _special(tmp_path, kind)
    out = tmp_path / "out"
    rc, stdout, err = run_check(capsys, path, out)
    assert_refused(rc, stdout, err, path, "", fragment)
    assert not out.exists()


def _subprocess(args: list[str]) -> subprocess.CompletedProcess[str]:
    code = "import sys\nfrom certify.cli.main import main\nsys.exit(main(sys.argv[1:]))"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=120)


@pytest.mark.parametrize("case_id", ["nan", "u0-eval-attempt", "too-deep-raw", "not-utf8",
                                     "u0-control-chars"])
def test_real_process(tmp_path: Path, case_id: str) -> None:
    _, data, pointer, fragment = next(c for c in CASES if c[0] == case_id)
    f = tmp_path / "plant.json"
    f.write_bytes(data)
    out = tmp_path / "out"
    r = _subprocess(["check", str(f), "--out", str(out)])
    assert_refused(r.returncode, r.stdout, r.stderr, str(f), pointer, fragment)
    assert not out.exists()


def test_real_process_fifo_does_not_hang(tmp_path: Path) -> None:
    p = _special(tmp_path, "fifo")
    r = _subprocess(["check", p])
    assert_refused(r.returncode, r.stdout, r.stderr, p, "", "a FIFO")


def test_at_least_forty_cases() -> None:
    assert len(CASES) >= 40
    assert len({c[0] for c in CASES}) == len(CASES)
