"""Closed-loop trajectories: the norm with mu(t) M Mbar, the zoom mu(t), the states and U.

One module for ``certify simulate --plot``, ``certify reproduce paper`` and the reports' figures.
Time is in the plant's time unit (seconds in the paper's example).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from certify.figures.export import new_figure, pdf_bytes, png_bytes
from certify.figures.labels import TIME_LABEL, t0_label
from certify.simulate.run import Trajectories

__all__ = ["norm_panel", "mu_panel", "states_panel", "closed_loop_figure",
           "closed_loop_png", "figure_bytes"]


def _events(ax: Any, tr: Trajectories, b: int) -> None:
    """t0 as a labelled vertical line; the switch times of mu as ticks along the bottom."""
    t0 = float(tr.t0[b])
    if not math.isnan(t0):
        ax.axvline(t0, color="0.35", lw=0.8, ls=":", label=t0_label(t0))
    sw = tr.switch_times[b] if b < len(tr.switch_times) else []
    if sw:
        ax.plot(sw, [0.0] * len(sw), ls="none", marker="|", ms=6, color="tab:purple",
                transform=ax.get_xaxis_transform(), clip_on=False,
                label=f"switches of $\\mu$ ({len(sw)})")


def norm_panel(ax: Any, tr: Trajectories, b: int = 0, mbar_line: float | None = None) -> None:
    norm = np.where(tr.norm[b] > 0, tr.norm[b], np.nan)
    ax.semilogy(tr.t, norm, color="tab:blue", label=r"$|X(t)|+\|u(t)\|_\infty$")
    if mbar_line is not None:
        ax.semilogy(tr.t, tr.mu[b] * mbar_line, "--", color="tab:red",
                    label=r"$\mu(t)\, M\, \overline{M}$")
    _events(ax, tr, b)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel(r"$|X(t)|+\|u(t)\|_\infty$ (log)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="best")


def mu_panel(ax: Any, tr: Trajectories, b: int = 0) -> None:
    mu = np.where(tr.mu[b] > 0, tr.mu[b], np.nan)
    ax.semilogy(tr.t, mu, drawstyle="steps-post", color="tab:green", label=r"$\mu(t)$")
    _events(ax, tr, b)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel(r"zoom $\mu(t)$ (log)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="best")


def _spans_decades(values: Any) -> float | None:
    """A symlog threshold (the initial level) when the curves' peak exceeds their initial
    level by more than two decades, so a blow-up does not flatten the rest (else None)."""
    a = np.abs(values)
    a = np.where(np.isfinite(a), a, 0.0)
    if a.size == 0 or a.ndim != 2:
        return None
    start = a[:, : max(1, a.shape[1] // 100)]
    base = float(np.max(start))
    peak = float(np.max(a))
    if base > 0 and peak > 100 * base:
        return base
    return None


def states_panel(ax: Any, tr: Trajectories, b: int = 0) -> None:
    n = tr.X.shape[2]
    for i in range(n):
        ax.plot(tr.t, tr.X[b, :, i], label=f"$X_{{{i + 1}}}(t)$")
    ax.plot(tr.t, tr.U[b], lw=0.9, color="0.25", label=r"$U(t)=u(D,t)$")
    thr = _spans_decades(np.vstack([tr.X[b].T, tr.U[b][None, :]]))
    if thr is not None:
        ax.set_yscale("symlog", linthresh=thr, linscale=1.5)
        ax.set_ylabel(r"$X_i(t)$, $U(t)$ (symlog)")
    else:
        ax.set_ylabel(r"$X_i(t)$, $U(t)$")
    _events(ax, tr, b)
    ax.set_xlabel(TIME_LABEL)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")


def closed_loop_figure(tr: Trajectories, title: str, b: int = 0,
                       mbar_line: float | None = None) -> Any:
    """Laid out like the paper's Figs. 2-4: the norm (log) beside the states and U.  ``title``
    is plain text (a plant name may contain ``$``: never read as mathtext)."""
    from certify.figures.norm_bounds import plain_title

    fig, (ax1, ax2) = new_figure(2, 2.8)
    norm_panel(ax1, tr, b, mbar_line)
    states_panel(ax2, tr, b)
    fig.suptitle(plain_title(title, 100), fontsize=8)
    return fig


def closed_loop_png(tr: Trajectories, title: str, b: int = 0,
                    mbar_line: float | None = None) -> bytes:
    return png_bytes(closed_loop_figure(tr, title, b, mbar_line))


def figure_bytes(kind: str, tr: Trajectories, vector: bool, b: int = 0,
                 mbar_line: float | None = None) -> bytes:
    """One single-column panel (``norm``, ``mu`` or ``states``) as PDF (vector) or PNG."""
    fig, (ax,) = new_figure(1, 2.4)
    if kind == "norm":
        norm_panel(ax, tr, b, mbar_line)
    elif kind == "mu":
        mu_panel(ax, tr, b)
    elif kind == "states":
        states_panel(ax, tr, b)
    else:
        raise ValueError(f"unknown figure kind {kind!r}")
    return pdf_bytes(fig) if vector else png_bytes(fig)
