"""One shared, atomic output mechanism for every command.

Usage::

    with OutputDir(args.out) as out:
        out.write_json("constants.json", constants)
        out.write_text("report.md", report)
        out.publish_last("certificate.json", certificate_text)

Guarantees:

- Names are plain file names or relative paths *inside* the directory; absolute paths, ``..``
  and anything else that could escape it are refused (:class:`~certify.errors.OutputError`).
- Each file is staged as a temporary file in its final directory, written completely, fsynced,
  and renamed into place only when the ``with`` block exits normally.  Files published with
  :meth:`OutputDir.publish_last` (the certificate) are renamed after every other file, so the
  presence of a certificate means the whole run was written.  A certificate left by an earlier
  run is removed at the start of the commit, before any new file lands, so it never vouches for
  a mixture of old and new files.
- On any exception (including :class:`KeyboardInterrupt`, and SIGTERM inside
  :func:`sigterm_as_interrupt`) every temporary file is removed, directories this run created
  and left empty are removed again, and the files already in the directory are left intact.
- A symlink at a target name is replaced by the new file (``rename`` replaces the link itself,
  it is never followed).  Subdirectories are opened with ``O_NOFOLLOW``: a symlinked
  subdirectory is refused, so nothing is ever written outside the directory.
- Every :class:`OSError` (ENOSPC, EIO, EACCES, ...) becomes :class:`~certify.errors.OutputError`
  with a clear message; the CLI maps it to exit 4.

A ``kill -9`` cannot run clean-up code: it may leave hidden ``.certify-tmp-*`` files, never a
torn file under a final name.  Stale temporary files of dead processes are removed the next time
an :class:`OutputDir` writes into the same directory.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import signal
import threading
from collections.abc import Iterator
from types import FrameType, TracebackType
from typing import Any, Final

from certify.errors import OutputError

__all__ = ["OutputDir", "TEMP_PREFIX", "sigterm_as_interrupt", "json_bytes"]

#: Prefix of staged files; final names may not start with it.
TEMP_PREFIX: Final = ".certify-tmp-"
_CHUNK: Final = 1 << 20
_DIR_FLAGS: Final = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | getattr(os, "O_CLOEXEC", 0)
_FILE_FLAGS: Final = (os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW
                      | getattr(os, "O_CLOEXEC", 0))


def _show(text: str) -> str:
    """A printable rendering of a path or name: control characters and odd bytes escaped."""
    out = json.dumps(text, ensure_ascii=True)[1:-1]
    return out if len(out) <= 200 else out[:197] + "..."


def json_bytes(obj: Any) -> bytes:
    """The deterministic JSON encoding used by :meth:`OutputDir.write_json`."""
    return (json.dumps(obj, sort_keys=True, indent=2, ensure_ascii=False,
                       allow_nan=False) + "\n").encode("utf-8")


def _split(name: str) -> tuple[tuple[str, ...], str]:
    """Validate ``name`` and split it into (subdirectories, file name); raise OutputError."""
    bad = (not isinstance(name, str) or name == "" or "\x00" in name or "\\" in name
           or name.startswith("/") or len(name.encode("utf-8", "surrogateescape")) > 1024)
    parts = name.split("/") if not bad else []
    if bad or any(p in ("", ".", "..") for p in parts) or parts[-1].startswith(TEMP_PREFIX):
        raise OutputError(f"refusing output name \"{_show(str(name))}\": a relative path inside "
                          "the output directory is expected (no absolute path, no '..')")
    return tuple(parts[:-1]), parts[-1]


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class _Staged:
    __slots__ = ("dir_fd", "tmp", "final", "label")

    def __init__(self, dir_fd: int, tmp: str, final: str, label: str) -> None:
        self.dir_fd = dir_fd
        self.tmp = tmp
        self.final = final
        self.label = label


class OutputDir:
    """A directory that receives a command's outputs atomically; see the module docstring."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = os.fspath(path)
        self._root_fd: int | None = None
        self._dir_fds: dict[tuple[str, ...], int] = {}
        self._created_root = False
        self._created: list[tuple[tuple[str, ...], str]] = []  # subdirs (parent, name), in order
        self._staged: dict[str, _Staged] = {}
        self._last: dict[str, _Staged] = {}
        self._active = False
        self._committed = False

    # -- context -------------------------------------------------------------------------------
    def __enter__(self) -> OutputDir:
        if self._active or self._committed:
            raise RuntimeError("an OutputDir is entered once")
        self._active = True
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        try:
            if exc_type is None:
                self._commit()
            else:
                self._abort()
        finally:
            self._active = False
            self._close()

    # -- writing -------------------------------------------------------------------------------
    def write_bytes(self, name: str, data: bytes) -> None:
        """Stage ``data`` under ``name``; it lands when the ``with`` block exits normally."""
        self._stage(name, data, last=False)

    def write_text(self, name: str, text: str) -> None:
        """Stage ``text`` (UTF-8) under ``name``."""
        self._stage(name, text.encode("utf-8"), last=False)

    def write_json(self, name: str, obj: Any) -> None:
        """Stage ``obj`` as deterministic JSON: sorted keys, indent 2, trailing newline."""
        try:
            data = json_bytes(obj)
        except ValueError as exc:  # NaN / inf: not JSON
            raise OutputError(f"cannot write {_show(name)}: {exc}") from None
        self._stage(name, data, last=False)

    def publish_last(self, name: str, text: str) -> None:
        """Stage the certificate: renamed into place after every other file."""
        self._stage(name, text.encode("utf-8"), last=True)

    def target(self, name: str) -> str:
        """The final path of ``name`` (for messages and for commands that print it)."""
        dirs, base = _split(name)
        return os.path.join(self.path, *dirs, base)

    # -- internals -----------------------------------------------------------------------------
    def _fail(self, what: str, exc: OSError, *, publishing: bool = False) -> OutputError:
        reason = exc.strerror or errno.errorcode.get(exc.errno or 0, str(exc))
        if publishing:  # some files may already be in place (each one whole)
            return OutputError(f"{_show(self.path)}: cannot {what}: {reason}; the files already "
                               "renamed are complete, the certificate was not published and "
                               "the other earlier outputs are intact")
        return OutputError(f"{_show(self.path)}: cannot {what}: {reason}; nothing of this run "
                           "was published and earlier outputs are intact")

    def _root(self) -> int:
        if self._root_fd is None:
            try:
                try:
                    self._root_fd = os.open(self.path, os.O_RDONLY | os.O_DIRECTORY)
                except FileNotFoundError:
                    os.makedirs(self.path, exist_ok=True)
                    self._created_root = True
                    self._root_fd = os.open(self.path, os.O_RDONLY | os.O_DIRECTORY)
            except OSError as exc:
                raise self._fail("use it as the output directory", exc) from None
            self._sweep(self._root_fd)
        return self._root_fd

    def _dir(self, dirs: tuple[str, ...]) -> int:
        if dirs in self._dir_fds:
            return self._dir_fds[dirs]
        parent = self._root() if not dirs[:-1] else self._dir(dirs[:-1])
        if not dirs:
            return parent
        comp = dirs[-1]
        try:
            try:
                fd = os.open(comp, _DIR_FLAGS, dir_fd=parent)
            except FileNotFoundError:
                os.mkdir(comp, 0o777, dir_fd=parent)
                self._created.append((dirs[:-1], comp))
                fd = os.open(comp, _DIR_FLAGS, dir_fd=parent)
        except OSError as exc:
            if exc.errno in (errno.ELOOP, errno.ENOTDIR):
                raise OutputError(f"{_show(self.path)}: {_show('/'.join(dirs))} is a symlink or "
                                  "not a directory; refusing to write through it") from None
            raise self._fail(f"create {_show('/'.join(dirs))}", exc) from None
        self._dir_fds[dirs] = fd
        self._sweep(fd)
        return fd

    @staticmethod
    def _sweep(dir_fd: int) -> None:
        """Remove staged files of dead processes (left by kill -9); never anything else."""
        with contextlib.suppress(OSError):
            for entry in os.listdir(dir_fd):
                if not entry.startswith(TEMP_PREFIX):
                    continue
                pid_text = entry[len(TEMP_PREFIX):].split("-", 1)[0]
                if pid_text.isdigit() and not _pid_alive(int(pid_text)):
                    with contextlib.suppress(OSError):
                        os.unlink(entry, dir_fd=dir_fd)

    def _stage(self, name: str, data: bytes, *, last: bool) -> None:
        if not self._active:
            raise RuntimeError("OutputDir writes happen inside its with-block")
        dirs, base = _split(name)
        key = "/".join((*dirs, base))
        if key in self._staged or key in self._last:
            raise OutputError(f"output {_show(key)} written twice in one run")
        dir_fd = self._dir(dirs)
        tmp = f"{TEMP_PREFIX}{os.getpid()}-{os.urandom(6).hex()}"
        try:
            fd = os.open(tmp, _FILE_FLAGS, 0o666, dir_fd=dir_fd)
        except OSError as exc:
            raise self._fail(f"create a file for {_show(key)}", exc) from None
        staged = _Staged(dir_fd, tmp, base, key)
        (self._last if last else self._staged)[key] = staged
        try:
            try:
                view = memoryview(data)
                while view:
                    n = os.write(fd, view[:_CHUNK])
                    view = view[n:]
                os.fsync(fd)
            finally:
                os.close(fd)
        except OSError as exc:
            raise self._fail(f"write {_show(key)}", exc) from None

    def _commit(self) -> None:
        try:
            for key, st in self._last.items():
                # An old certificate must not vouch for a mixture of old and new files.
                try:
                    os.unlink(st.final, dir_fd=st.dir_fd)
                except FileNotFoundError:
                    pass
                except IsADirectoryError:
                    raise OutputError(f"{_show(self.path)}: {_show(key)} is a directory") from None
            self._fsync_dirs()
            for group in (self._staged, self._last):
                for key in list(group):
                    st = group[key]
                    os.replace(st.tmp, st.final, src_dir_fd=st.dir_fd, dst_dir_fd=st.dir_fd)
                    del group[key]
                self._fsync_dirs()
        except OSError as exc:
            self._remove_temps()
            if isinstance(exc, OutputError):
                raise
            raise self._fail("publish the outputs", exc, publishing=True) from None
        except BaseException:
            self._remove_temps()
            raise
        self._committed = True

    def _fsync_dirs(self) -> None:
        fds = {st.dir_fd for g in (self._staged, self._last) for st in g.values()}
        fds.update(self._dir_fds.values())
        if self._root_fd is not None:
            fds.add(self._root_fd)
        for fd in fds:
            with contextlib.suppress(OSError):  # some file systems refuse fsync on directories
                os.fsync(fd)

    def _remove_temps(self) -> None:
        for group in (self._staged, self._last):
            for st in group.values():
                with contextlib.suppress(OSError):
                    os.unlink(st.tmp, dir_fd=st.dir_fd)
            group.clear()

    def _abort(self) -> None:
        self._remove_temps()
        # Directories this run created are removed again when empty: an aborted run leaves the
        # file system as it found it.
        for parent, comp in reversed(self._created):
            parent_fd = self._dir_fds.get(parent) if parent else self._root_fd
            if parent_fd is not None:
                with contextlib.suppress(OSError):
                    os.rmdir(comp, dir_fd=parent_fd)
        if self._created_root:
            self._close()
            with contextlib.suppress(OSError):
                os.rmdir(self.path)

    def _close(self) -> None:
        for fd in self._dir_fds.values():
            with contextlib.suppress(OSError):
                os.close(fd)
        self._dir_fds.clear()
        if self._root_fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._root_fd)
            self._root_fd = None


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM raises KeyboardInterrupt, so OutputDir cleans up as on Ctrl-C.

    Does nothing outside the main thread (Python delivers signals to the main thread only).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def _handler(signum: int, frame: FrameType | None) -> None:
        raise KeyboardInterrupt(f"signal {signum}")

    previous = signal.signal(signal.SIGTERM, _handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
