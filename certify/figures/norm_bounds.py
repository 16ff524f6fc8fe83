"""The norm against the theorem's bounds: |X| + ||u||_inf on a log axis with the printed bound
(eq. stability_result_u / stability_result_uinput), the corrected bound (errata E4), the zoom
mu(t) M Mbar, the zoom switches and t0 marked -- the figure the paper should have had.

matplotlib is imported inside :func:`norm_bounds_figure` only (never on the check path).
"""

from __future__ import annotations

import io
import math
import textwrap
from typing import Literal

import numpy as np

from certify.figures.labels import TIME_LABEL, t0_label
from certify.validate.run import ValidationCurves

__all__ = ["norm_bounds_figure", "plain_title", "FIGSIZE"]

#: single-column width (3.5 in) of a two-column paper; the legend sits below the axes
FIGSIZE = (3.5, 3.4)


def _positive(y: np.ndarray) -> np.ndarray:
    """NaN where y <= 0 or not finite (a log axis cannot show them)."""
    out: np.ndarray = np.where(np.isfinite(y) & (y > 0), y, np.nan)
    return out


def plain_title(text: str, width: int = 60) -> str:
    """User text made safe for a matplotlib title: control characters dropped, ``$`` escaped
    (matplotlib would read mathtext between dollars), at most two lines of ``width``."""
    clean = "".join(ch if ch.isprintable() else " " for ch in text).strip()
    lines = textwrap.wrap(clean, width)[:2]
    if len(lines) == 2 and len(" ".join(lines)) < len(" ".join(clean.split())):
        lines[1] = lines[1][: width - 1] + "\u2026"
    return "\n".join(lines).replace("$", r"\$")


def norm_bounds_figure(curves: ValidationCurves, theorem: int, title: str = "",
                       fmt: Literal["png", "pdf"] = "png", dpi: int = 300) -> bytes:
    """The figure as PNG (``dpi`` >= 200) or vector PDF bytes (deterministic: no metadata
    timestamps).  ``title`` is plain text (see :func:`plain_title`), never mathtext."""
    if fmt not in ("png", "pdf"):
        raise ValueError(f"fmt = {fmt!r}: 'png' or 'pdf'")
    if fmt == "png" and dpi < 200:
        raise ValueError(f"dpi = {dpi}: at least 200 for print")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    gamma = r"\gamma" if theorem == 1 else r"\bar{\gamma}"
    with plt.rc_context({"font.size": 7, "axes.titlesize": 7, "legend.fontsize": 5.5,
                         "lines.linewidth": 1.0, "svg.hashsalt": "certify",
                         "pdf.fonttype": 42}):
        fig, ax = plt.subplots(figsize=FIGSIZE, constrained_layout=True)
        t = curves.t
        ax.semilogy(t, _positive(curves.norm), color="black", lw=1.1,
                    label=r"$|X(t)|+\|u(t)\|_\infty$ (simulated)")
        if curves.printed_bound is not None:
            ax.semilogy(t, _positive(curves.printed_bound), color="tab:red", ls="--",
                        label=rf"${gamma}\,N_0^{{p}}\,e^{{(\ln\Omega/T)\,t}}$ (printed)")
        if curves.corrected_bound is not None:
            ax.semilogy(t, _positive(curves.corrected_bound), color="tab:blue", ls=":",
                        lw=1.4, label=r"corrected bound (errata E4)")
        if curves.mu_M_Mbar is not None:
            ax.semilogy(t, _positive(curves.mu_M_Mbar), color="tab:green", lw=0.8,
                        drawstyle="steps-post", label=r"$\mu(t)\,M\,\overline{M}$")
        zoom_in = [v for v in curves.zoom_in_times if v > curves.t0] if not math.isnan(
            curves.t0) else []
        for j, v in enumerate(zoom_in):
            ax.axvline(v, color="0.55", lw=0.5, ls="-.",
                       label=r"zoom in: $t_0+(i-1)T$" if j == 0 else None)
        if not math.isnan(curves.t0):
            ax.axvline(curves.t0, color="tab:purple", lw=0.8, ls="-",
                       label=t0_label(curves.t0))
        ax.set_xlabel(TIME_LABEL)
        ax.set_ylabel(r"$|X(t)|+\|u(t)\|_\infty$ (state units)")
        ax.set_xlim(float(t[0]), float(t[-1]))
        ax.grid(True, which="major", alpha=0.3, lw=0.4)
        fig.legend(loc="outside lower center", ncols=2, frameon=False)
        if title:
            ax.set_title(plain_title(title))
        buf = io.BytesIO()
        meta = {"Software": None} if fmt == "png" else {"Creator": None, "Producer": None,
                                                         "CreationDate": None}
        fig.savefig(buf, format=fmt, dpi=dpi, metadata=meta)
        plt.close(fig)
    return buf.getvalue()
