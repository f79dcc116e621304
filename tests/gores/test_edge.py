"""The trims at the fittings: the crossing nearest each end of the whole root search."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from gores.edge import trim
from tests.shapes import LOPSIDED, SPHERE


@pytest.mark.parametrize("shape", [SPHERE, LOPSIDED], ids=["sphere", "lopsided"])
def test_the_trims_are_the_end_crossings_of_the_full_root_search(shape):
    """trim searches a few intervals from the end; the answer is the whole search's."""
    m = shape.meridian
    spline = CubicSpline(m.s, m.r)
    top = float(np.max(spline(m.s)))
    rng = np.random.default_rng(24)
    radii = np.concatenate((np.linspace(1e-6 * top, 0.999 * top, 300),
                            rng.uniform(0.0, top, 200)))
    for radius in radii:
        roots = spline.solve(radius, extrapolate=False)
        roots = roots[np.isfinite(roots)]
        assert trim(spline, m.s, radius, "base") == roots.min()
        assert trim(spline, m.s, radius, "apex") == roots.max()
