"""Saving figures: PNG at 200 dpi (Markdown), vector PDF (LaTeX); deterministic bytes."""

from __future__ import annotations

import io
from typing import Any, Final, cast

__all__ = ["PNG_DPI", "COLUMN_WIDTH_IN", "new_figure", "png_bytes", "pdf_bytes"]

#: Raster resolution of every PNG figure.
PNG_DPI: Final = 200
#: Width of a single-column figure (inches), the size at which labels must stay readable.
COLUMN_WIDTH_IN: Final = 3.5

_RC: Final[dict[str, Any]] = {
    "font.size": 8, "axes.labelsize": 8, "legend.fontsize": 7, "xtick.labelsize": 7,
    "ytick.labelsize": 7, "axes.titlesize": 8, "lines.linewidth": 1.1,
    "svg.hashsalt": "certify", "pdf.compression": 6, "pdf.fonttype": 42}


def new_figure(ncols: int = 1, height_in: float = 2.4) -> tuple[Any, Any]:
    """A figure of ``ncols`` single-column panels side by side (matplotlib, Agg backend)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cast(Any, matplotlib.rcParams).update(_RC)
    fig, axes = plt.subplots(1, ncols, figsize=(COLUMN_WIDTH_IN * ncols, height_in),
                             constrained_layout=True, squeeze=False)
    return fig, list(axes[0])


def _save(fig: Any, fmt: str, **kw: Any) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=fmt, **kw)
    finally:
        plt.close(fig)
    return buf.getvalue()


def png_bytes(fig: Any, dpi: int = PNG_DPI) -> bytes:
    return _save(fig, "png", dpi=dpi, metadata={"Software": None})


def pdf_bytes(fig: Any) -> bytes:
    return _save(fig, "pdf", metadata={"Creator": None, "Producer": None, "CreationDate": None})
