"""Compile a LaTeX report with pdflatex: no shell escape, reading and writing only inside a
temporary directory, reproducible output (fixed dates, no trailer id)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["PdfResult", "pdflatex_path", "compile_pdf", "PDFLATEX_ARGS"]

#: How every report is compiled (the tests compile with the same arguments).
PDFLATEX_ARGS = ("-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error")
_TIMEOUT_S = 120


@dataclass(frozen=True)
class PdfResult:
    pdf: bytes | None  # None when the compilation failed
    message: str  # one line: the first TeX error, or "" on success


def pdflatex_path() -> str | None:
    return shutil.which("pdflatex")


def _env() -> dict[str, str]:
    env = dict(os.environ)
    # Paranoid file access: TeX may open files only below the working directory (and its own
    # installation); dates are fixed so that two runs give the same PDF.
    env.update(openin_any="p", openout_any="p", shell_escape="f", SOURCE_DATE_EPOCH="0",
               FORCE_SOURCE_DATE="1")
    return env


def _first_error(log: str) -> str:
    for line in log.splitlines():
        if line.startswith("!"):
            return line[:200]
    return "pdflatex failed (no error line in the log)"


def compile_pdf(tex: str, files: Mapping[str, bytes], exe: str) -> PdfResult:
    """Compile ``tex`` (as report.tex) beside ``files`` (figures) twice (longtable widths)."""
    with tempfile.TemporaryDirectory(prefix="certify-report-") as tmp:
        for name, data in files.items():
            with open(os.path.join(tmp, name), "wb") as f:
                f.write(data)
        with open(os.path.join(tmp, "report.tex"), "w", encoding="utf-8") as f:
            f.write(tex)
        for _ in range(2):
            try:
                proc = subprocess.run(  # noqa: S603 - fixed arguments, no shell
                    [exe, *PDFLATEX_ARGS, "report.tex"], cwd=tmp, env=_env(),
                    stdin=subprocess.DEVNULL, capture_output=True, timeout=_TIMEOUT_S,
                    check=False)
            except subprocess.TimeoutExpired:
                return PdfResult(None, f"pdflatex did not finish within {_TIMEOUT_S} s")
            if proc.returncode != 0:
                log_path = os.path.join(tmp, "report.log")
                log = ""
                if os.path.exists(log_path):
                    with open(log_path, encoding="utf-8", errors="replace") as f:
                        log = f.read()
                return PdfResult(None, _first_error(log or proc.stdout.decode(errors="replace")))
        with open(os.path.join(tmp, "report.pdf"), "rb") as f:
            return PdfResult(f.read(), "")
