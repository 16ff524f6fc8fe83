"""Benchmark of ``certify tune`` (not a test: prints wall times, asserts nothing).

Wall time of ``tune_plant`` (search, rounding, ``run_check`` on the result, rigorous upper
bound) on the paper's plant (both objectives) and on a random n = 6 plant (A, B uniform with
2 decimals, K placing the spectrum -0.5 .. -1 (4 digits), D = 1/5, Delta = 1e-14: an LQR gain as
in bench/check.py is far too large for the theorem to certify any quantizer), plus the whole
process
``certify tune FILE`` for the paper's plant.  Targets (issue 11): <= 10 s for the paper's plant
and <= 60 s for n = 6 on an idle machine.

Usage: .venv/bin/python bench/tune.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from fractions import Fraction  # noqa: E402

import numpy as np  # noqa: E402

from certify.spec.reader import read_plant  # noqa: E402
from certify.tuning.problem import Objective  # noqa: E402
from certify.tuning.search import round_sig  # noqa: E402
from certify.tuning.tune import TuneOptions, certified_value, tune_plant  # noqa: E402

PAPER = os.path.join(ROOT, "examples", "paper_theorem1_holds.json")


def placed_plant(n: int, seed: int) -> dict[str, object]:
    from scipy.signal import place_poles

    rng = np.random.default_rng(seed)
    A = np.round(rng.uniform(-0.5, 0.5, (n, n)), 2)
    B = np.round(rng.uniform(-1, 1, (n, 1)), 2)
    g = place_poles(A, B, -np.linspace(0.5, 1.0, n)).gain_matrix[0]

    def q(x: float) -> str:
        return str(Fraction(str(x)))

    return {
        "format": "certify/plant@1", "name": f"placed n={n}",
        "A": [[q(x) for x in r] for r in A], "B": [q(x) for x in B.ravel()],
        "K": [str(round_sig(-float(k), 4)) for k in g], "D": "1/5",
        "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1e-14"},
        "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                   "nu": "auto", "mu0": 1, "tau": 1},
        "initial": {"X0": ["1"] * n, "u0": "1"},
    }


def _one(label: str, path: str, objective: Objective) -> None:
    t = time.perf_counter()
    o = tune_plant(read_plant(path), TuneOptions(objective=objective))
    dt = time.perf_counter() - t
    v = certified_value(objective, o.result)
    b = o.bound.bound if o.bound is not None else None
    ratio = f"{float(v / b):.4f}" if v is not None and b else "-"
    print(f"{label:28} {objective.value:9} {dt:7.2f} s  {o.result.verdict.value:14} "
          f"certified {float(v) if v is not None else float('nan'):.4g}  certified/bound {ratio}")


def main() -> None:
    print(f"{'plant':28} {'objective':9} {'wall':>9}  verdict")
    for obj in Objective:
        _one("paper (Theorem 1)", PAPER, obj)
    with tempfile.TemporaryDirectory() as d:
        doc = placed_plant(6, 2)
        f = os.path.join(d, "n6.json")
        with open(f, "w") as fh:
            json.dump(doc, fh)
        _one("random n = 6", f, Objective.RATE)
    env = dict(os.environ, PYTHONPATH=ROOT)
    t = time.perf_counter()
    exe = os.path.join(os.path.dirname(sys.executable), "certify")
    subprocess.run([exe, "tune", PAPER], env=env, check=False, capture_output=True)
    print(f"whole process `certify tune` paper: {time.perf_counter() - t:.2f} s")


if __name__ == "__main__":
    main()
