"""A campaign's candidate failure of Lemma 2 (eq. norm_X_w) that was the simulator's ||w||_inf.

On this certified n = 3, D = 17/4 plant (companion A: e^{A dx} has entries below the diagonal)
``certify validate`` called ``lemma2_interval`` violated, lhs/rhs = 1.92, 1.97, 2.00 at
dt = D/40, D/160, D/640, while the recorded ||w||_inf was off by a factor up to ~300 against a
direct quadrature of eq. backstepping_direct_transformation (the ring buffer's scratch-vector bug,
fixed with its own test in tests/unit/test_sim_w_reference.py).  With ||w||_inf right the claim
holds with a wide margin (ratio ~0.01 at D/160, ~0.002 at D/640), so it is no erratum.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy.linalg import expm

from certify.check import run_check
from certify.strategies import plant_from_doc
from certify.validate import ValidationOptions, validate_plant
from certify.validate.claims import ClaimStatus
from certify.validate.simulation import run_switched, sample_u0, switching_constants

DOC = {
    "format": "certify/plant@1", "name": "Lemma 2 candidate (w_sup artefact)",
    "A": [["7/4", "-1/2", "1/4"], ["1", "0", "0"], ["0", "-1", "0"]], "B": ["1", "0", "0"],
    "K": ["-33/4", "-293/16", "535/32"], "D": "17/4",
    "quantizer": {"mode": "state", "type": "uniform", "M": "9",
                  "Delta": "27/25" + "0" * 66, "floor": "standard"},
    "design": {"lambda": "4907/5", "sigma": "399/400", "M_sigma": "24508657619/6250000000",
               "epsilon": "1581/5000000000000", "nu": "1581/5000000000000", "mu0": "10",
               "tau": "1"},
    "initial": {"X0": ["-17/2000", "153/20000", "153/20000"],
                "u0": {"x": ["0", "17/8", "17/4"], "u": ["-194000", "-776000", "-873000"]}},
}


def _w_reference(A: np.ndarray, B: np.ndarray, K: np.ndarray, X: np.ndarray,
                 stream: np.ndarray, N: int, dx: float) -> np.ndarray:
    """||w(t_k)||_inf by trapezoid quadrature of eq. backstepping_direct_transformation from
    u(x_j, t_k) = stream[k + j] (the transport's exact solution on the grid)."""
    E = [expm(A * (m * dx)) for m in range(N + 1)]
    h = np.array([K @ e @ B for e in E])  # K e^{A m dx} B
    KE = np.array([K @ e for e in E])  # K e^{A m dx}
    out = np.empty(X.shape[0])
    for k in range(X.shape[0]):
        u = stream[k:k + N + 1]
        w = np.empty(N + 1)
        for i in range(N + 1):
            integ = float(np.trapezoid(h[i::-1] * u[: i + 1], dx=dx)) if i > 0 else 0.0
            w[i] = u[i] - integ - KE[i] @ X[k]
        out[k] = np.abs(w).max()
    return out


def test_recorded_w_sup_is_the_direct_quadrature_on_the_candidate() -> None:
    plant = plant_from_doc(DOC)
    sc, why = switching_constants(run_check(plant))
    assert sc is not None, why
    N = 40
    tr = run_switched(plant, sc, N, 52.0).trajectory
    A = np.array([[float(Fraction(v)) for v in row] for row in DOC["A"]])
    B = np.array([float(Fraction(v)) for v in DOC["B"]])
    K = np.array([float(Fraction(v)) for v in DOC["K"]])
    dx = float(plant.D) / N
    u0 = sample_u0(plant, np.linspace(0.0, float(plant.D), N + 1))
    stream = np.concatenate([u0, tr.U[0, 1:]])
    ref = _w_reference(A, B, K, tr.X[0], stream, N, dx)
    # same nodes, same trapezoid: only float rounding differs; terms cancel by up to ~1e4
    # relative here (|K| e^{|A| D} |u| against |w|), so 1e-8 is 1e4 eps with margin; the bug
    # being guarded against was off by a factor ~300
    np.testing.assert_allclose(tr.w_sup[0], ref, rtol=1e-8)


def test_lemma2_interval_holds_on_the_candidate() -> None:
    plant = plant_from_doc(DOC)
    result = run_check(plant)
    rep = validate_plant(plant, result, ValidationOptions(horizon=60.0,
                                                          dt=float(plant.D) / 160))
    c = rep.claim("lemma2_interval")
    assert c.status is ClaimStatus.HOLDS, c.reason
    # the w_sup bug gave 1.97 here; the correct ||w||_inf gives ~0.0094
    assert c.max_ratio is not None and c.max_ratio < 0.1
