"""Figures: one module per figure kind (matplotlib, paper notation)."""
