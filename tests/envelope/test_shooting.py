"""Collocation against the independent scipy shooting method, for the design shape.

The two methods share only the right-hand side (envelope.model.shape_rhs):
collocation solves a square Gauss-Legendre system with CasADi's Newton, the
shooting method integrates with DOP853 and finds theta0 with Brent's method.
The ascent comparison (tau <= 3) is in test_ascent.py.
"""

from __future__ import annotations

import math

import pytest

from envelope.errors import InputError
from envelope.shooting import shoot_design

SIGMAS = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]


@pytest.mark.parametrize("sigma", SIGMAS)
def test_design_agrees_with_shooting(design_at, shot_design_at, sigma: float) -> None:
    c = design_at(sigma)
    s = shot_design_at(sigma)
    errors = {
        "theta0 (rad)": abs(c.theta0 - s.theta0),
        "length": abs(c.length - s.length),
        "area (relative)": abs(c.area / s.area - 1.0),
        "volume (relative)": abs(c.volume / s.volume - 1.0),
    }
    bad = {k: v for k, v in errors.items() if not v <= 1e-7}
    assert not bad, f"Sigma = {sigma}: collocation and shooting differ by {bad} (> 1e-7)"


@pytest.mark.parametrize("sigma", SIGMAS)
def test_shooting_apex_conditions(shot_design_at, sigma: float) -> None:
    """The shooting answer closes at the apex: theta = -pi/2 where r = 0."""
    s = shot_design_at(sigma)
    theta, q, r, _z = s.apex_state
    assert abs(theta + math.pi / 2) <= 1e-9 and abs(r) <= 1e-9 and q > 0
    # Sigma = 0: the force balance gives V = 1 exactly; this method agrees.
    if sigma == 0.0:
        assert abs(s.volume - 1.0) <= 1e-9


@pytest.mark.parametrize("bad", [-0.5, math.nan, 4.5, "1"])
def test_shooting_rejects_bad_sigma(bad: object) -> None:
    with pytest.raises(InputError, match="sigma"):
        shoot_design(bad)  # type: ignore[arg-type]
