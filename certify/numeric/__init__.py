"""Rigorous arithmetic: three-valued truth, ball helpers, exact rationals, linear algebra."""
