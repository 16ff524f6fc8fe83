"""Alternative gains K for the advice: LQR and pole placement (scipy, float estimates).

certify's convention is u = K X, so the closed loop is A + BK (the paper's); scipy's
``solve_continuous_are`` and Ackermann's formula give the K of u = -K X.  Every gain returned
here is already in certify's convention, rounded to 4 significant digits (what a user pastes).
scipy is imported lazily: only the advice needs it.
"""

from __future__ import annotations

import math

import numpy as np

from certify.design_help.floats import decay_margin

__all__ = ["estimate_lqr_gain", "estimate_place_gain", "sign_flip_gain", "round_gain",
           "format_gain"]


def round_gain(K: np.ndarray, digits: int = 4) -> np.ndarray:
    return np.array([float(f"{float(k):.{digits - 1}e}") for k in K])


def format_gain(K: np.ndarray) -> str:
    return "[" + ", ".join(f"{float(k) + 0.0:.4g}" for k in K) + "]"  # no "-0"


def estimate_lqr_gain(A: np.ndarray, B: np.ndarray, r: float = 1.0) -> np.ndarray | None:
    """The LQR gain for Q = I, R = r, as u = K X (None when scipy finds no solution)."""
    from scipy.linalg import solve_continuous_are

    n = A.shape[0]
    try:
        with np.errstate(all="ignore"):
            P = solve_continuous_are(A, B.reshape(n, 1), np.eye(n), np.array([[r]]))
    except (ValueError, np.linalg.LinAlgError):
        return None
    K = round_gain(-(B.reshape(1, n) @ P).ravel() / r)
    return K if np.all(np.isfinite(K)) and decay_margin(A, B, K) > 0 else None


def estimate_place_gain(A: np.ndarray, B: np.ndarray, K: np.ndarray) -> np.ndarray | None:
    """A pole-placement gain that moves the slow poles of A + BK, as u = K X.

    Target: the eigenvalues of A + BK with real parts clipped to at most -2 alpha (alpha the
    current decay margin; alpha = 1 and the eigenvalues of A when A + BK is not Hurwitz).

    Ackermann's formula (single input): K = -e_n^T C^-1 p(A), C the controllability matrix and
    p the polynomial with those roots (numpy only: scipy.signal would cost a second to import).
    """
    n = A.shape[0]
    alpha = decay_margin(A, B, K)
    ev = np.linalg.eigvals(A + np.outer(B, K)) if alpha > 0 else np.linalg.eigvals(A)
    if not (alpha > 0 and math.isfinite(alpha)):
        alpha = 0.5
    poles = np.minimum(ev.real, -2 * alpha) + 1j * ev.imag
    if len(set(np.round(poles, 12))) < n:  # Ackermann's formula wants distinct poles
        poles = poles * (1.0 + 0.01 * np.arange(n))
    coeffs = np.real(np.poly(poles))
    with np.errstate(all="ignore"):
        C = np.column_stack([np.linalg.matrix_power(A, k) @ B for k in range(n)])
        pA = sum(c * np.linalg.matrix_power(A, n - i) for i, c in enumerate(coeffs))
        try:
            row = np.linalg.solve(C.T, np.eye(n)[:, -1])  # e_n^T C^-1, transposed
        except np.linalg.LinAlgError:
            return None
        K = round_gain(-(row @ pA))
    return K if np.all(np.isfinite(K)) and decay_margin(A, B, K) > 0 else None


def sign_flip_gain(A: np.ndarray, B: np.ndarray, K: np.ndarray) -> np.ndarray | None:
    """-K when A + BK is not Hurwitz but A - BK is (scipy's u = -K X convention), else None."""
    if decay_margin(A, B, K) > 0 or not np.any(K != 0):
        return None
    return -K if decay_margin(A, B, -K) > 0 else None
