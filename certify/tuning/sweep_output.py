"""Outputs of ``certify sweep``: CSV, JSON and a PNG figure (matplotlib, imported lazily)."""

from __future__ import annotations

import csv
import io
import math
from typing import Any

from certify.tuning.sweep import COLUMNS

__all__ = ["csv_text", "sweep_document", "figure_png", "table_text", "LABELS"]

#: axis labels in the paper's notation, by field pointer
LABELS = {
    "/D": r"delay $D$", "/quantizer/Delta": r"quantizer step $\Delta$",
    "/quantizer/M": r"quantizer range $M$", "/design/lambda": r"$\lambda$",
    "/design/sigma": r"$\sigma$", "/design/tau": r"$\tau$", "/design/mu0": r"$\mu_0$",
    "/design/epsilon": r"$\epsilon$", "/design/nu": r"$\nu$", "/design/M_sigma": r"$M_\sigma$",
}


def csv_text(rows: list[dict[str, str]]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(COLUMNS), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    return buf.getvalue()


def sweep_document(source: str, pointer: str, rows: list[dict[str, str]],
                   settings: dict[str, Any]) -> dict[str, Any]:
    return {"format": "certify/sweep@1", "plant": source, "param": pointer,
            "settings": settings, "columns": list(COLUMNS), "rows": rows}


def table_text(pointer: str, rows: list[dict[str, str]]) -> str:
    head = f"{pointer:>12}  {'verdict':13} {'threshold':>12} {'rate':>10} {'T':>10} " \
           f"{'Omega':>10} {'lambda':>10} {'coarsest':>12} {'emp/cert':>10}"
    lines = [head]
    for r in rows:
        lines.append(f"{r['value']:>12}  {r['verdict']:13} {r['threshold']:>12} {r['rate']:>10} "
                     f"{r['T']:>10} {r['Omega']:>10} {r['lambda']:>10} "
                     f"{r['coarsest_threshold']:>12} {r['empirical_over_certified']:>10}")
    return "\n".join(lines) + "\n"


def _col(rows: list[dict[str, str]], name: str) -> list[float]:
    return [float(r[name]) if r[name] else math.nan for r in rows]


def figure_png(pointer: str, rows: list[dict[str, str]], log_x: bool, title: str) -> bytes:
    """Three panels against the swept field: the largest Delta/M (certified at the tuned design,
    certified by the coarsest design, empirical; log scale), the rate |ln Omega|/T, and lambda (log
    scale) with the conservatism ratio when measured."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = [float(r["value"]) for r in rows]
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(13, 4.0), constrained_layout=True)
    xl = LABELS.get(pointer, pointer)
    a1.semilogy(x, _col(rows, "certified_Delta_over_M"), "o-", ms=3,
                label=r"certified, design tuned for rate")
    a1.semilogy(x, _col(rows, "coarsest_Delta_over_M"), "s-", ms=3,
                label=r"certified, coarsest over $\lambda,\sigma,\epsilon,\nu$")
    emp = _col(rows, "empirical_Delta_over_M")
    if any(not math.isnan(v) for v in emp):
        a1.semilogy(x, emp, "^-", ms=3, label=r"empirical: switched law converges (simulation)")
    a1.set_xlabel(xl)
    a1.set_ylabel(r"largest quantizer step $\Delta/M$")
    a1.legend(fontsize=7)
    a2.plot(x, _col(rows, "rate"), "o-", ms=3)
    a2.set_xlabel(xl)
    a2.set_ylabel(r"certified rate $|\ln\Omega|/T$")
    a3.semilogy(x, _col(rows, "lambda"), "o-", ms=3, label=r"$\lambda$, tuned for rate")
    if any(not math.isnan(v) for v in _col(rows, "coarsest_lambda")):
        a3.semilogy(x, _col(rows, "coarsest_lambda"), "s-", ms=3,
                    label=r"$\lambda$, coarsest design")
    a3.legend(fontsize=7, loc="upper left")
    a3.set_xlabel(xl)
    a3.set_ylabel(r"$\lambda$")
    cons = _col(rows, "empirical_over_certified")
    if any(not math.isnan(v) for v in cons):
        b3 = a3.twinx()
        b3.semilogy(x, cons, "^--", ms=3, color="tab:red", label="empirical / certified")
        b3.set_ylabel("conservatism: empirical / certified", color="tab:red")
    for a in (a1, a2, a3):
        a.grid(True, which="both", alpha=0.3)
        if log_x:
            a.set_xscale("log")
    fig.suptitle(title, fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=200, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()
