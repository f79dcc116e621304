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


def _hand_built(degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local points, derivative and end matrices from the Lagrange basis, built by hand."""
    x, _ = np.polynomial.legendre.leggauss(degree)
    local = np.concatenate(([0.0], (x + 1.0) / 2.0))
    d1 = degree + 1
    deriv, end = np.empty((d1, d1)), np.empty(d1)
    for j in range(d1):
        basis = np.poly1d([1.0])
        for k in range(d1):
            if k != j:
                basis *= np.poly1d([1.0, -local[k]]) / (local[j] - local[k])
        end[j] = basis(1.0)
        deriv[j] = np.polyder(basis)(local)
    return local, deriv, end


@pytest.mark.parametrize("degree", [1, 2, 3, 4])
def test_casadi_coefficients_agree_with_the_hand_built_lagrange_matrices(degree: int) -> None:
    """Up to the degree in use (4): CasADi's points and matrices are the hand-built ones."""
    m = CollocationMesh(np.array([0.0, 1.0]), degree)
    local, deriv, end = _hand_built(degree)
    np.testing.assert_allclose(m.local, local, rtol=0, atol=1e-15)
    np.testing.assert_allclose(m.deriv, deriv, rtol=0, atol=4e-14)
    np.testing.assert_allclose(m.end, end, rtol=0, atol=4e-14)


@pytest.mark.parametrize("degree", DEGREES)
def test_casadi_matrices_differentiate_polynomials_of_degree_d(degree: int) -> None:
    """Beyond degree 4 the hand-built matrices lose digits (7e-10 at d = 9); CasADi's do not."""
    m = CollocationMesh(np.array([0.0, 1.0]), degree)
    for _ in range(10):
        p = np.polynomial.Polynomial(RNG.normal(size=degree + 1))
        vals = p(m.local)
        np.testing.assert_allclose(vals @ m.deriv, p.deriv()(m.local), rtol=0, atol=3e-13)
        assert float(vals @ m.end) == pytest.approx(p(1.0), abs=5e-14)


def _lagrange(m: CollocationMesh, values: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The collocation polynomials evaluated by the Lagrange formula, term by term."""
    k = np.clip(np.searchsorted(m.breaks, t, side="right") - 1, 0, m.intervals - 1)
    u = (t - m.breaks[k]) / m.widths[k]
    d1 = m.degree + 1
    basis = np.ones((t.size, d1))
    for j in range(d1):
        for i in range(d1):
            if i != j:
                basis[:, j] *= (u - m.local[i]) / (m.local[j] - m.local[i])
    cols = k[:, None] * d1 + np.arange(d1)[None, :]
    return np.einsum("mnj,nj->mn", values[:, cols], basis)


def test_piecewise_polynomial_matches_the_lagrange_formula_on_a_solved_shape() -> None:
    from envelope.ascent import solve_ascent
    from envelope.design import solve_design

    d = solve_design(1.5)
    for shape in (d, solve_ascent(d, 30.0)):
        m = shape.mesh
        t = np.sort(RNG.uniform(0.0, 1.0, 3000))
        want = _lagrange(m, shape.states, t)
        got = m.evaluate(shape.states, t)
        scale = np.max(np.abs(shape.states), axis=1, keepdims=True)
        assert np.max(np.abs(got - want) / scale) < 2e-14


def test_r_max_is_the_top_of_the_radius_polynomial() -> None:
    from envelope.design import solve_design

    d = solve_design(0.8)
    t_max = d.s_at_r_max / d.length
    m = d.mesh
    # Nothing on a dense grid of the same polynomials lies higher.
    t = np.linspace(0.0, 1.0, 200_001)
    assert np.max(_lagrange(m, d.states[2:3], t)) <= d.r_max + 1e-15
    # The slope of the r polynomial vanishes there (dr/dt is of order l ~ 2.4)...
    h = 1e-6
    left, right = _lagrange(m, d.states[2:3], np.array([t_max - h, t_max + h]))[0]
    assert abs(right - left) / (2 * h) < 1e-8
    # ... and the film is vertical, theta = 0, to the discretisation between nodes.
    assert abs(float(m.evaluate(d.states[0:1], np.array([t_max]))[0, 0])) < 1e-6
