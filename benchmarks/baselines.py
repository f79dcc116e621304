"""Scipy baselines for the benchmarks, independent of the CasADi collocation code.

- Design: :func:`envelope.shooting.shoot_design` (DOP853 shooting, Brent on
  theta0), the independent method of the tests;
  :func:`design_bvp` solves the same problem with solve_bvp.
- Ascent: :func:`ascent_continuation` solves the ascent boundary value problem
  with :func:`scipy.integrate.solve_bvp` by natural continuation in tau from
  the design shape. The design radius ``r_d(s)`` comes from the shooting design
  integrated densely with :func:`scipy.integrate.solve_ivp`; the right-hand
  side is :func:`envelope.model.shape_rhs` with ``xp=numpy``, vectorised over
  the mesh. Nothing here touches the collocation solver.

The continuation is the textbook one: solve at each target tau in increasing
order from the previous solution (and its mesh); when a step fails, halve it
and carry on, doubling it again after a success, down to a step floor and up
to a solve budget. A step fails when solve_bvp fails or lands on a spurious
(curled-over) meridian. Near tau = 1 at large Sigma the branch is almost
vertical in (tau, a) (docs/model.md#hard-regions), so the steps there become tiny: that
is the honest cost of this method.

Two things keep it from being hobbled: r_d is a quintic spline of the dense
design solution (evaluated in C), and the previous mesh is thinned where it
is far inside tolerance before each step (:func:`thin_mesh`); without them a
46-tau sweep at Sigma = 0.4 took 45 s instead of about 1.4 s.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import OdeSolution, solve_bvp, solve_ivp
from scipy.interpolate import BSpline, make_interp_spline

from envelope.model import BASE_VERTICAL_TENSION, lam_from_sigma, shape_rhs
from envelope.shooting import shoot_design

#: solve_bvp settings: tolerance on the collocation residual and the BCs, and
#: a node cap about twice the largest mesh a converged step needed (~12 000,
#: just above tau = 1 at Sigma = 2; ~1 000-3 000 elsewhere). A failing step
#: otherwise grows the mesh to the cap before it gives up: at 200 000 nodes
#: each failure cost ~10 s, and a halved step is cheaper.
BVP_TOL = 1e-8
BVP_MAX_NODES = 20_000
#: Step control of the natural continuation in tau.
MIN_DTAU = 1e-10
MAX_SOLVES = 2000
#: Mesh thinning between steps: merge interval pairs below BVP_TOL / THIN_FACTOR.
THIN_FACTOR = 20.0
#: Nodes of the first mesh, uniform in s.
INITIAL_NODES = 101
#: Samples of the dense design solution behind the r_d spline.
SPLINE_POINTS = 20_001


def _boundary_conditions(ya: np.ndarray, yb: np.ndarray, _p: np.ndarray) -> np.ndarray:
    """Base: r = z = 0 and Q cos(theta) = 1/(2 pi); apex: theta = -pi/2 and r = 0."""
    return np.array([ya[2], ya[3], ya[1] * math.cos(ya[0]) - BASE_VERTICAL_TENSION,
                     yb[0] + math.pi / 2, yb[2]])


def design_bvp(sigma: float, nodes: int = 41) -> tuple[float, float, bool]:
    """Design shape by :func:`scipy.integrate.solve_bvp`, the other scipy method.

    The unknowns are theta, Q, r, z on the normalised arc t = s/l with the
    length l as an unknown parameter; the start is the same closed-profile
    guess the collocation solver uses (plain numpy, :func:`initial_guess`),
    and the tolerance is BVP_TOL.

    Returns
    -------
    (theta0, length, success)
    """
    lam = lam_from_sigma(sigma)
    t = np.linspace(0.0, 1.0, nodes)
    guess = _design_guess(sigma, t)

    def fun(_t: np.ndarray, y: np.ndarray, p: np.ndarray) -> np.ndarray:
        d = shape_rhs(y[0], y[1], y[2], y[3], lam=lam, tau=1.0, a=0.0, r_d=y[2], xp=np)
        return p[0] * np.vstack(d)

    sol = solve_bvp(fun, _boundary_conditions, t, guess[0], p=[guess[1]], tol=BVP_TOL,
                    max_nodes=BVP_MAX_NODES)
    return float(sol.sol(0.0)[0]), float(sol.p[0]), bool(sol.success)


def _design_guess(sigma: float, t: np.ndarray) -> tuple[np.ndarray, float]:
    from envelope.collocation import CollocationMesh
    from envelope.design import initial_guess

    # A degree-1 mesh of 100 intervals has columns at the nodes and midpoints:
    # the guess function's own profile there, interpolated onto t.
    mesh = CollocationMesh(np.linspace(0.0, 1.0, 101), 1)
    g = initial_guess(mesh, sigma)
    x = g[:-1].reshape(-1, 4).T
    tc = mesh.point_t()
    return np.vstack([np.interp(t, tc, row) for row in x]), float(g[-1])


@dataclass(frozen=True)
class DesignProfile:
    """The shooting design shape, integrated densely along the meridian.

    Attributes
    ----------
    lam, length : float
        Film weight parameter and meridian length.
    dense : scipy.integrate.OdeSolution
        ``dense(s)`` gives ``(theta, Q, r, z)`` of the design at arc length ``s``.
    spline : scipy.interpolate.BSpline
        Quintic interpolant of ``r_d`` through ``SPLINE_POINTS`` samples of
        ``dense``: the same values to ~1e-15, and evaluated in C (the
        OdeSolution's per-segment Python loop took 80 % of each BVP solve).
    """

    lam: float
    length: float
    dense: OdeSolution = field(repr=False)
    spline: BSpline = field(repr=False)

    def radius(self, s: np.ndarray) -> np.ndarray:
        """Design radius ``r_d(s)``, clipped at 0 (the apex is on the axis)."""
        return np.maximum(self.spline(np.clip(s, 0.0, self.length)), 0.0)


def design_profile(sigma: float) -> DesignProfile:
    """Shoot the design shape and integrate it densely (DOP853, rtol 1e-12)."""
    shot = shoot_design(sigma)
    lam = lam_from_sigma(sigma)

    def rhs(_s: float, y: np.ndarray) -> list[float]:
        return list(shape_rhs(y[0], y[1], y[2], y[3], lam=lam, tau=1.0, a=0.0, r_d=y[2], xp=np))

    y0 = [shot.theta0, BASE_VERTICAL_TENSION / math.cos(shot.theta0), 0.0, 0.0]
    sol = solve_ivp(rhs, (0.0, shot.length), y0, method="DOP853", rtol=1e-12, atol=1e-14,
                    dense_output=True)
    s = np.linspace(0.0, shot.length, SPLINE_POINTS)
    spline = make_interp_spline(s, sol.sol(s)[2], k=5)
    return DesignProfile(lam, shot.length, sol.sol, spline)


@dataclass
class ContinuationResult:
    """Outcome of :func:`ascent_continuation`.

    Attributes
    ----------
    taus, theta0, a : ndarray, shape (m,)
        Target volume ratios (ascending) and the solved base angle (rad) and
        base height; NaN where not reached.
    success : ndarray of bool, shape (m,)
        Whether each target was solved.
    seconds : ndarray, shape (m,)
        Cumulative wall time when each target was solved (NaN if not).
    solves, failures : int
        solve_bvp calls in all, and how many of them failed.
    smallest_step : float
        Smallest accepted tau step.
    history : list of (tau, converged, nodes, seconds)
        Every solve_bvp call: its tau, outcome, mesh size and wall time.
    """

    taus: np.ndarray
    theta0: np.ndarray
    a: np.ndarray
    success: np.ndarray
    seconds: np.ndarray
    solves: int = 0
    failures: int = 0
    smallest_step: float = math.inf
    history: list[tuple[float, bool, int, float]] = field(default_factory=list)


class _AscentBVP:
    """The ascent BVP on s in [0, l] with the unknown parameter a."""

    def __init__(self, design: DesignProfile) -> None:
        self.design = design
        self.tau = 1.0

    def fun(self, s: np.ndarray, y: np.ndarray, p: np.ndarray) -> np.ndarray:
        r_d = self.design.radius(s)
        return np.vstack(shape_rhs(y[0], y[1], y[2], y[3], lam=self.design.lam, tau=self.tau,
                                   a=p[0], r_d=r_d, xp=np))

    def solve(self, tau: float, s: np.ndarray, y: np.ndarray, p: np.ndarray):
        self.tau = tau
        return solve_bvp(self.fun, _boundary_conditions, s, y, p, tol=BVP_TOL, bc_tol=BVP_TOL,
                         max_nodes=BVP_MAX_NODES)


def thin_mesh(x: np.ndarray, y: np.ndarray, rms: np.ndarray,
              factor: float = THIN_FACTOR) -> tuple[np.ndarray, np.ndarray]:
    """Drop every other node where both neighbouring intervals are far inside tolerance.

    solve_bvp only ever adds nodes, and a continuation step adds many: its
    first Newton pass from the previous solution stops with residuals just
    above the tolerance on most intervals, so it splits them all, and the
    mesh ratchets up by 10-100x along a sweep though a fresh solve needs a
    few hundred nodes. Merging two intervals multiplies the residual by about
    2**3-2**4, so pairs below ``tol/factor`` merge safely; solve_bvp refines
    again wherever it needs to.
    """
    keep = np.ones(x.size, dtype=bool)
    small = rms < BVP_TOL / factor
    i = 0
    while i + 1 < rms.size:
        if small[i] and small[i + 1]:
            keep[i + 1] = False
            i += 2
        else:
            i += 1
    return x[keep], y[:, keep]


def _physical(sol) -> bool:
    """A natural meridian: theta0 in (-1e-9, pi/2), theta in [-pi/2, pi/2), Q > 0, r >= 0, a <= 0.

    solve_bvp converges happily to spurious solutions after a long step, e.g.
    a meridian that curls over (theta down to -3.7 rad) with a ~ 0; they
    satisfy the ODE, the BCs and the force balance, so only the shape tells.
    r may dip below 0 by 1e-6 of r_max where the film hangs on the axis.
    """
    th, q, r = sol.y[0], sol.y[1], sol.y[2]
    return bool(-1e-9 < th[0] < math.pi / 2 and np.all(th > -math.pi / 2 - 1e-6)
                and np.all(th < math.pi / 2) and np.all(q > 0)
                and np.all(r > -1e-6 * np.max(r)) and sol.p[0] <= 1e-9)


def ascent_continuation(sigma: float | DesignProfile, taus: Sequence[float],
                        *, time_limit: float = math.inf) -> ContinuationResult:
    """Ascent shapes by solve_bvp with natural continuation in tau from the design.

    Parameters
    ----------
    sigma : float or DesignProfile
        Shape factor (the design is shot first) or a ready design profile.
    taus : sequence of float
        Target volume ratios >= 1; solved in ascending order.
    time_limit : float
        Give up (leaving the remaining targets unsolved) after this many seconds.

    Returns
    -------
    ContinuationResult
    """
    design = sigma if isinstance(sigma, DesignProfile) else design_profile(sigma)
    start = time.perf_counter()
    targets = np.sort(np.asarray(taus, dtype=float))
    m = targets.size
    out = ContinuationResult(targets, np.full(m, np.nan), np.full(m, np.nan),
                             np.zeros(m, dtype=bool), np.full(m, np.nan))
    problem = _AscentBVP(design)
    s = np.linspace(0.0, design.length, INITIAL_NODES)
    sol = problem.solve(1.0, s, design.dense(s), np.array([0.0]))
    out.solves += 1
    if not sol.success:
        out.failures += 1
        return out
    tau, step = 1.0, math.inf
    for i, target in enumerate(targets):
        while tau < target and out.solves < MAX_SOLVES:
            if time.perf_counter() - start > time_limit:
                return out
            dtau = min(step, target - tau)
            nxt = target if dtau == target - tau else tau + dtau
            t0 = time.perf_counter()
            cand = problem.solve(nxt, *thin_mesh(sol.x, sol.y, sol.rms_residuals), sol.p)
            out.solves += 1
            ok = bool(cand.success and _physical(cand))
            out.history.append((nxt, ok, cand.x.size, time.perf_counter() - t0))
            if ok:
                out.smallest_step = min(out.smallest_step, nxt - tau)
                # Grow the step after a success, unless the target clipped it.
                step = 2.0 * dtau if dtau == step else step
                tau, sol = nxt, cand
            else:
                out.failures += 1
                step = 0.5 * dtau
                if step < MIN_DTAU:
                    return out
        if tau < target:
            return out
        out.theta0[i], out.a[i] = sol.y[0, 0], sol.p[0]
        out.success[i] = True
        out.seconds[i] = time.perf_counter() - start
    return out
