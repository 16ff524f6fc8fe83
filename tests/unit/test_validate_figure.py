"""The norm-bounds figure (certify/figures/norm_bounds.py)."""

from __future__ import annotations

import struct
import subprocess
import sys
import zlib

import numpy as np
import pytest

from certify.figures.norm_bounds import norm_bounds_figure
from certify.validate import ValidationCurves


def _curves() -> ValidationCurves:
    t = np.linspace(0.0, 10.0, 201)
    return ValidationCurves(t=t, norm=20 * np.exp(-0.5 * t), printed_bound=1e3 * np.exp(-0.2 * t),
                            corrected_bound=2e3 * np.exp(-0.2 * t),
                            mu_M_Mbar=np.where(t < 2, 1.0, 0.5), switch_times=(0.0, 1.0),
                            zoom_in_times=(2.0, 6.0), t0=2.0)


def _png_dpi(png: bytes) -> float:
    """Pixels per inch from the PNG's pHYs chunk (pixels per metre)."""
    i = png.index(b"pHYs")
    ppm_x, _ppm_y, unit = struct.unpack(">IIB", png[i + 4:i + 13])
    assert unit == 1  # metres
    return ppm_x * 0.0254


def test_png_is_print_resolution_and_deterministic() -> None:
    a = norm_bounds_figure(_curves(), 1, "test")
    assert a[:8] == b"\x89PNG\r\n\x1a\n"
    assert _png_dpi(a) >= 200
    w, h = struct.unpack(">II", a[16:24])
    assert w >= 3.5 * 200 and h > 0  # single-column width at >= 200 dpi
    assert norm_bounds_figure(_curves(), 1, "test") == a
    assert zlib.crc32(a) == zlib.crc32(norm_bounds_figure(_curves(), 1, "test"))


def test_pdf_is_vector_and_has_no_timestamp() -> None:
    pdf = norm_bounds_figure(_curves(), 2, fmt="pdf")
    assert pdf.startswith(b"%PDF")
    assert b"CreationDate" not in pdf
    assert b"/Subtype /Image" not in pdf  # lines and text, no raster image


def test_missing_bounds_and_bad_arguments() -> None:
    c = _curves()
    bare = ValidationCurves(t=c.t, norm=c.norm, printed_bound=None, corrected_bound=None,
                            mu_M_Mbar=None, switch_times=(), zoom_in_times=(), t0=float("nan"))
    assert norm_bounds_figure(bare, 1)[:4] == b"\x89PNG"
    with pytest.raises(ValueError, match="fmt"):
        norm_bounds_figure(c, 1, fmt="svg")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="dpi"):
        norm_bounds_figure(c, 1, dpi=100)


def test_matplotlib_is_not_imported_by_validate_or_check() -> None:
    code = ("import sys, certify.validate, certify.check, certify.cli.validate_cmd; "
            "print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_user_title_is_plain_text() -> None:
    from certify.figures.norm_bounds import plain_title

    assert plain_title("cost $x^2$\x1b[31m") == r"cost \$x^2\$ [31m"
    long = plain_title("word " * 40)
    assert long.count("\n") == 1 and long.endswith("\u2026")
    # a title with dollars and backslashes renders (no mathtext parse error)
    assert norm_bounds_figure(_curves(), 1, r"$\frac{$ \\ {") [:4] == b"\x89PNG"
