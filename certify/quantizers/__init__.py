"""Quantizers and the constants (M, Delta_P, M_hat) of properties P1-P3 they satisfy."""
