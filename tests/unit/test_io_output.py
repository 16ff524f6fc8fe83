"""certify.io.output: atomic, contained, fault-tolerant outputs."""

from __future__ import annotations

import errno
import hashlib
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from certify.errors import OutputError
from certify.io import output as output_mod
from certify.io.output import TEMP_PREFIX, OutputDir, json_bytes, sigterm_as_interrupt


def listing(d: Path) -> dict[str, bytes]:
    """Every file under ``d`` (relative name -> bytes); symlinks shown as 'LINK->target'."""
    out: dict[str, bytes] = {}
    for root, dirs, files in os.walk(d):
        for f in files + [x for x in dirs if os.path.islink(os.path.join(root, x))]:
            p = Path(root, f)
            rel = str(p.relative_to(d))
            out[rel] = (b"LINK->" + os.readlink(p).encode()) if p.is_symlink() else p.read_bytes()
    return out


def temps(d: Path) -> list[str]:
    return [str(p) for p in d.rglob(TEMP_PREFIX + "*")]


# -- normal operation ---------------------------------------------------------------------------

def test_writes_land_only_on_exit(tmp_path: Path) -> None:
    d = tmp_path / "out"
    with OutputDir(d) as out:
        out.write_text("a.txt", "alpha\n")
        out.write_bytes("sub/b.bin", b"\x00\x01")
        out.write_json("c.json", {"b": 1, "a": [1, 2]})
        out.publish_last("certificate.json", "{}\n")
        assert not (d / "a.txt").exists()  # staged, not published
        assert not (d / "certificate.json").exists()
    assert listing(d) == {
        "a.txt": b"alpha\n",
        "sub/b.bin": b"\x00\x01",
        "c.json": b'{\n  "a": [\n    1,\n    2\n  ],\n  "b": 1\n}\n',
        "certificate.json": b"{}\n",
    }
    assert temps(d) == []


def test_json_is_deterministic_and_rejects_nan() -> None:
    assert json_bytes({"z": 1, "a": "é"}) == json_bytes({"a": "é", "z": 1})
    assert json_bytes({"a": 1}).endswith(b"}\n")
    with pytest.raises(ValueError):
        json_bytes({"a": float("nan")})


def test_write_json_nan_is_output_error(tmp_path: Path) -> None:
    with pytest.raises(OutputError, match="cannot write"), OutputDir(tmp_path) as out:
        out.write_json("x.json", {"a": float("inf")})
    assert listing(tmp_path) == {}


def test_certificate_is_renamed_last(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    order: list[str] = []
    real = os.replace

    def spy(src: str, dst: str, **kw: int) -> None:
        order.append(dst)
        real(src, dst, **kw)

    monkeypatch.setattr(output_mod.os, "replace", spy)
    with OutputDir(tmp_path) as out:
        out.publish_last("certificate.json", "cert")
        out.write_text("z.txt", "z")
        out.write_text("a.txt", "a")
    assert order == ["z.txt", "a.txt", "certificate.json"]


def test_old_certificate_removed_before_new_files_land(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "certificate.json").write_text("old")
    seen: list[bool] = []
    real = os.replace

    def spy(src: str, dst: str, **kw: int) -> None:
        seen.append((tmp_path / "certificate.json").exists())
        real(src, dst, **kw)

    monkeypatch.setattr(output_mod.os, "replace", spy)
    with OutputDir(tmp_path) as out:
        out.write_text("a.txt", "a")
        out.publish_last("certificate.json", "new")
    assert seen == [False, False]
    assert (tmp_path / "certificate.json").read_text() == "new"


def test_existing_outputs_are_replaced_whole(tmp_path: Path) -> None:
    (tmp_path / "a.txt").write_text("old and longer")
    with OutputDir(tmp_path) as out:
        out.write_text("a.txt", "new")
    assert (tmp_path / "a.txt").read_text() == "new"


def test_written_twice_is_refused(tmp_path: Path) -> None:
    with pytest.raises(OutputError, match="twice"), OutputDir(tmp_path) as out:
        out.write_text("a.txt", "1")
        out.write_text("a.txt", "2")
    assert listing(tmp_path) == {}


def test_writes_outside_the_block_are_refused(tmp_path: Path) -> None:
    out = OutputDir(tmp_path)
    with pytest.raises(RuntimeError):
        out.write_text("a.txt", "x")
    with out:
        pass
    with pytest.raises(RuntimeError), out:
        pass


def test_empty_run_creates_nothing(tmp_path: Path) -> None:
    with OutputDir(tmp_path / "never"):
        pass
    assert not (tmp_path / "never").exists()


# -- containment ---------------------------------------------------------------------------------

@pytest.mark.parametrize("name", [
    "", "/etc/passwd", "../x", "a/../../x", "a/..", "..", ".", "./a", "a//b", "a/", "x\x00y",
    "a\\..\\b", TEMP_PREFIX + "1-abc", "sub/" + TEMP_PREFIX + "x", "a" * 1100,
])
def test_escaping_names_are_refused(tmp_path: Path, name: str) -> None:
    d = tmp_path / "out"
    with pytest.raises(OutputError, match="refusing output name"), OutputDir(d) as out:
        out.write_text(name, "x")
    assert not d.exists()
    assert listing(tmp_path) == {}


def test_symlink_at_target_is_replaced_not_followed(tmp_path: Path) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    d = tmp_path / "out"
    d.mkdir()
    (d / "report.md").symlink_to(victim)
    (d / "certificate.json").symlink_to(victim)
    with OutputDir(d) as out:
        out.write_text("report.md", "report")
        out.publish_last("certificate.json", "cert")
    assert victim.read_text() == "precious"
    assert not (d / "report.md").is_symlink()
    assert (d / "report.md").read_text() == "report"
    assert (d / "certificate.json").read_text() == "cert"


def test_dangling_symlink_at_target_is_replaced(tmp_path: Path) -> None:
    (tmp_path / "a.txt").symlink_to(tmp_path / "elsewhere" / "new.txt")
    with OutputDir(tmp_path) as out:
        out.write_text("a.txt", "x")
    assert not (tmp_path / "elsewhere").exists()
    assert (tmp_path / "a.txt").read_text() == "x"


def test_symlinked_subdirectory_is_refused(tmp_path: Path) -> None:
    outside = tmp_path / "outside"
    outside.mkdir()
    d = tmp_path / "out"
    d.mkdir()
    (d / "plots").symlink_to(outside)
    with pytest.raises(OutputError, match="symlink"), OutputDir(d) as out:
        out.write_text("plots/fig.svg", "<svg/>")
    assert listing(outside) == {}


def test_target_that_is_a_directory_gives_output_error(tmp_path: Path) -> None:
    (tmp_path / "certificate.json").mkdir()
    (tmp_path / "keep.txt").write_text("keep")
    with pytest.raises(OutputError), OutputDir(tmp_path) as out:
        out.write_text("a.txt", "a")
        out.publish_last("certificate.json", "c")
    assert (tmp_path / "keep.txt").read_text() == "keep"
    assert temps(tmp_path) == []


def test_out_path_that_is_a_file_gives_output_error(tmp_path: Path) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(OutputError, match="output directory"), OutputDir(f) as out:
        out.write_text("a.txt", "a")
    assert f.read_text() == "x"


# -- aborts --------------------------------------------------------------------------------------

@pytest.mark.parametrize("exc", [RuntimeError("boom"), KeyboardInterrupt()])
def test_exception_leaves_earlier_outputs_intact(tmp_path: Path, exc: BaseException) -> None:
    (tmp_path / "a.txt").write_text("earlier")
    (tmp_path / "certificate.json").write_text("earlier cert")
    before = listing(tmp_path)
    with pytest.raises(type(exc)), OutputDir(tmp_path) as out:
        out.write_text("a.txt", "new")
        out.write_text("new/b.txt", "new")
        out.publish_last("certificate.json", "new cert")
        raise exc
    assert listing(tmp_path) == before
    assert not (tmp_path / "new").exists()  # the subdirectory it created is gone again


def test_exception_removes_a_directory_it_created(tmp_path: Path) -> None:
    d = tmp_path / "deep" / "out"
    with pytest.raises(ValueError), OutputDir(d) as out:
        out.write_text("a.txt", "x")
        raise ValueError
    assert not d.exists()


def test_stale_temps_of_dead_processes_are_swept(tmp_path: Path) -> None:
    p = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                       capture_output=True, text=True, check=True)
    dead = int(p.stdout)
    stale = tmp_path / f"{TEMP_PREFIX}{dead}-abcdef"
    stale.write_text("torn")
    alive = tmp_path / f"{TEMP_PREFIX}{os.getpid()}-abcdef"  # a concurrent writer: kept
    alive.write_text("in progress")
    with OutputDir(tmp_path) as out:
        out.write_text("a.txt", "x")
    assert not stale.exists()
    assert alive.exists()


# -- fault injection -----------------------------------------------------------------------------

def _oserror(code: int) -> OSError:
    return OSError(code, os.strerror(code))


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EIO, errno.EDQUOT])
@pytest.mark.parametrize("fn", ["write", "fsync"])
def test_write_faults_become_output_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                          fn: str, code: int) -> None:
    (tmp_path / "a.txt").write_text("earlier")
    before = listing(tmp_path)
    calls = {"n": 0}
    real = getattr(os, fn)

    def faulty(*args: object) -> object:
        calls["n"] += 1
        if calls["n"] >= 2:  # the first file goes through, the second one fails
            raise _oserror(code)
        return real(*args)

    monkeypatch.setattr(output_mod.os, fn, faulty)
    with pytest.raises(OutputError) as info, OutputDir(tmp_path) as out:
        out.write_text("b.txt", "b")
        out.write_text("a.txt", "new a")
        out.publish_last("certificate.json", "c")
    monkeypatch.undo()
    msg = str(info.value)
    assert os.strerror(code) in msg and "earlier outputs are intact" in msg
    assert "\n" not in msg
    assert listing(tmp_path) == before


def test_short_writes_are_completed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = os.write
    monkeypatch.setattr(output_mod.os, "write", lambda fd, b: real(fd, bytes(b[:3])))
    data = bytes(range(256)) * 10
    with OutputDir(tmp_path) as out:
        out.write_bytes("x.bin", data)
    assert (tmp_path / "x.bin").read_bytes() == data


def test_eacces_on_create_becomes_output_error(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    real = os.open

    def faulty(path: str, flags: int, mode: int = 0o777, **kw: int) -> int:
        if str(path).startswith(TEMP_PREFIX):
            raise _oserror(errno.EACCES)
        return real(path, flags, mode, **kw)

    monkeypatch.setattr(output_mod.os, "open", faulty)
    with pytest.raises(OutputError, match="Permission denied"), OutputDir(tmp_path) as out:
        out.write_text("a.txt", "x")
    monkeypatch.undo()
    assert listing(tmp_path) == {}


def test_rename_fault_mid_commit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """EIO on the second rename: the first file landed whole, nothing else, no certificate."""
    real = os.replace
    calls = {"n": 0}

    def faulty(src: str, dst: str, **kw: int) -> None:
        calls["n"] += 1
        if calls["n"] == 2:
            raise _oserror(errno.EIO)
        real(src, dst, **kw)

    monkeypatch.setattr(output_mod.os, "replace", faulty)
    with pytest.raises(OutputError, match="publish"), OutputDir(tmp_path) as out:
        out.write_text("a.txt", "a")
        out.write_text("b.txt", "b")
        out.publish_last("certificate.json", "c")
    monkeypatch.undo()
    assert listing(tmp_path) == {"a.txt": b"a"}


def test_keyboard_interrupt_mid_commit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = os.replace

    def faulty(src: str, dst: str, **kw: int) -> None:
        if dst == "b.txt":
            raise KeyboardInterrupt
        real(src, dst, **kw)

    monkeypatch.setattr(output_mod.os, "replace", faulty)
    with pytest.raises(KeyboardInterrupt), OutputDir(tmp_path) as out:
        out.write_text("a.txt", "a")
        out.write_text("b.txt", "b")
        out.publish_last("certificate.json", "c")
    monkeypatch.undo()
    assert listing(tmp_path) == {"a.txt": b"a"}


def test_directory_fsync_refusal_is_tolerated(tmp_path: Path,
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    """Some file systems refuse fsync on a directory (EINVAL); the files are still published."""
    real = os.fsync

    def picky(fd: int) -> None:
        if os.path.isdir(f"/proc/self/fd/{fd}"):
            raise _oserror(errno.EINVAL)
        real(fd)

    monkeypatch.setattr(output_mod.os, "fsync", picky)
    with OutputDir(tmp_path) as out:
        out.write_text("a.txt", "a")
    assert (tmp_path / "a.txt").read_text() == "a"


def test_sigterm_becomes_clean_interrupt(tmp_path: Path) -> None:
    (tmp_path / "keep.txt").write_text("keep")
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(KeyboardInterrupt), sigterm_as_interrupt(), OutputDir(tmp_path) as out:
        out.write_text("a.txt", "a")
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # interrupted by the handler long before this ends
    assert signal.getsignal(signal.SIGTERM) is before
    assert listing(tmp_path) == {"keep.txt": b"keep"}


# -- kill -9 ---------------------------------------------------------------------------------------

_WRITER = textwrap.dedent("""
    import hashlib, sys
    from certify.io.output import OutputDir
    d = sys.argv[1]
    i = 0
    while True:
        i += 1
        a = (b"%08d" % i) * 40000          # 320 kB, so a kill often lands mid-write
        b = (b"%08d" % (i * 7)) * 30000
        with OutputDir(d) as out:
            out.write_bytes("a.bin", a)
            out.write_bytes("sub/b.bin", b)
            cert = hashlib.sha256(a).hexdigest() + " " + hashlib.sha256(b).hexdigest()
            out.publish_last("certificate.txt", cert)
        if i == 1:
            print("ready", flush=True)
""")


def _uniform(data: bytes, width: int = 8) -> bool:
    """A file written by _WRITER is one 8-byte record repeated: anything else is torn."""
    return len(data) > 0 and len(data) % width == 0 and data == data[:width] * (len(data) // width)


@pytest.mark.parametrize("delay", [0.0, 0.013, 0.031, 0.057, 0.11])
def test_kill_9_leaves_no_torn_files(tmp_path: Path, delay: float) -> None:
    d = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-c", _WRITER, str(d)], stdout=subprocess.PIPE,
                            text=True)
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline() == "ready\n"
        time.sleep(delay)
    finally:
        proc.kill()
        proc.wait()
    files = listing(d)
    finals = {k: v for k, v in files.items() if TEMP_PREFIX not in k}
    assert set(finals) <= {"a.bin", "sub/b.bin", "certificate.txt"}
    assert {"a.bin", "sub/b.bin"} <= set(finals)  # the first run completed
    for k in ("a.bin", "sub/b.bin"):
        assert _uniform(finals[k]), k
    if "certificate.txt" in finals:
        want = (hashlib.sha256(finals["a.bin"]).hexdigest() + " "
                + hashlib.sha256(finals["sub/b.bin"]).hexdigest())
        assert finals["certificate.txt"].decode() == want  # it vouches for exactly these files
    # The next run sweeps what kill -9 left behind.
    with OutputDir(d) as out:
        out.write_text("a.bin", "x")
        out.write_text("sub/b.bin", "y")
    assert temps(d) == []
