"""Helpers of the rim-light plugin: imported by effect.py as ``from .rim import ...``."""

import math


def rim_expected(n_dot_v: float, power: float, strength: float) -> float:
    """The rim term the shader computes for a surface point: strength * (1 - n.v)^power."""
    return strength * math.pow(max(0.0, 1.0 - n_dot_v), power)
