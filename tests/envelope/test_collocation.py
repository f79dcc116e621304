"""The Gauss-Legendre collocation mesh: quadrature, interpolation, validation, refinement.

Checked against exact polynomial integrals and values, not against the solver.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from envelope.collocation import CollocationMesh
from envelope.errors import InputError

DEGREES = [1, 2, 3, 4, 5, 7, 9]
RNG = np.random.default_rng(20240611)


def _graded(intervals: int = 6, degree: int = 4) -> CollocationMesh:
    return CollocationMesh.two_sided(intervals, degree)


@pytest.mark.parametrize("degree", DEGREES)
def test_gauss_weights_integrate_degree_2d_minus_1_exactly(degree: int) -> None:
    m = CollocationMesh(np.array([0.0, 1.0]), degree)
    c = m.local[1:]
    for k in range(2 * degree):
        got = float(np.dot(m.weights, c**k))
        assert got == pytest.approx(1.0 / (k + 1), abs=1e-14), f"x**{k}, degree {degree}"
    # One degree more is not exact: the rule really is of degree 2d - 1.
    k = 2 * degree
    assert abs(float(np.dot(m.weights, c**k)) - 1.0 / (k + 1)) > 1e-13


@pytest.mark.parametrize("degree", [2, 4, 6])
def test_mesh_quadrature_integrates_polynomials_over_the_whole_mesh(degree: int) -> None:
    m = _graded(7, degree)
    t = m.point_t()[m.gauss_columns()]
    w = m.quadrature_weights()
    assert w.sum() == pytest.approx(1.0, abs=1e-14)
    coeffs = RNG.normal(size=2 * degree)  # degree 2d - 1
    p = np.polynomial.Polynomial(coeffs)
    exact = p.integ()(1.0) - p.integ()(0.0)
    assert float(np.dot(w, p(t))) == pytest.approx(exact, abs=1e-13)


@pytest.mark.parametrize("degree", DEGREES)
def test_evaluate_reproduces_a_polynomial_of_degree_d(degree: int) -> None:
    m = _graded(5, degree)
    tc = m.point_t()
    polys = [np.polynomial.Polynomial(RNG.normal(size=degree + 1)) for _ in range(3)]
    values = np.vstack([p(tc) for p in polys])
    t = np.concatenate(([0.0, 1.0], m.breaks, RNG.uniform(0.0, 1.0, 200)))
    got = m.evaluate(values, t)
    want = np.vstack([p(t) for p in polys])
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-11)


def test_evaluate_is_not_exact_beyond_degree_d() -> None:
    m = _graded(5, 3)
    p = np.polynomial.Polynomial(np.ones(5))  # degree 4 > d = 3
    t = RNG.uniform(0.0, 1.0, 50)
    err = np.max(np.abs(m.evaluate(p(m.point_t())[None, :], t)[0] - p(t)))
    assert err > 1e-9


@pytest.mark.parametrize("degree", [1, 3, 4])
def test_derivative_and_end_matrices(degree: int) -> None:
    m = CollocationMesh(np.array([0.0, 1.0]), degree)
    p = np.polynomial.Polynomial(RNG.normal(size=degree + 1))
    vals = p(m.local)
    # deriv[j, i] is the derivative of basis j at local point i.
    np.testing.assert_allclose(vals @ m.deriv, p.deriv()(m.local), rtol=0, atol=1e-11)
    assert float(vals @ m.end) == pytest.approx(p(1.0), abs=1e-12)
    # The local points are 0 and the Gauss-Legendre points mapped to [0, 1].
    x, _ = np.polynomial.legendre.leggauss(degree)
    np.testing.assert_allclose(m.local, np.concatenate(([0.0], (x + 1) / 2)), atol=1e-15)


def test_layout_of_columns() -> None:
    m = _graded(6, 4)
    assert m.intervals == 6 and m.n_points == 6 * 5 + 1
    tc = m.point_t()
    assert tc.shape == (m.n_points,) and tc[0] == 0.0 and tc[-1] == 1.0
    assert np.all(np.diff(tc) > 0)
    np.testing.assert_array_equal(tc[0:-1:5], m.breaks[:-1])
    g = m.gauss_columns()
    assert g.size == 6 * 4 and not np.isin(np.arange(0, m.n_points, 5), g).any()


@pytest.mark.parametrize(
    "breaks",
    [
        [0.0, 0.5, 0.4, 1.0],  # not increasing
        [0.0, 0.5, 0.5, 1.0],  # repeated break
        [0.1, 0.5, 1.0],  # does not start at 0
        [0.0, 0.5, 0.9],  # does not end at 1
        [0.0],  # a single point
        [[0.0, 1.0], [0.0, 1.0]],  # not one-dimensional
        [0.0, math.nan, 1.0],  # NaN (NaN <= 0 is False: the check must not rely on it)
    ],
    ids=["decreasing", "repeated", "start", "end", "single", "2d", "nan"],
)
def test_bad_breaks(breaks: list) -> None:
    with pytest.raises(InputError, match="breaks"):
        CollocationMesh(np.array(breaks))


@pytest.mark.parametrize("degree", [0, 10, -1])
def test_bad_degree(degree: int) -> None:
    with pytest.raises(InputError, match=rf"degree = {degree}.*\[1, 9\]"):
        CollocationMesh(np.array([0.0, 1.0]), degree)


def test_breaks_are_read_only_copies() -> None:
    b = np.array([0.0, 0.3, 1.0])
    m = CollocationMesh(b)
    b[1] = 0.9
    assert m.breaks[1] == 0.3
    assert not m.breaks.flags.writeable
    assert not m.weights.flags.writeable and not m.deriv.flags.writeable


@pytest.mark.parametrize("degree", [2, 4])
def test_refined_halves_every_interval(degree: int) -> None:
    m = _graded(7, degree)
    f = m.refined()
    assert f.intervals == 2 * m.intervals and f.degree == m.degree
    np.testing.assert_array_equal(f.breaks[0::2], m.breaks)
    np.testing.assert_allclose(f.widths[0::2], m.widths / 2, rtol=1e-14)
    np.testing.assert_allclose(f.widths[1::2], m.widths / 2, rtol=1e-14)


def test_two_sided_grading() -> None:
    m = CollocationMesh.two_sided(40, 4, base_fraction=0.25, base_ratio=4.0, apex_ratio=20.0)
    h = m.widths
    assert m.intervals == 40 and m.breaks[0] == 0.0 and m.breaks[-1] == 1.0
    # 10 intervals grow by 4 in all away from the base, 30 shrink by 20 toward the apex.
    assert h[9] / h[0] == pytest.approx(4.0, rel=1e-12)
    assert h[9] / h[-1] == pytest.approx(20.0, rel=1e-12)
    assert np.all(np.diff(h[:10]) > 0) and np.all(np.diff(h[9:]) < 0)
    u = CollocationMesh.two_sided(8, 4, base_ratio=1.0, apex_ratio=1.0)
    np.testing.assert_allclose(u.breaks, np.linspace(0.0, 1.0, 9), atol=1e-15)
