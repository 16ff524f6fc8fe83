"""Benchmark: rigorous enclose_exp_sup (eq. expABK) against the float estimate_exp_sup.

Prints wall times for the paper's example and random stable closed loops of size n = 2, 8, 32
(sigma = half the decay rate), next to the float-only estimate measured in the same run.
Run: .venv/bin/python bench/exp_bound.py
"""

from __future__ import annotations

import time
from fractions import Fraction

import numpy as np

from certify.constants.exp_bound import enclose_exp_sup, estimate_exp_sup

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


def main() -> None:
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


if __name__ == "__main__":
    main()
