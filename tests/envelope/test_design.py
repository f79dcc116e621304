"""Design (fully inflated) natural shapes: literature values, analytic checks, mesh convergence.

References: Smalley (1963) for theta0 and l at Sigma 0-1, Baginski et al.
(1998) for the Sigma = 0 geometry (tests/data), the force balance
``V = 1 + Lam*A`` and, at Sigma = 0, a constant tension and ``V = 1``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import envelope.design as design_module
from envelope.design import SIGMA_MAX, solve_design
from envelope.errors import ConvergenceError, InputError
from envelope.model import BASE_VERTICAL_TENSION, shape_rhs
from envelope.system import ASCENT_MESH, DESIGN_MESH, MeshSpec
from tests.helpers import read_reference

SMALLEY = read_reference("design_sigma_0_1.csv")
GEOMETRY = read_reference("design_sigma_0_geometry.csv")
#: Tolerances stated in the file's header: the values are printed to 3 decimals,
#: and the 1963 table itself scatters by up to about 1.6e-3 deg in theta0 from
#: the model (its Sigma = 0.4 row by 1.54e-3, where collocation and shooting
#: agree to 1e-11 rad, tests/envelope/test_shooting.py).
SMALLEY_TOL = {"theta0_deg": 2e-3, "length": 1.5e-3}
SIGMAS = [i / 10 for i in range(31)]


def _smalley_params() -> list:
    return [pytest.param(row, qty, id=f"sigma={row['sigma']}-{qty}")
            for row in SMALLEY for qty in ("theta0_deg", "length")]


def _value(shape, qty: str) -> float:
    if qty == "theta0_deg":
        return math.degrees(shape.theta0)
    return float(getattr(shape, qty))


# -- literature ----------------------------------------------------------------
@pytest.mark.parametrize(("row", "qty"), _smalley_params())
def test_smalley_table(design_at, row: dict[str, str], qty: str) -> None:
    shape = design_at(float(row["sigma"]))
    got, want = _value(shape, qty), float(row[qty])
    err = abs(got - want)
    assert err <= SMALLEY_TOL[qty], (
        f"Sigma = {row['sigma']}: {qty} = {got:.6f}, Smalley {want}, error {err:.2e} "
        f"> {SMALLEY_TOL[qty]}")


@pytest.mark.parametrize("row", GEOMETRY, ids=[r["quantity"] for r in GEOMETRY])
def test_sigma_0_geometry(design_at, row: dict[str, str]) -> None:
    shape = design_at(0.0)
    got, want, tol = _value(shape, row["quantity"]), float(row["value"]), float(row["tolerance"])
    err = abs(got - want)
    assert err <= tol, (
        f"Sigma = 0: {row['quantity']} = {got:.7f}, Baginski et al. {want}, "
        f"error {err:.2e} > {tol}")


# -- analytic checks -----------------------------------------------------------
def test_force_balance(design_at) -> None:
    bad = []
    for sigma in SIGMAS:
        s = design_at(sigma)
        lift = 1.0 + s.lam * s.design_area
        err = s.volume - lift
        if not abs(err) / lift <= 1e-8:
            bad.append(f"Sigma = {sigma}: V = {s.volume:.12g}, 1 + Lam*A = {lift:.12g}, "
                       f"absolute error {err:.2e}, relative {abs(err) / lift:.2e}")
        # The property and the stored diagnostic say the same.
        assert s.force_balance_error == pytest.approx(err, abs=1e-15)
        assert s.diagnostics.force_balance == pytest.approx(abs(err), abs=1e-15)
    assert not bad, "force balance V = 1 + Lam*A off by more than 1e-8 relative:\n" + "\n".join(bad)


def test_sigma_0_tension_constant_and_unit_volume(design_at) -> None:
    s = design_at(0.0)
    p = s.sample(1001)
    q0 = BASE_VERTICAL_TENSION / math.cos(s.theta0)
    assert np.max(np.abs(p.Q - q0)) <= 1e-10 * q0, "Q is not constant along a weightless film"
    assert s.tension_apex == pytest.approx(s.tension_base, rel=1e-10)
    assert abs(s.volume - 1.0) <= 1e-8, f"V = {s.volume!r}, expected exactly 1 at Sigma = 0"


@pytest.mark.parametrize("sigma", [0.0, 0.5, 1.0, 2.0, 3.0])
def test_boundary_conditions(design_at, sigma: float) -> None:
    s = design_at(sigma)
    theta, q, r, z = s.states
    assert abs(r[0]) <= 1e-9 and abs(z[0]) <= 1e-9
    assert abs(q[0] * math.cos(theta[0]) - 1.0 / (2.0 * math.pi)) <= 1e-9
    assert abs(theta[-1] + math.pi / 2) <= 1e-9
    assert abs(r[-1]) <= 1e-9
    assert s.tau == 1.0 and s.a == 0.0 and s.is_design
    assert s.diagnostics.status == 0 and s.diagnostics.residual <= 1e-9


@pytest.mark.parametrize("sigma", [0.0, 1.0, 3.0])
def test_reintegrated_ode_agrees(design_at, sigma: float) -> None:
    """DOP853 from the solved base state reproduces the collocation meridian."""
    s = design_at(sigma)
    lam = s.lam

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        th, q, r, z = y
        return np.array(shape_rhs(th, q, r, z, lam=lam, tau=1.0, a=0.0, r_d=r, xp=np))

    stations = np.linspace(0.0, s.length, 41)
    sol = solve_ivp(rhs, (0.0, s.length), s.states[:, 0], method="DOP853", rtol=1e-12,
                    atol=1e-14, t_eval=stations)
    assert sol.success
    p = s.sample(stations)
    for name, row in zip(("theta", "Q", "r", "z"), sol.y, strict=True):
        err = np.max(np.abs(getattr(p, name) - row))
        assert err <= 1e-7, f"Sigma = {sigma}: {name} differs from re-integration by {err:.2e}"


# -- the value -------------------------------------------------------------------
def test_result_is_immutable(design_at) -> None:
    s = design_at(0.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.sigma = 1.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.diagnostics.iterations = 0  # type: ignore[misc]
    p = s.sample(11)
    for arr in (s.states, s.design_radius, s.s, p.s, p.theta, p.Q, p.r, p.z, p.r_design):
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0] = 1.0


def test_sample_agrees_with_stored_columns(design_at) -> None:
    s = design_at(1.0)
    p = s.sample(s.s)
    np.testing.assert_allclose(p.s, s.s, rtol=0, atol=1e-14)
    for i, name in enumerate(("theta", "Q", "r", "z")):
        np.testing.assert_allclose(getattr(p, name), s.states[i], rtol=0, atol=1e-12,
                                   err_msg=name)
    np.testing.assert_allclose(p.r_design, p.r, rtol=0, atol=1e-12)
    # An int asks for evenly spaced stations, base and apex included.
    q = s.sample(7)
    np.testing.assert_allclose(q.s, np.linspace(0.0, s.length, 7), rtol=0, atol=1e-14)
    assert q.r[0] == 0.0 and q.r[-1] == 0.0
    assert q.theta[0] == s.theta0 and q.z[-1] == s.height


def test_sample_rejects_bad_stations(design_at) -> None:
    s = design_at(1.0)
    with pytest.raises(InputError, match="stations"):
        s.sample(1)
    with pytest.raises(InputError, match="arc lengths"):
        s.sample(np.array([0.0, 2.0 * s.length]))


def test_summary_is_the_spec_json_object(design_at) -> None:
    s = design_at(1.0)
    out = s.summary()
    for key in ("sigma", "tau", "theta0_deg", "length", "a", "r_max", "height", "volume",
                "area", "tension_base", "tension_apex"):
        assert isinstance(out[key], float), key
    assert out["theta0_deg"] == math.degrees(s.theta0)
    assert out["length"] == s.length and out["r_max"] == s.r_max


# -- mesh convergence ---------------------------------------------------------------
#: The design's own uniform mesh and the apex-refined ascent mesh, each at three
#: sizes K, 2K, 4K; the truth is the finest refined 4x more.
MESH_FAMILIES = {"design-uniform": (DESIGN_MESH, (4, 8, 16)),
                 "ascent-graded": (ASCENT_MESH, (8, 16, 32))}


@pytest.mark.parametrize("family", list(MESH_FAMILIES))
@pytest.mark.parametrize("sigma", [0.5, 1.0])
def test_mesh_convergence_order(design_at, sigma: float, family: str) -> None:
    """Gauss-Legendre degree 4 is of order 8 at the nodes: errors fall ~256x per halving."""
    base, sizes = MESH_FAMILIES[family]
    meshes = [dataclasses.replace(base, intervals=k) for k in sizes]
    truth = design_at(sigma, meshes[-1].refined(4))
    errors: dict[str, list[float]] = {"theta0": [], "length": []}
    for m in meshes:
        s = design_at(sigma, m)
        errors["theta0"].append(abs(s.theta0 - truth.theta0))
        errors["length"].append(abs(s.length - truth.length))
    for qty, errs in errors.items():
        # Newton stops at a scaled residual of 1e-11: below ~1e-11 of the value the
        # error is solver noise, not discretisation, and has no order.
        floor = 1e-11 * max(1.0, abs(getattr(truth, qty)))
        orders = []
        for k in range(len(errs) - 1):
            if errs[k + 1] <= floor:
                continue
            order = math.log2(errs[k] / errs[k + 1])
            orders.append(order)
            assert order >= 6.0, (
                f"Sigma = {sigma}, {family}: {qty} errors {errs[k]:.2e} -> {errs[k + 1]:.2e} "
                f"between {sizes[k]} and {sizes[k + 1]} intervals: observed order "
                f"{order:.2f} < 6")
        assert orders, f"Sigma = {sigma}, {family}: {qty} errors {errs} all at round-off"


def test_refined_mesh_spec_keeps_grading() -> None:
    m = MeshSpec(10).refined(3)
    assert m == MeshSpec(30)
    assert MeshSpec().refined().intervals == 2 * MeshSpec().intervals


# -- bad input and failure -------------------------------------------------------------
@pytest.mark.parametrize("bad", [-0.1, -1.0, -1e-12, math.nan, math.inf, -math.inf,
                                 SIGMA_MAX + 1e-9, 4.5, 10.0, "1.0", None, True])
def test_bad_sigma(bad: object) -> None:
    with pytest.raises(InputError, match=r"^sigma = .*allowed range \[0, 4\]") as info:
        solve_design(bad)  # type: ignore[arg-type]
    msg = str(info.value)
    assert "sigma" in msg and repr(bad) in msg, msg
    assert f"[0, {SIGMA_MAX:g}]" in msg, msg
    assert isinstance(info.value, ValueError)


def test_convergence_error_carries_diagnostics(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []

    def failing_solve(fn, residual, guess, params, tol=1e-9):
        calls.append(1)
        return np.asarray(guess, dtype=float), False, 40, 1.0

    # design.py calls the name it imported from envelope.system.
    monkeypatch.setattr(design_module, "solve", failing_solve)
    with pytest.raises(ConvergenceError, match="did not converge") as info:
        solve_design(1.0)
    assert calls, "the patched Newton solve was never called"
    d = info.value.diagnostics
    assert d["iterations"] == 40 and d["residual"] == 1.0
    assert "continuation_steps" in d
    assert not isinstance(info.value, InputError)
