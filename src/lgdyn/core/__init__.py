"""Numerical core: SI floats only; no units, files or plots."""
