"""Every generated .tex compiles with pdflatex -no-shell-escape, and page 1 is not blank.

CI (.ci/run) installs a minimal TeX Live when pdflatex is absent; on a machine without it this
test is skipped and says so (the only accepted reason to skip).
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from certify.report.pdf import PDFLATEX_ARGS, compile_pdf
from certify.report.render import Format
from tests.reference.report_examples import EXAMPLES, rendered

PDFLATEX = shutil.which("pdflatex")
PDFTOPPM = shutil.which("pdftoppm")
needs_tex = pytest.mark.skipif(
    PDFLATEX is None or PDFTOPPM is None,
    reason="pdflatex/pdftoppm not installed (CI's .ci/run installs texlive-latex-base, "
           "texlive-latex-recommended, texlive-fonts-recommended, poppler-utils)")

FRAGMENT_HOST = r"""\documentclass{article}
\usepackage[margin=2cm]{geometry}
\usepackage{amsmath,amssymb,array,booktabs,longtable,graphicx}
\begin{document}
\input{report-fragment}
\end{document}
"""


def ink_fraction(pdf: bytes, tmp: Path) -> float:
    """Share of non-white pixels of page 1 rendered at 50 dpi (grey)."""
    (tmp / "page.pdf").write_bytes(pdf)
    assert PDFTOPPM is not None
    subprocess.run([PDFTOPPM, "-gray", "-r", "50", "-f", "1", "-l", "1", "-singlefile",
                    "page.pdf", "page"], cwd=tmp, check=True, capture_output=True)
    raw = (tmp / "page.pgm").read_bytes()
    # binary PGM: "P5\n<w> <h>\n<max>\n" then w*h bytes
    parts = raw.split(b"\n", 3)
    w, h = (int(x) for x in parts[1].split())
    pix = np.frombuffer(parts[3][: w * h], dtype=np.uint8)
    return float(np.mean(pix < 200))


@needs_tex
@pytest.mark.parametrize("stem", EXAMPLES)
def test_standalone_compiles_and_page1_has_ink(stem: str, tmp_path: Path) -> None:
    assert PDFLATEX is not None
    res = compile_pdf(rendered(stem, Format.TEX), {}, PDFLATEX)
    assert res.pdf is not None, res.message
    assert res.pdf.startswith(b"%PDF")
    ink = ink_fraction(res.pdf, tmp_path)
    assert ink > 0.01, f"page 1 is (nearly) blank: {ink:.4f} of pixels dark"


@needs_tex
@pytest.mark.parametrize("stem", ["paper_as_printed", "input_theorem2_holds"])
def test_fragment_compiles_inside_a_host_document(stem: str, tmp_path: Path) -> None:
    assert PDFLATEX is not None
    (tmp_path / "report-fragment.tex").write_text(rendered(stem, Format.FRAGMENT))
    (tmp_path / "host.tex").write_text(FRAGMENT_HOST)
    for _ in range(2):
        proc = subprocess.run([PDFLATEX, *PDFLATEX_ARGS, "host.tex"], cwd=tmp_path,
                              capture_output=True, check=False)
        assert proc.returncode == 0, proc.stdout.decode(errors="replace")[-2000:]
    assert ink_fraction((tmp_path / "host.pdf").read_bytes(), tmp_path) > 0.01


def test_broken_latex_is_reported_in_one_line() -> None:
    if PDFLATEX is None:
        pytest.skip("pdflatex not installed")
    res = compile_pdf("\\documentclass{article}\\begin{document}\\undefinedmacro\\end{document}",
                      {}, PDFLATEX)
    assert res.pdf is None and res.message.startswith("!") and "\n" not in res.message


def test_ci_installs_tex_when_missing_and_ends_with_make_test() -> None:
    from tests.reference.report_examples import ROOT

    script = (ROOT / ".ci" / "run").read_text()
    lines = [ln for ln in script.splitlines() if ln.strip()]
    assert lines[-1] == "make test"
    for pkg in ("texlive-latex-base", "texlive-latex-recommended", "texlive-fonts-recommended",
                "poppler-utils"):
        assert pkg in script
    assert "command -v pdflatex" in script
