"""Test states of one colony (importable by name from the test modules, as `sweep_tasks`)."""

import numpy as np


def bump(r):
    """C2 bump, 1 at r = 0, 0 for r >= 1.4: the colony's deformation vanishes in the ghost material."""
    return np.where(r < 1.4, (1.0 - np.minimum(r / 1.4, 1.0) ** 2) ** 3, 0.0)


def disc_profiles(r):
    """An axisymmetric, stressed, smooth colony at radius r: (R0, q, c, s), compressed inside r = 1.4
    (R0 = r (1 - 0.15 bump)), with a growth stretch, a nutrient dip and a source there."""
    b = bump(r)
    return r * (1.0 - 0.15 * b), 0.4 * b, 1.0 - 0.5 * b, 0.1 * b
