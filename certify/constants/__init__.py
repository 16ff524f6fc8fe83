"""The constants of Theorems 1 and 2, each enclosed rigorously (the theorem's DAG)."""
