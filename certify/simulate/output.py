"""Serialising a simulation: the JSON summary, the compressed .npz time series, PNG figures."""

from __future__ import annotations

import io
import json
import math
from dataclasses import asdict
from typing import Any

import numpy as np

from certify.simulate.run import Summary, Trajectories

__all__ = ["summary_dict", "summary_json", "npz_bytes", "figure_png"]


def _clean(v: Any) -> Any:
    if isinstance(v, float):
        if math.isnan(v) or math.isinf(v):
            return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return float(f"{v:.12g}")  # fixed digits: deterministic, diffable output
    if isinstance(v, list):
        return [_clean(x) for x in v]
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    return v


def summary_dict(s: Summary, tr: Trajectories, extra: dict[str, Any] | None = None
                 ) -> dict[str, Any]:
    d: dict[str, Any] = asdict(s)
    d["scheme"] = tr.scheme.value
    d["N"] = tr.N
    d["dx"] = tr.dx
    d["constants"] = tr.constants.as_dict() if tr.constants is not None else None
    d["constants_source"] = tr.constants.source if tr.constants is not None else None
    d["mu_fixed"] = tr.mu_fixed
    d["estimate"] = "float simulation (not a proof)"
    if extra:
        d.update(extra)
    return dict(_clean(d))


def summary_json(d: dict[str, Any]) -> str:
    return json.dumps(d, sort_keys=True, indent=2) + "\n"


def npz_bytes(tr: Trajectories, b: int = 0) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(
        buf, t=tr.t, X=tr.X[b], U=tr.U[b], mu=tr.mu[b], norm=tr.norm[b], w_sup=tr.w_sup[b],
        x=np.linspace(0.0, tr.dx * tr.N, tr.N + 1), u_end=tr.u_end[b],
        switch_times=np.array(tr.switch_times[b]), t0=np.array(tr.t0[b]))
    return buf.getvalue()


def figure_png(tr: Trajectories, title: str, b: int = 0, mbar_line: float | None = None) -> bytes:
    """Laid out like the paper's Figs. 2-4 (:func:`certify.figures.trajectory.closed_loop_png`):
    left the norm |X| + ||u||_inf on a log scale (with the dashed switching signal mu(t) M Mbar
    when ``mbar_line`` = M Mbar is given), right the states X_i and the input U(t) = u(D, t)."""
    from certify.figures.trajectory import closed_loop_png

    return closed_loop_png(tr, title, b, mbar_line)
