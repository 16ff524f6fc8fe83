"""``summary.json``, ``summary.md`` and the plots of a campaign, from its rows alone.

Everything here is a pure function of the sorted rows (no timings, no host names), so a
resumed, a parallel and a serial campaign over the same (seed, cases) summarize identically.
Plots (matplotlib, imported only here, Agg backend, PNG at 200 dpi, labelled axes):

- ``plots/max_ratio_hist.png``: histogram of log10 max_ratio per claim (applicable claims);
- ``plots/verdicts.png``: the check's verdict counts and each claim's status counts;
- ``plots/violations.png``: every case at (log10 N0, log10 Delta/M), violations marked, to see
  where they cluster.
"""

from __future__ import annotations

import io
import math
import multiprocessing
import statistics
import threading
from collections.abc import Callable
from typing import Any

from certify.campaign.store import Row
from certify.render.escape import md_safe

__all__ = ["summarize", "summary_markdown", "plots", "CLAIMS", "DPI"]

CLAIMS = ("thm_bound_printed", "thm_bound_corrected", "lemma1_t0", "lemma1_at_t0",
          "lemma2_interval", "bound_i2", "no_saturation", "equivalence")
#: every status of certify validate (certify.validate.ClaimStatus), in the summary's order
STATUSES = ("holds", "violated", "within-error", "not-applicable")
DPI = 200


def _log10(x: Any) -> float | None:
    if isinstance(x, (int, float)) and x > 0 and math.isfinite(x):
        return math.log10(x)
    return None


def summarize(rows: list[Row], campaign: dict[str, Any]) -> dict[str, Any]:
    verdicts: dict[str, int] = {}
    claims: dict[str, dict[str, Any]] = {}
    for cid in CLAIMS:
        claims[cid] = {s: 0 for s in STATUSES}
    ratios: dict[str, list[tuple[float, int]]] = {c: [] for c in CLAIMS}
    findings = []
    errors = 0
    for r in rows:
        if r.get("error"):
            errors += 1
        v = r.get("verdict") or "error"
        verdicts[v] = verdicts.get(v, 0) + 1
        for c in r.get("claims", []):
            if c["id"] not in claims:
                continue
            claims[c["id"]][c["status"]] = claims[c["id"]].get(c["status"], 0) + 1
            if c["status"] != "not-applicable" and _log10(c["max_ratio"]) is not None:
                ratios[c["id"]].append((float(c["max_ratio"]), int(r["index"])))
        if r.get("finding"):
            f = r["finding"]
            findings.append({"index": r["index"], "claim": f["claim"], "file": f["file"],
                             "violated": f["violated"], "horizon": f["horizon"],
                             "N0": r.get("N0"), "Delta_over_M": r.get("Delta_over_M")})
    for cid, rs in ratios.items():
        if rs:
            top = max(rs)
            claims[cid]["max_ratio_max"] = float(f"{top[0]:.6g}")
            claims[cid]["max_ratio_max_index"] = top[1]
            claims[cid]["max_ratio_median"] = float(f"{statistics.median(x for x, _ in rs):.6g}")
    return {"format": "certify/campaign-summary@1", "campaign": campaign, "cases": len(rows),
            "errors": errors, "verdicts": dict(sorted(verdicts.items())), "claims": claims,
            "findings": findings}


def summary_markdown(s: dict[str, Any]) -> str:
    c = s["campaign"]
    src = (f"plant `{md_safe(str(c.get('plant_name', '')))}`" if c.get("plant_sha256")
           else f"profile `{md_safe(str(c.get('profile')))}`")
    lines = [f"# Campaign: {s['cases']} cases, seed {c['seed']}, {src}", "",
             "Each case: `certify check`, then the paper's claims along the simulated switched "
             "law (`certify validate`). Float estimates; a claim holds, or is violated, only "
             "beyond the simulation's error estimate; within it, it is `within-error` "
             "(undecided at this dt, not a finding).", "",
             "| check verdict | cases |", "|---|---|"]
    lines += [f"| {md_safe(k)} | {v} |" for k, v in s["verdicts"].items()]
    lines += ["", f"Input or evaluation errors: {s['errors']}", "",
              "| claim | holds | violated | within error | not applicable | largest max_ratio "
              "(case) | median |", "|---|---|---|---|---|---|---|"]
    for cid, d in s["claims"].items():
        top = (f"{d['max_ratio_max']:.4g} (#{d['max_ratio_max_index']})"
               if "max_ratio_max" in d else "–")
        med = f"{d['max_ratio_median']:.4g}" if "max_ratio_median" in d else "–"
        lines.append(f"| `{cid}` | {d['holds']} | {d['violated']} | {d['within-error']} | "
                     f"{d['not-applicable']} | {top} | {med} |")
    lines += ["", f"## Findings ({len(s['findings'])})", ""]
    if not s["findings"]:
        lines.append("No claim was violated.")
    else:
        lines += ["Each file is a shrunk plant that reproduces the violation with the command "
                  "shown.", "", "| case | claim | N0 | Delta/M | reproduce |",
                  "|---|---|---|---|---|"]
        for f in s["findings"]:
            h = f" --horizon {f['horizon']:.6g}" if f["horizon"] is not None else ""
            n0 = f"{f['N0']:.3g}" if f["N0"] is not None else "–"
            dm = f"{f['Delta_over_M']:.3g}" if f["Delta_over_M"] is not None else "–"
            lines.append(f"| {f['index']} | `{f['claim']}` | {n0} | {dm} | "
                         f"`certify validate {f['file']}{h}` |")
    lines += ["", "Plots: `plots/max_ratio_hist.png`, `plots/verdicts.png`, "
              "`plots/violations.png`.", ""]
    return "\n".join(lines)


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _hist_png(rows: list[Row]) -> bytes:
    plt = _pyplot()
    fig, axes = plt.subplots(2, 4, figsize=(14, 6), constrained_layout=True)
    for ax, cid in zip(axes.flat, CLAIMS, strict=True):
        vals = [v for r in rows for c in r.get("claims", []) if c["id"] == cid
                and c["status"] != "not-applicable"
                for v in [_log10(c["max_ratio"])] if v is not None]
        ax.hist(vals, bins=30, color="tab:blue")
        ax.axvline(0.0, color="tab:red", lw=1, ls="--")
        ax.set_title(cid, fontsize=9)
        ax.set_xlabel("log10 max_ratio (lhs/rhs)")
        ax.set_ylabel("cases")
    out = _png(fig)
    plt.close(fig)
    return out


def _verdicts_png(rows: list[Row]) -> bytes:
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    vc: dict[str, int] = {}
    for r in rows:
        k = r.get("verdict") or "error"
        vc[k] = vc.get(k, 0) + 1
    a1.bar(list(vc), list(vc.values()), color="tab:gray")
    a1.set_xlabel("check verdict")
    a1.set_ylabel("cases")
    x = range(len(CLAIMS))
    bottom = [0] * len(CLAIMS)
    for st, color in zip(STATUSES, ("tab:green", "tab:red", "tab:orange", "tab:gray"),
                         strict=True):
        h = [sum(1 for r in rows for c in r.get("claims", []) if c["id"] == cid
                 and c["status"] == st) for cid in CLAIMS]
        a2.bar(x, h, bottom=bottom, color=color, label=st)
        bottom = [b + v for b, v in zip(bottom, h, strict=True)]
    a2.set_xticks(list(x), CLAIMS, rotation=30, ha="right", fontsize=8)
    a2.set_xlabel("claim")
    a2.set_ylabel("cases")
    a2.legend()
    out = _png(fig)
    plt.close(fig)
    return out


def _violations_png(rows: list[Row]) -> bytes:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    ok = [(_log10(r.get("N0")), _log10(r.get("Delta_over_M"))) for r in rows
          if not r.get("finding")]
    bad = [(_log10(r.get("N0")), _log10(r.get("Delta_over_M"))) for r in rows
           if r.get("finding")]
    for pts, color, marker, label in ((ok, "tab:blue", "o", "no violation"),
                                      (bad, "tab:red", "x", "violation")):
        xs = [a for a, b in pts if a is not None and b is not None]
        ys = [b for a, b in pts if a is not None and b is not None]
        if xs:
            ax.scatter(xs, ys, c=color, marker=marker, s=14, label=label)
    ax.set_xlabel("log10 N0 = log10(|X0| + ||u0||_inf)")
    ax.set_ylabel("log10 Delta/M")
    ax.set_title("where violations cluster")
    ax.legend()
    out = _png(fig)
    plt.close(fig)
    return out


#: (file name, renderer) of every plot; the first (the largest) is drawn by the caller
PLOTS: tuple[tuple[str, Callable[[list[Row]], bytes]], ...] = (
    ("plots/max_ratio_hist.png", _hist_png),
    ("plots/verdicts.png", _verdicts_png),
    ("plots/violations.png", _violations_png),
)


def _child(fn: Callable[[list[Row]], bytes], rows: list[Row], conn: Any) -> None:
    conn.send_bytes(fn(rows))
    conn.close()


def _forked(rows: list[Row]) -> dict[str, bytes]:
    """The plots drawn concurrently: every plot but the first in a forked child (which
    inherits ``rows`` and matplotlib, nothing pickled but the PNG bytes).  A child that fails
    is drawn again here: the bytes do not depend on where a plot was drawn."""
    ctx = multiprocessing.get_context("fork")
    kids = []
    for name, fn in PLOTS[1:]:
        r, w = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_child, args=(fn, rows, w), daemon=True)
        proc.start()
        w.close()
        kids.append((name, fn, proc, r))
    out = {PLOTS[0][0]: PLOTS[0][1](rows)}
    for name, fn, proc, r in kids:
        try:
            out[name] = r.recv_bytes()
        except (EOFError, OSError):
            out[name] = fn(rows)
        finally:
            r.close()
            proc.join()
    return out


def plots(rows: list[Row], workers: int = 1) -> dict[str, bytes]:
    """name -> PNG bytes.  ``workers`` > 1: drawn concurrently in forked processes (where
    fork exists and this process runs no other thread: forking a threaded process may
    deadlock), which halves the campaign's serial tail on 2 cores; same bytes either way."""
    _pyplot()  # imported once, before any fork
    if workers > 1 and "fork" in multiprocessing.get_all_start_methods() \
            and threading.active_count() == 1:
        out = _forked(rows)
    else:
        out = {name: fn(rows) for name, fn in PLOTS}
    return {name: out[name] for name, _ in PLOTS}
