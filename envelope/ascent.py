"""Partially inflated (ascent) shapes by continuation from the design shape.

Below float the same film (length ``l``, weight ``Lam*r_d(s)`` per unit arc)
holds ``1/tau`` of the design volume. The unknowns are theta0 and the height
``a`` of the base above the zero-pressure level. Near ``tau = 1`` the branch
is almost vertical in the ``(tau, a)`` plane, so the solver walks it by
pseudo-arclength continuation in the plane ``(a/l, ln tau)`` from the design
point, and lands on each requested tau with a Newton solve at fixed tau.
No parameters depend on Sigma or tau.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from .collocation import CollocationMesh
from .errors import ConvergenceError, InputError
from .model import N_STATES, is_natural
from .phased import PhasedMeshSpec, PhasedSystems, layout_for, phase_bounds, weight_parameters
from .shape import AscentShape, DesignShape, SolverDiagnostics
from .system import ASCENT_MESH, MeshSpec, Systems, solve
from .validate import check_mesh_spec, check_real, check_sequence

#: Largest volume ratio accepted (the balloon at about 5 % of its float volume
#: has tau = 20; 1000 is far below any launch).
TAU_MAX = 1.0e4

#: Continuation step in the scaled plane (a/l, ln tau): first, smallest, largest.
_FIRST_STEP = 0.01
_MIN_STEP = 1e-7
_MAX_STEP = 2.0
_MAX_STEPS = 2000
_GROW = 2.0


def solve_ascent(design: DesignShape, tau: float, *, mesh: MeshSpec = ASCENT_MESH) -> AscentShape:
    """Solve the partially inflated shape at volume ratio ``tau``.

    Parameters
    ----------
    design : DesignShape
        The fully inflated shape (its length and radius are reused).
    tau : float
        Volume ratio ``V_design / V``, in [1, TAU_MAX].
    mesh : MeshSpec
        Collocation mesh of the ascent shapes. The design radius r_d at its
        points is the design solution's own polynomial evaluated there.

    Returns
    -------
    AscentShape

    Raises
    ------
    InputError
        tau out of range or not a finite number.
    ConvergenceError
        The continuation could not reach tau.
    """
    return solve_ascent_series(design, [check_real("tau", tau, 1.0, TAU_MAX)], mesh=mesh)[0]


def solve_ascent_series(
    design: DesignShape,
    taus: Sequence[float],
    progress: Callable[[int], None] | None = None,
    *,
    mesh: MeshSpec = ASCENT_MESH,
) -> tuple[AscentShape, ...]:
    """Solve the ascent shapes for many tau in one warm-started continuation.

    Parameters
    ----------
    design : DesignShape
    taus : sequence of float, shape (m,)
        Volume ratios in [1, TAU_MAX], in any order (duplicates allowed).
    progress : callable, optional
        Called with the number of shapes finished so far, after each one.
    mesh : MeshSpec
        Collocation mesh of the ascent shapes (see :func:`solve_ascent`).

    Returns
    -------
    tuple of AscentShape, shape (m,)
        In the order of ``taus``.
    """
    if not isinstance(design, DesignShape):
        raise InputError("solve_ascent needs the DesignShape returned by solve_design")
    values = [check_real(f"taus[{i}]", t, 1.0, TAU_MAX)
              for i, t in enumerate(check_sequence(taus))]
    check_mesh_spec(mesh)
    if progress is not None and not callable(progress):
        raise InputError(f"progress = {progress!r} is not callable; allowed: a function of "
                         "the number of shapes done, or None", key="progress")
    if design.weight.is_uniform:
        return _sweep(design, values, progress, mesh)
    return _resolved(design, values, progress, mesh)


def _sweep(design: DesignShape, values: list[float], progress: Callable[[int], None] | None,
           mesh: MeshSpec) -> tuple[AscentShape, ...]:
    order = sorted(range(len(values)), key=values.__getitem__)
    walker = _BranchWalker(design, mesh)
    out: list[AscentShape | None] = [None] * len(values)
    for done, i in enumerate(order, start=1):
        out[i] = walker.reach(values[i])
        if progress is not None:
            progress(done)
    return tuple(s for s in out if s is not None)


#: Largest force balance error |tau*V - 1 - Lam*A_w| accepted for an ascent shape
#: with caps or tapes before the sweep is repeated on a finer mesh.
FORCE_BALANCE_TOL = 1e-6


def _resolved(design: DesignShape, values: list[float], progress: Callable[[int], None] | None,
              mesh: MeshSpec) -> tuple[AscentShape, ...]:
    """With caps or tapes: the sweep, again on finer meshes until every force balance holds.

    Heavy caps can pressurise the whole envelope (a > 0) and move the gas
    away from the apex, where the default mesh is refined: then the mesh with
    every interval halved, then a uniform one of as many intervals. A sweep
    that misses the balance on all three is an error: a shape is never
    returned as good when it is not. (A sweep that fails to converge raises
    at once: finer meshes did not help in the cases measured.)
    """
    finer = (mesh.refined(2), MeshSpec(2 * mesh.intervals, mesh.degree, mesh.base_fraction,
                                       1.0, 1.0))
    shapes = _sweep(design, values, progress, mesh)
    for candidate in (None, *finer):
        if candidate is not None:
            shapes = _sweep(design, values, None, candidate)
        worst = max((s.diagnostics.force_balance for s in shapes), default=0.0)
        if worst <= FORCE_BALANCE_TOL:
            return shapes
    raise ConvergenceError(
        f"ascent shapes for sigma = {design.sigma:g} with caps and tapes are not resolved: "
        f"force balance error {worst:.2g} above {FORCE_BALANCE_TOL:g} also on "
        f"{finer[-1].intervals} intervals", {"force_balance": worst})


class _BranchWalker:
    """Walks the ascent branch of one design shape toward growing tau."""

    def __init__(self, design: DesignShape, mesh: MeshSpec) -> None:
        self.design = design
        # With caps or tapes: the mesh graded like ``mesh`` in each phase between
        # cap edges (fixed material points here); the weight parameters follow r_d.
        self.mesh_spec: MeshSpec | PhasedMeshSpec = mesh
        self.weight_params = np.zeros(0)
        if not design.weight.is_uniform:
            bounds = phase_bounds(design.weight, design.length)
            self.mesh_spec = PhasedMeshSpec(layout_for(mesh, bounds), tuple(bounds.tolist()))
            self.weight_params = weight_parameters(design.weight)
        self.systems: Systems | PhasedSystems = self.mesh_spec.systems()
        m = self.mesh_spec.mesh()
        self.ns = N_STATES * m.n_points
        x0 = _design_on(design, self.systems, m, self.weight_params)
        # r_d at every column; its Gauss columns enter the equations.
        self.design_radius = x0[2]
        self.r_d = x0[2, m.gauss_columns()]
        # Current branch point [states..., a, ln tau] and the last few before it,
        # each with its arclength coordinate in the scaled plane (a/l, ln tau).
        self.point = np.concatenate((x0.T.ravel(), [0.0, 0.0]))
        self.history: list[tuple[float, np.ndarray]] = [(0.0, self.point)]
        self.step = _FIRST_STEP
        self.steps = 0
        # The last Newton solve's figures, for the diagnostics of a failure.
        self.last_iterations = 0
        self.last_residual = math.nan

    # -- geometry of the continuation plane ----------------------------------
    def _plane(self, w: np.ndarray) -> np.ndarray:
        return np.array([w[self.ns] / self.design.length, w[self.ns + 1]])

    def _secant(self) -> np.ndarray | None:
        """Unit secant (da/l, d ln tau) of the last step, or None before the first."""
        if len(self.history) < 2:
            return None
        d = self._plane(self.history[-1][1]) - self._plane(self.history[-2][1])
        return d / np.hypot(*d)

    def _weights(self, sigma: float) -> list[float]:
        """Lagrange weights of the last (up to three) points at arclength ``sigma``."""
        knots = [si for si, _ in self.history[-3:]]
        out = []
        for i, si in enumerate(knots):
            c = 1.0
            for j, sj in enumerate(knots):
                if j != i:
                    c *= (sigma - sj) / (si - sj)
            out.append(c)
        return out

    def _extrapolate(self, sigma: float) -> np.ndarray:
        """Polynomial (up to quadratic) through the last points, at arclength ``sigma``."""
        pts = [w for _, w in self.history[-3:]]
        weights = self._weights(sigma)
        out = weights[0] * pts[0]
        for c, w in zip(weights[1:], pts[1:], strict=True):
            out = out + c * w
        return out

    def _predict(self, ds: float) -> np.ndarray:
        if len(self.history) < 2:
            # Off the design point, the branch leaves toward negative a.
            guess = self.point.copy()
            guess[self.ns] -= ds * self.design.length
            return guess
        return self._extrapolate(self.history[-1][0] + ds)

    def _predict_at(self, log_tau: float) -> np.ndarray:
        """Predicted branch point where ln tau equals ``log_tau``."""
        s0, w0 = self.history[-1]
        s1, w1 = self.history[-2]
        lt = self.ns + 1
        sigma = s0 + (log_tau - w0[lt]) * (s0 - s1) / (w0[lt] - w1[lt])
        if len(self.history) >= 3:
            # Newton on the quadratic ln tau(sigma) through the last three
            # points (Newton's divided differences, in floats), from the secant.
            (x0, p0), (x1, p1), (x2, p2) = self.history[-3:]
            y0, y1, y2 = p0[lt], p1[lt], p2[lt]
            d01, d12 = (y1 - y0) / (x1 - x0), (y2 - y1) / (x2 - x1)
            d012 = (d12 - d01) / (x2 - x0)
            for _ in range(8):
                f = y0 + (sigma - x0) * (d01 + (sigma - x1) * d012) - log_tau
                df = d01 + (2.0 * sigma - x0 - x1) * d012
                if df <= 0:
                    break
                sigma -= f / df
                if abs(f / df) < 1e-12 * max(1.0, abs(sigma)):
                    break
        return self._extrapolate(sigma)

    def _rewind(self) -> None:
        """Drop the current point and go back to the one before it."""
        if len(self.history) > 1:
            self.history.pop()
            self.point = self.history[-1][1]

    def _accept(self, new: np.ndarray) -> None:
        ds = float(np.hypot(*(self._plane(new) - self._plane(self.point))))
        self.history = self.history[-2:] + [(self.history[-1][0] + ds, new)]
        self.point = new

    # -- solves ----------------------------------------------------------------
    def _arclength_step(self) -> bool:
        secant = self._secant()
        tangent = np.array([-1.0, 0.0]) if secant is None else secant
        params = np.concatenate((
            [self.design.lam, self.design.length], self.r_d, self.weight_params,
            self.point[self.ns:],
            [tangent[0] / self.design.length, tangent[1]], [self.step]))
        sol, ok, iters, res = solve(self.systems.arclength, self.systems.arclength_residual,
                                    self._predict(self.step), params, tol=1e-6)
        self.steps += 1
        self.last_iterations, self.last_residual = iters, res
        ok = ok and _is_physical(sol[:self.ns].reshape(-1, N_STATES).T)
        # Only move forward in tau once past the first step: the branch is a graph over ln tau.
        ok = ok and (secant is None or sol[self.ns + 1] > self.point[self.ns + 1] - 1e-12)
        if ok:
            self._accept(sol)
            factor = _GROW if iters <= 4 else 1.2 if iters <= 5 else 0.7
            self.step = min(self.step * factor, _MAX_STEP)
        else:
            self.step *= 0.5
        return ok

    def _fixed_tau(self, log_tau: float) -> tuple[np.ndarray, bool, int, float]:
        """Newton at fixed tau from the branch's prediction there."""
        guess = self._predict_at(log_tau)
        params = np.concatenate(([self.design.lam, log_tau, self.design.length], self.r_d,
                                 self.weight_params))
        v = np.concatenate((guess[:self.ns], [guess[self.ns]]))
        sol, ok, iters, res = solve(self.systems.ascent, self.systems.ascent_residual, v, params)
        self.steps += 1
        self.last_iterations, self.last_residual = iters, res
        ok = ok and _is_physical(sol[:self.ns].reshape(-1, N_STATES).T)
        return sol, ok, iters, res

    def reach(self, tau: float) -> AscentShape:
        """Walk on to ``tau`` (not below the current point) and solve there."""
        start = time.perf_counter()
        if tau == 1.0:
            return self._shape(self.point[:self.ns], 0.0, 1.0, 0, 0.0, start)
        target = math.log(tau)
        # The budget is per target: a sweep of m taus may take m times as many
        # solves (one landing each) without ever stalling.
        budget = self.steps + _MAX_STEPS
        while self.steps < budget:
            lt = self.point[self.ns + 1]
            secant = self._secant()
            if secant is not None and lt + self.step * secant[1] >= target:
                # The target lies within the next step, or already behind the
                # current point (a step may overshoot): the secant through the
                # last two points predicts it, by extrapolation or interpolation.
                sol, ok, iters, res = self._fixed_tau(target)
                if ok:
                    if target > lt:
                        self._accept(np.concatenate((sol, [target])))
                    return self._shape(sol[:self.ns], sol[self.ns], tau, iters, res, start)
                if target <= lt:
                    # The last step jumped too far past the target to land on it
                    # from there: step back to the point before and walk closer.
                    self._rewind()
                    lt = self.point[self.ns + 1]
                    secant = self._secant()
                    if secant is None:
                        self.step *= 0.25
                        continue
                # Too far for one Newton solve: shorten the step and walk closer.
                self.step = 0.5 * max((target - lt) / max(secant[1], 1e-12), _MIN_STEP)
            if not self._arclength_step() and self.step < _MIN_STEP:
                break
        raise ConvergenceError(
            f"ascent shape for sigma = {self.design.sigma:g}, tau = {tau:g} did not converge: "
            f"continuation stalled at tau = {math.exp(self.point[self.ns + 1]):.6g}",
            {"continuation_steps": self.steps, "iterations": self.last_iterations,
             "residual": self.last_residual, "step": self.step,
             "reached_tau": math.exp(self.point[self.ns + 1]), "a": self.point[self.ns]})

    def _shape(self, states: np.ndarray, a: float, tau: float, iters: int, res: float,
               start: float) -> AscentShape:
        x = states.reshape(-1, N_STATES).T
        diag = SolverDiagnostics("collocation-continuation", 0, "converged", iters, res,
                                 continuation_steps=self.steps,
                                 seconds=time.perf_counter() - start)
        return AscentShape.converged(
            diag, sigma=self.design.sigma, tau=tau, a=float(a), length=self.design.length,
            mesh_spec=self.mesh_spec, states=x, design_radius=self.design_radius,
            weight=self.design.weight)


def _design_on(design: DesignShape, systems: Systems | PhasedSystems, mesh: CollocationMesh,
               weight_params: np.ndarray) -> np.ndarray:
    """The design shape re-solved on the ascent mesh, shape (4, n_points).

    Starting from the design's polynomials evaluated on this mesh, Newton
    converges in a few iterations to the design shape's own discrete solution
    here. The ascent equations then read r_d at their collocation points from
    a solution on the same mesh, with no interpolation error, and the branch
    starts exactly on the discrete design point.
    """
    p = design.sample(mesh.point_t() * design.length)
    guess = np.concatenate((np.vstack((p.theta, p.Q, p.r, p.z)).T.ravel(), [design.length]))
    sol, ok, iters, res = solve(systems.design, systems.design_residual, guess,
                                np.concatenate(([design.lam], weight_params)))
    if not ok:
        raise ConvergenceError(
            f"design shape for sigma = {design.sigma:g} did not converge on the ascent mesh",
            {"iterations": iters, "residual": res})
    return sol[:-1].reshape(-1, N_STATES).T


def _is_physical(x: np.ndarray) -> bool:
    """theta0 in [0, pi/2) (it tends to 0 as tau grows), r >= 0 and Q > 0 everywhere.

    At large tau the film near the base hangs almost on the axis (r of order
    theta0*s), where the polynomials may dip below zero by a discretisation
    error; a wrong branch crosses the axis by far more than 1e-6 of r_max.
    """
    return is_natural(x, -1e-9, -1e-6 * float(np.max(x[2])))
