"""The decision rule of every claim: tightness, worst time, error estimate, status.

A claim is a set of *pieces* (one inequality lhs(t) <= rhs(t) on a set of recorded times, e.g.
one zoom-in interval).  The same pieces are built from the run at the step dt and, when the
error estimate is on, from a second run at dt/2; the error estimate at time t is

    err(t) = 2 |c - f| + 1e-12 (|lhs| + |rhs|) + extra,

|c - f| the difference of the two runs in what the claim compares, in units of gap = lhs - rhs:
|r_dt - r_dt/2| rhs_dt with r = lhs / rhs where both right sides are positive (two runs whose
states drift apart by a factor keep their ratio), |gap_dt - gap_dt/2| otherwise; the factor 2
because the scheme is first order at the quantizer's jumps (the Richardson estimate of the
coarse run's error, |c - f| / (1 - 2^-p), is 2 |c - f| for p = 1 and smaller for p = 2),
1e-12 relative for float rounding, ``extra`` a stated bound (the event's grid for t0; it may be
one-sided: the simulated t0 is late, never early, so that bound counts against a violation
only).  Where the half-step run has no value (past its last sample, or
outside its piece) err is infinite, and such times are not judged at all: the claim is judged
on the times both runs cover (the range and the number left out are stated in the result), and
its status is three-valued on them, like a ball comparison:

- ``violated`` iff some judged time has gap > err (fails beyond the error estimate);
- ``holds`` iff every judged time has gap + err <= 0 (holds beyond the error estimate);
- ``within-error`` otherwise: neither confirmed nor refuted at this resolution;

and "unresolved" (not-applicable) when no applicable time is left.  A claim never holds on a
time whose error estimate is infinite, nor on one where its margin is below the estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from certify.validate.claims import ClaimResult, ClaimStatus

__all__ = ["Piece", "ClaimSides", "decide", "REL_ROUNDING"]

F64 = npt.NDArray[np.float64]
REL_ROUNDING = 1e-12


@dataclass(frozen=True)
class Piece:
    """lhs(t) <= rhs(t) at the times t (premise: the claim's hypothesis holds there)."""

    t: F64
    lhs: F64
    rhs: F64
    premise: npt.NDArray[np.bool_] | None = None  # None: everywhere
    # a stated bound on the float rounding of lhs - rhs at each time, added to the error
    # estimate (None: only the relative REL_ROUNDING (|lhs| + |rhs|))
    rounding: F64 | None = None

    @staticmethod
    def point(t: float, lhs: float, rhs: float) -> Piece:
        return Piece(np.array([t]), np.array([lhs]), np.array([rhs]))


@dataclass(frozen=True)
class ClaimSides:
    """A claim's pieces from one run; ``reason`` says why there are none / why the premise
    failed somewhere."""

    pieces: tuple[Piece, ...]
    extra_error: float = 0.0
    extra_source: str = ""
    # True: extra_error only bounds how far the true lhs may lie *below* the simulated one
    # (the event is seen at the first grid time at or after it), so it counts against a
    # violation but not against "holds"
    extra_one_sided: bool = False
    premise_reason: str = ""
    notes: tuple[str, ...] = field(default=())


def _ratio(lhs: F64, rhs: F64) -> F64:
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        r: F64 = np.where(rhs > 0, lhs / rhs, np.where(lhs > 0, np.inf, np.nan))
    return r


def _half_sides(p: Piece, h: Piece | None) -> tuple[F64, F64]:
    """The half-step run's lhs and rhs at the times of ``p`` (NaN where it has none)."""
    nan: F64 = np.full(p.t.shape, np.nan)
    if h is None or h.t.size == 0:
        return nan, nan
    lhs_h, rhs_h = h.lhs, h.rhs
    if h.premise is not None:
        lhs_h = np.where(h.premise, lhs_h, np.nan)
    if h.t.size == 1 and p.t.size == 1:  # a point claim (t0): its time may differ by a step
        return np.full(p.t.shape, float(lhs_h[0])), np.full(p.t.shape, float(rhs_h[0]))
    lo, hi = float(h.t[0]), float(h.t[-1])
    tol = 1e-9 * max(1.0, abs(hi))
    outside = (p.t < lo - tol) | (p.t > hi + tol)
    sides = []
    for v in (lhs_h, rhs_h):
        g: F64 = np.interp(p.t, h.t, v)
        g[outside] = np.nan
        sides.append(g)
    return sides[0], sides[1]


def _half_diff(p: Piece, h: Piece | None) -> F64:
    """|c - f| of what the claim compares, in units of lhs - rhs: of the ratio lhs / rhs
    times rhs where both runs' right sides are positive (both sides of most claims scale with
    the state, and two runs whose states drift apart by a factor keep their ratio), else of
    the gap lhs - rhs; NaN where the half-step run has no value."""
    lhs_h, rhs_h = _half_sides(p, h)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        d_gap = np.abs((p.lhs - p.rhs) - (lhs_h - rhs_h))
        d_ratio = np.abs(p.lhs / p.rhs - lhs_h / rhs_h) * p.rhs
        pos = (p.rhs > 0) & (rhs_h > 0) & np.isfinite(d_ratio)
    out: F64 = np.where(pos, d_ratio, d_gap)
    return out


@dataclass(frozen=True)
class _Flat:
    t: F64
    lhs: F64
    rhs: F64
    ok: npt.NDArray[np.bool_]
    err: F64  # what a violation must exceed
    err_hold: F64  # the margin "holds" needs (err without a one-sided extra)


def _flatten(sides: ClaimSides, half: ClaimSides | None) -> _Flat:
    ts, ls, rs, oks, errs, holds = [], [], [], [], [], []
    extra = sides.extra_error if half is None else max(sides.extra_error, half.extra_error)
    for j, p in enumerate(sides.pieces):
        ok = np.ones(p.t.shape, dtype=bool) if p.premise is None else p.premise.copy()
        ok &= np.isfinite(p.lhs) & np.isfinite(p.rhs)
        if half is not None:
            h = half.pieces[j] if j < len(half.pieces) else None
            diff = _half_diff(p, h)
            base = 2.0 * np.where(np.isnan(diff), np.inf, diff)
        else:
            base = np.zeros(p.t.shape)
        base += REL_ROUNDING * (np.abs(p.lhs) + np.abs(p.rhs))
        if p.rounding is not None:
            base += p.rounding
        ts.append(p.t)
        ls.append(p.lhs)
        rs.append(p.rhs)
        oks.append(ok)
        errs.append(base + extra)
        holds.append(base if sides.extra_one_sided else base + extra)
    if not ts:
        e = np.empty(0)
        return _Flat(e, e, e, np.empty(0, dtype=bool), e, e)
    return _Flat(np.concatenate(ts), np.concatenate(ls), np.concatenate(rs),
                 np.concatenate(oks), np.concatenate(errs), np.concatenate(holds))


@dataclass(frozen=True)
class _Worst:
    """The reported time: the index k, the ratio there (None: no finite ratio)."""

    k: int
    max_ratio: float | None


def _worst(f: _Flat, idx: npt.NDArray[np.intp], bad: npt.NDArray[np.bool_]) -> _Worst:
    """The time of ``bad`` (the times that decide the status: violating, else undecided) with
    the largest ratio, else the tightest of ``idx``; the ratio reported is the largest over
    those times, else over ``idx``."""
    pick = idx[bad] if np.any(bad) else idx
    r_pick = _ratio(f.lhs[pick], f.rhs[pick])
    if np.all(np.isnan(r_pick)):
        return _Worst(int(pick[0]), None)
    max_ratio = float(np.nanmax(r_pick))
    if math.isinf(max_ratio):
        return _Worst(int(pick[int(np.nanargmax(r_pick))]), None)  # rhs = 0 < lhs
    return _Worst(int(pick[int(np.nanargmax(r_pick))]), max_ratio)


def _scope(f: _Flat, judged: npt.NDArray[np.intp], left_out: npt.NDArray[np.intp]) -> str:
    """What the status speaks of, when some applicable times have no error estimate."""
    if left_out.size == 0:
        return ""
    a, b = float(np.min(f.t[judged])), float(np.max(f.t[judged]))
    return (f"judged on t in [{a:.6g}, {b:.6g}] only: {left_out.size} recorded time(s) "
            "without an error estimate (no half-step sample) left out, the first at t = "
            f"{float(np.min(f.t[left_out])):.6g}")


def _judge(f: _Flat, judged: npt.NDArray[np.intp]) -> tuple[ClaimStatus, _Worst, str]:
    """Three-valued on the judged times: violated beyond the error estimate somewhere, else
    undecided (gap within the estimate) somewhere, else holds beyond it everywhere."""
    gap = f.lhs[judged] - f.rhs[judged]
    bad = gap > f.err[judged]
    if np.any(bad):
        w = _worst(f, judged, bad)
        return ClaimStatus.VIOLATED, w, \
            f"lhs - rhs exceeds the error estimate at t = {float(f.t[w.k]):.6g}"
    unsure = ~(gap + f.err_hold[judged] <= 0.0)
    if np.any(unsure):
        w = _worst(f, judged, unsure)
        return ClaimStatus.WITHIN_ERROR, w, (
            f"within the error estimate at {int(np.count_nonzero(unsure))} judged time(s), "
            f"the reported one t = {float(f.t[w.k]):.6g}: |lhs - rhs| <= error estimate, "
            "neither confirmed nor refuted at this resolution (a smaller dt may decide)")
    return ClaimStatus.HOLDS, _worst(f, judged, bad), ""


def _unjudged_excess(f: _Flat, left_out: npt.NDArray[np.intp],
                     held: tuple[ClaimStatus, _Worst, str]) -> tuple[ClaimStatus, _Worst, str]:
    """A claim that holds on the judged times but has lhs > rhs at a time without an error
    estimate is not "holds": that time is neither confirmed nor refuted (within-error)."""
    excess = f.lhs[left_out] > f.rhs[left_out]
    if not np.any(excess):
        return held
    w = _worst(f, left_out, excess)
    return ClaimStatus.WITHIN_ERROR, w, (
        f"lhs > rhs at {int(np.count_nonzero(excess))} recorded time(s) without an error "
        f"estimate (no half-step sample), the reported one t = {float(f.t[w.k]):.6g}: not "
        "judged, so the claim is not confirmed there (a smaller dt or a longer rerun may "
        "decide)")


def decide(claim_id: str, paper_ref: str, sides: ClaimSides, half: ClaimSides | None,
           covered: str = "") -> ClaimResult:
    """The claim's result, judged at the recorded times where it applies and both runs give
    an error estimate (finite err).  ``covered`` non-empty: the theorem does not cover the
    plant (the reason), so the status is not-applicable whatever the ratios say."""
    f = _flatten(sides, half)
    source = "half-step rerun" if half is not None else "none (no rerun)"
    if sides.extra_source:
        source += " + " + sides.extra_source
    if not np.any(f.ok):
        why = "; ".join(r for r in (covered, sides.premise_reason) if r) or \
            "no recorded time where the claim applies"
        return ClaimResult(claim_id, paper_ref, ClaimStatus.NOT_APPLICABLE, error_source=source,
                           reason=why)
    applicable = np.flatnonzero(f.ok)
    finite = np.isfinite(f.err[applicable])
    judged, left_out = applicable[finite], applicable[~finite]
    if judged.size == 0:  # nothing both runs cover: neither holds nor violated
        w = _worst(f, applicable, np.zeros(applicable.size, dtype=bool))
        status, reason = ClaimStatus.NOT_APPLICABLE, covered or (
            f"unresolved: the half-step run has no sample at any of the {applicable.size} "
            "recorded time(s) where the claim applies (no error estimate)")
        judged_range: tuple[float, float] | None = None
    else:
        status, w, reason = _judge(f, judged)
        if status is ClaimStatus.HOLDS:
            status, w, reason = _unjudged_excess(f, left_out, (status, w, reason))
        if covered:
            status, reason = ClaimStatus.NOT_APPLICABLE, covered
        judged_range = (float(np.min(f.t[judged])), float(np.max(f.t[judged])))
    extra = [r for r in (sides.premise_reason, *sides.notes) if r]
    if judged.size:
        extra.insert(0, _scope(f, judged, left_out))
    if status is not ClaimStatus.NOT_APPLICABLE:
        reason = "; ".join(r for r in (reason, *extra) if r)
    err_k = float(f.err[w.k])
    return ClaimResult(claim_id, paper_ref, status, w.max_ratio, worst_t=float(f.t[w.k]),
                       lhs=float(f.lhs[w.k]), rhs=float(f.rhs[w.k]),
                       error_estimate=err_k if math.isfinite(err_k) else None,
                       error_source=source, reason=reason, judged_range=judged_range,
                       unjudged_times=int(left_out.size))
