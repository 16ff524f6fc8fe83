"""The hypotheses of Theorems 1 and 2, each decided three-valued."""
