"""The Euler elastica (Mylar balloon), and the natural shape measured against it.

References: the constants of the project reference limits.md (a copy in
tests/data; Paulsen 1994, Yajima et al. 2009, ch. 2), and closed forms from the first integral
``cos(theta) = r**2 / 2``: with ``ds = -dtheta / r`` every integral along the
meridian becomes ``W(p) = integral_0^(pi/2) cos(t)**p dt
= sqrt(pi)/2 * Gamma((p + 1)/2) / Gamma(p/2 + 1)``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import gamma

from envelope import shooting
from envelope.elastica import Elastica, normalised_profile, solve_elastica
from envelope.errors import InputError
from envelope.model import lam_from_sigma

#: tests/data/limits.md (the project reference).
HEIGHT_OVER_DIAMETER = 0.5990701173677961
LENGTH = 3.708149
VOLUME_OVER_LENGTH_CUBED = 0.152315


def wallis(p: float) -> float:
    """``integral_0^(pi/2) cos(t)**p dt``."""
    return math.sqrt(math.pi) / 2.0 * gamma((p + 1.0) / 2.0) / gamma(p / 2.0 + 1.0)


@pytest.fixture(scope="module")
def elastica() -> Elastica:
    return solve_elastica()


def test_reference_constants(elastica: Elastica) -> None:
    e = elastica
    assert abs(e.height_over_diameter - HEIGHT_OVER_DIAMETER) <= 1e-7
    assert abs(e.r_max - math.sqrt(2.0)) <= 1e-9
    assert abs(e.length - LENGTH) <= 1e-6
    assert abs(e.volume_over_length_cubed - VOLUME_OVER_LENGTH_CUBED) <= 1e-6
    assert abs(e.diameter - 2.0 * math.sqrt(2.0)) <= 2e-9


def test_closed_forms(elastica: Elastica) -> None:
    """Length, height, volume and area from the first integral (r = sqrt(2 cos theta))."""
    e = elastica
    length = 2.0 * wallis(-0.5) / math.sqrt(2.0)  # integral dtheta / r
    height = 2.0 * wallis(0.5) / math.sqrt(2.0)  # integral cos(theta) dtheta / r
    volume = math.pi * 2.0**1.5 * wallis(1.5)  # (pi/2) integral r**3 dtheta
    area = 2.0 * math.pi**2  # 2 pi integral dtheta, Paulsen's pi**2 * r_max**2
    assert e.length == pytest.approx(length, rel=1e-10)
    assert e.height == pytest.approx(height, rel=1e-10)
    assert e.volume == pytest.approx(volume, rel=1e-10)
    assert e.area == pytest.approx(area, rel=1e-10)
    assert e.height_over_diameter == pytest.approx(HEIGHT_OVER_DIAMETER, rel=1e-12)


def test_arrays_obey_the_first_integral_and_symmetry(elastica: Elastica) -> None:
    e = elastica
    assert e.s.shape == e.theta.shape == e.r.shape == e.z.shape == (401,)
    np.testing.assert_allclose(np.cos(e.theta), e.r**2 / 2.0, rtol=0, atol=1e-10)
    # Symmetric about the equator: r(l - s) = r(s), z(l - s) = H - z(s), theta odd.
    np.testing.assert_allclose(e.r[::-1], e.r, rtol=0, atol=1e-10)
    np.testing.assert_allclose(e.z[::-1], e.height - e.z, rtol=0, atol=1e-10)
    np.testing.assert_allclose(e.theta[::-1], -e.theta, rtol=0, atol=1e-9)
    assert e.theta[0] == math.pi / 2 and e.theta[-1] == -math.pi / 2
    assert e.r[0] == 0.0 and e.r[-1] == 0.0 and e.z[0] == 0.0 and e.s[-1] == e.length
    assert np.max(e.r) <= e.r_max + 1e-12


def test_is_immutable(elastica: Elastica) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        elastica.length = 1.0  # type: ignore[misc]
    for arr in (elastica.s, elastica.theta, elastica.r, elastica.z):
        assert not arr.flags.writeable


@pytest.mark.parametrize("bad", [1, 0, -5, 2.5, "10", None])
def test_bad_stations(bad: object) -> None:
    with pytest.raises(InputError, match="stations"):
        solve_elastica(bad)  # type: ignore[arg-type]


def test_normalised_profile_of_the_elastica(elastica: Elastica) -> None:
    t, r, z = normalised_profile(elastica, 401)
    np.testing.assert_allclose(t, np.linspace(0.0, 1.0, 401), atol=1e-15)
    np.testing.assert_array_equal(r, elastica.r / elastica.length)
    t2, r2, z2 = normalised_profile(elastica, 51)  # another station count: solved afresh
    np.testing.assert_allclose(r2, np.interp(t2, t, r), atol=1e-4)
    np.testing.assert_allclose(z2[-1], elastica.height / elastica.length, rtol=1e-12)


# -- the natural shape against the elastica, as measured ---------------------------------
#: Sigma grid of the comparison: 0.5 to 4 (the design solver's SIGMA_MAX) in steps of 0.5.
GRID = [0.5 * k for k in range(1, 9)]
#: reference/limits.md (tests/data/limits.md): the large-Sigma shape, printed to 5 and
#: 6 significant digits; compared to half a unit of the last printed digit.
SIGMA_40 = {"height/diameter": (0.59645, 5e-6), "V/l^3": (0.152281, 5e-7)}


def _distances(design_at, elastica: Elastica, sigma: float) -> dict[str, float]:
    """Largest differences of r/l and z/l between the normalised shape and the elastica."""
    shape = design_at(sigma)
    n = elastica.s.size
    _, r, z = normalised_profile(shape, n)
    _, re, ze = normalised_profile(elastica, n)
    return {"r/l": float(np.max(np.abs(r - re))), "z/l": float(np.max(np.abs(z - ze)))}


@pytest.mark.parametrize("metric", ["r/l", "z/l"])
def test_profile_is_closest_to_the_elastica_near_sigma_2(design_at, elastica: Elastica,
                                                         metric: str) -> None:
    """On the grid the distance falls to its smallest at Sigma = 2, then grows again.

    limits.md: the normalised natural shape comes closest to the elastica near
    Sigma = 2; the elastica is not its large-Sigma limit.
    """
    d = [_distances(design_at, elastica, s)[metric] for s in GRID]
    table = ", ".join(f"{s:g}: {v:.3e}" for s, v in zip(GRID, d, strict=True))
    best = GRID.index(2.0)
    assert int(np.argmin(d)) == best, f"{metric} distance by Sigma: {table}"
    assert all(np.diff(d[:best + 1]) < 0), f"{metric} not falling up to Sigma = 2: {table}"
    assert all(np.diff(d[best:]) > 0), f"{metric} not growing beyond Sigma = 2: {table}"


def test_height_over_diameter_passes_the_elastica_value(design_at,
                                                        elastica: Elastica) -> None:
    """height/diameter falls steadily with Sigma and crosses the elastica's between 2.5 and 3.

    A crossing, not an approach: it goes on falling toward the large-Sigma value
    0.59645 (test_large_sigma_limit_is_not_the_elastica).
    """
    hd = [design_at(s).height / (2.0 * design_at(s).r_max) for s in GRID]
    table = ", ".join(f"{s:g}: {v:.6f}" for s, v in zip(GRID, hd, strict=True))
    assert all(np.diff(hd) < 0), f"height/diameter by Sigma: {table}"
    assert hd[GRID.index(2.5)] > elastica.height_over_diameter > hd[GRID.index(3.0)], table


def _shoot_large_sigma(sigma: float) -> tuple[float, float, float]:
    """theta0, height/diameter and V/l^3 of the design shape by the project's shooting method.

    ``shoot_design`` accepts Sigma <= 4, and the collocation solvers stop near
    Sigma = 10 (theta0 within 1e-4 rad of 90 deg): this uses the shooting
    module's own bracket, residual and right-hand side beyond that range, and
    finds the equator (r_max) as the event theta = 0 of one more integration.
    """
    lam = lam_from_sigma(sigma)
    s_max = 50.0 + 30.0 * sigma

    def residual(theta0: float) -> float:
        return shooting._shoot_design(lam, theta0, s_max)[2]

    lo, hi = shooting._bracket(residual)
    theta0 = brentq(residual, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
    length, apex, _ = shooting._shoot_design(lam, theta0, s_max)

    def equator(_s: float, y: np.ndarray) -> float:
        return y[0]

    sol = solve_ivp(shooting._design_rhs(lam), (0.0, length), shooting._base_state(theta0)
                    + [0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-14, events=equator)
    assert sol.t_events[0].size == 1
    r_max = float(sol.y_events[0][0][2])
    return theta0, float(apex[3]) / (2.0 * r_max), float(apex[5]) / length**3


def test_large_sigma_limit_is_not_the_elastica(elastica: Elastica) -> None:
    """At Sigma = 40 the shape has the reference's figures, not the elastica's.

    The figures were first measured by this shooting method and then adopted
    upstream (tests/data/README.md): a guard against change, not a literature check.

    Both the hydrostatic head and the film weight stay in the scaled equations
    as Sigma grows (l/Lam tends to a constant), so the limit is not a curve with
    dtheta/ds proportional to r.
    """
    theta0, hd, vl3 = _shoot_large_sigma(40.0)
    assert math.pi / 2 - 1e-5 < theta0 < math.pi / 2
    got = {"height/diameter": hd, "V/l^3": vl3}
    elastic = {"height/diameter": elastica.height_over_diameter,
               "V/l^3": elastica.volume_over_length_cubed}
    for key, (want, tol) in SIGMA_40.items():
        assert abs(got[key] - want) <= tol, f"Sigma = 40: {key} = {got[key]:.8f}, ref {want}"
        # The elastica's value would miss the reference by far more than the tolerance.
        assert abs(got[key] - elastic[key]) > 10 * tol, (key, got[key], elastic[key])
