"""Alternative gains K for the advice: LQR and pole placement (float estimates).

certify's convention is u = K X, so the closed loop is A + BK (the paper's); the Riccati
solution and Ackermann's formula give the K of u = -K X.  Every gain returned here is already
in certify's convention, rounded to 4 significant digits (what a user pastes).  numpy only:
scipy (a third of a second to import) is loaded only when both numpy solutions of the Riccati
equation (Hamiltonian eigenvectors, then the matrix sign function) fail their residual test.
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


def _hamiltonian(A: np.ndarray, Bm: np.ndarray, r: float) -> np.ndarray:
    n = A.shape[0]
    return np.block([[A, -(Bm @ Bm.T) / r], [-np.eye(n), -A.T]])


def _small_residual(A: np.ndarray, Bm: np.ndarray, r: float, P: np.ndarray) -> bool:
    """Whether P solves A^T P + P A - P B B^T P / r + I = 0 to a small relative residual."""
    n = A.shape[0]
    res = A.T @ P + P @ A - (P @ Bm) @ (Bm.T @ P) / r + np.eye(n)
    scale = 1.0 + np.linalg.norm(A.T @ P, 2) + np.linalg.norm(P @ Bm, 2) ** 2 / r
    return bool(np.all(np.isfinite(P)) and np.linalg.norm(res, 2) <= 1e-8 * scale)


def _care_by_eigenvectors(A: np.ndarray, Bm: np.ndarray, r: float) -> np.ndarray | None:
    """P of A^T P + P A - P B B^T P / r + I = 0 from the stable invariant subspace of the
    Hamiltonian [[A, -B B^T / r], [-I, -A^T]] (numpy only); None unless the residual is small."""
    n = A.shape[0]
    w, V = np.linalg.eig(_hamiltonian(A, Bm, r))
    stable = w.real < 0
    if int(stable.sum()) != n:
        return None
    U1, U2 = V[:n, stable], V[n:, stable]
    P = np.real(U2 @ np.linalg.solve(U1.T, np.eye(n)).T)  # U2 U1^-1
    P = (P + P.T) / 2
    return P if _small_residual(A, Bm, r, P) else None


def _care_by_sign_function(A: np.ndarray, Bm: np.ndarray, r: float) -> np.ndarray | None:
    """The same P from the matrix sign function W of the Hamiltonian H (Roberts' Newton
    iteration with determinant scaling): the stable subspace [I; P] is the kernel of W + I, so
    [W12; W22 + I] P = -[W11 + I; W21] (least squares).  Unlike the eigenvector basis this
    needs no diagonalisable H (a chain of nearly equal poles makes that basis singular); None
    unless it converges to a small residual."""
    n = A.shape[0]
    Z = _hamiltonian(A, Bm, r)
    for _ in range(60):
        sign, logdet = np.linalg.slogdet(Z)
        if sign == 0 or not math.isfinite(logdet):
            return None
        c = math.exp(logdet / (2 * n))
        try:
            Zn = (Z / c + c * np.linalg.inv(Z)) / 2
        except np.linalg.LinAlgError:
            return None
        done = float(np.linalg.norm(Zn - Z, 1)) <= 1e-13 * float(np.linalg.norm(Zn, 1))
        Z = Zn
        if done:
            break
    eye = np.eye(n)
    lhs = np.vstack([Z[:n, n:], Z[n:, n:] + eye])
    rhs = -np.vstack([Z[:n, :n] + eye, Z[n:, :n]])
    P = np.linalg.lstsq(lhs, rhs, rcond=None)[0]
    P = (P + P.T) / 2
    return P if _small_residual(A, Bm, r, P) else None


def estimate_lqr_gain(A: np.ndarray, B: np.ndarray, r: float = 1.0) -> np.ndarray | None:
    """The LQR gain for Q = I, R = r, as u = K X (None when no stabilizing solution is found).

    The Riccati equation is solved from the Hamiltonian's eigenvectors, else its sign function
    (numpy); scipy's ``solve_continuous_are`` is imported only when both fail their residual
    test."""
    n = A.shape[0]
    Bm = B.reshape(n, 1)
    try:
        with np.errstate(all="ignore"):
            P = _care_by_eigenvectors(A, Bm, r)
            if P is None:
                P = _care_by_sign_function(A, Bm, r)
            if P is None:
                from scipy.linalg import solve_continuous_are

                P = solve_continuous_are(A, Bm, np.eye(n), np.array([[r]]))
    except (ValueError, np.linalg.LinAlgError):
        return None
    K = round_gain(-(Bm.T @ P).ravel() / r)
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
