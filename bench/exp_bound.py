"""Benchmark of eq. (expABK) (not a test: prints times measured in one run).

1. ``enclose_exp_sup`` (the check's own sweep) against the float ``estimate_exp_sup`` for the
   paper's example and random stable closed loops of size n = 2, 8, 32 (sigma = half the decay).
2. ``run_check`` on campaign-generated certified plants (``certify.strategies``, the campaign's
   recipe with n fixed) for n = 2, 3, 4, 6, 8: CPU seconds per plant (median and max over the
   seeds; CPU time, since the machine may be shared), how many are certified, and the pieces of
   the exp_bound evidence the independent checker re-checks.

Run: .venv/bin/python bench/exp_bound.py [--seeds S] [--sizes 2,3,4] [--sweep-only | --check-only]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from fractions import Fraction

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from certify.constants.exp_bound import enclose_exp_sup, estimate_exp_sup  # noqa: E402

Matrix = tuple[tuple[Fraction, ...], ...]


def random_stable(n: int, seed: int) -> tuple[Matrix, Fraction]:
    """A random non-normal rational A+BK, spectral abscissa -1, sigma = 1/2 (half the decay).

    The strictly upper triangular boost makes F + F^T indefinite, so S > 1 is reached at an
    interior t and the exact dissipativity shortcut (S = 1) does not apply.
    """
    rng = np.random.default_rng(seed)
    X = rng.standard_normal((n, n)) / np.sqrt(n) + np.triu(rng.standard_normal((n, n)), 1)
    X -= (np.max(np.linalg.eigvals(X).real) + 1.0) * np.eye(n)
    Acl = tuple(tuple(Fraction(round(x * 2**20), 2**20) for x in row) for row in X)
    return Acl, Fraction(1, 2)


def _time(f: object, *args: object, repeat: int = 1) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f(*args)  # type: ignore[operator]
        best = min(best, time.perf_counter() - t0)
    return best, out


def sweep_table() -> None:
    cases: list[tuple[str, Matrix, Fraction]] = [
        ("paper A+BK, sigma=1", ((Fraction(-1), Fraction(1)), (Fraction(0), Fraction(-2))),
         Fraction(1)),
    ]
    for n in (2, 8, 32):
        Acl, sigma = random_stable(n, seed=n + 1)  # seed 3 for n = 2: not dissipative
        cases.append((f"random n={n}", Acl, sigma))
    print(f"{'case':24s} {'rigorous s':>11s} {'float s':>9s} {'ratio':>7s} {'pieces':>7s} "
          f"{'kind':>10s}  S in [lower, upper]")
    for name, Acl, sigma in cases:
        enclose_exp_sup(Acl, sigma)  # warm caches / imports
        t_rig, sup = _time(enclose_exp_sup, Acl, sigma, repeat=2)
        t_flt, est = _time(estimate_exp_sup, Acl, sigma, repeat=2)
        pieces = len(sup.evidence.get("partition", []))  # type: ignore[union-attr, arg-type]
        print(f"{name:24s} {t_rig:11.3f} {t_flt:9.3f} {t_rig / t_flt:7.1f} {pieces:7d} "
              f"{sup.kind.value:>10s}  [{float(sup.lower):.10g}, "  # type: ignore[union-attr]
              f"{float(sup.upper) if sup.upper is not None else float('inf'):.10g}]"  # type: ignore[union-attr]
              f"  est {est:.10g}")
    print()


def _pieces(result: object) -> int:
    ev = getattr(result, "evidence", None)
    up = getattr(getattr(ev, "exp_bound", None), "upper", None)
    return sum(c for _, c in getattr(up, "segments", ()))


def check_table(sizes: list[int], seeds: int) -> None:
    """run_check on the campaign's certified-by-construction plants (first attempt per seed)."""
    from certify.check import run_check
    from certify.strategies import docs as dk
    from certify.strategies.certified import draw_base, finish
    from certify.strategies.source import rng_source

    print(f"{'n':>3s} {'plants':>6s} {'certified':>9s} {'median s':>9s} {'max s':>8s} "
          f"{'pieces (max)':>12s}   run_check CPU seconds on certified-by-construction plants")
    for n in sizes:
        times, certified, pieces = [], 0, 0
        for seed in range(seeds):
            src = rng_source(seed, n)
            base = draw_base(src, n=n, D_max=Fraction(1))
            if isinstance(base, str):
                continue
            plant = dk.plant_from_doc(finish(base, src).doc)
            t0 = time.process_time()
            r = run_check(plant)
            times.append(time.process_time() - t0)
            certified += r.verdict.value == "certified"
            pieces = max(pieces, _pieces(r))
        if times:
            print(f"{n:3d} {len(times):6d} {certified:9d} {statistics.median(times):9.3f} "
                  f"{max(times):8.3f} {pieces:12d}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--sizes", default="2,3,4,6,8")
    ap.add_argument("--sweep-only", action="store_true")
    ap.add_argument("--check-only", action="store_true")
    args = ap.parse_args()
    if not args.check_only:
        sweep_table()
    if not args.sweep_only:
        check_table([int(x) for x in args.sizes.split(",")], args.seeds)


if __name__ == "__main__":
    main()
