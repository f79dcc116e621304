"""The design shape with caps and load tapes: collocation in phases (SPEC section 10).

Newton starts from the plain film's design shape (same Sigma), evaluated on
the phased mesh; if it does not converge, the caps' and tapes' weights are
brought in by continuation from zero. The phase layout is drawn for the
cap edges at the solved length (they move with the unknown ``l``), and the
shape re-solved on it when that layout differs from the starting one.
"""

from __future__ import annotations

import time

import numpy as np

from .errors import ConvergenceError, InputError
from .model import N_STATES, is_natural, lam_from_sigma
from .phased import PhasedMeshSpec, PhaseLayout, layout_for, phase_bounds, weight_parameters
from .shape import DesignShape, SolverDiagnostics
from .system import MeshSpec, solve
from .weight import WeightModel


def solve_phased_design(sigma: float, weight: WeightModel,
                        mesh: MeshSpec | PhaseLayout) -> DesignShape:
    """Design shape with the weight distribution ``weight`` (caps, tapes).

    Parameters
    ----------
    sigma : float
        Shape factor of the gore film, already checked.
    weight : WeightModel
        Not uniform.
    mesh : MeshSpec or PhaseLayout
        A base mesh whose grading each phase takes over, or the phase layout itself
        (kept as given: for convergence studies).

    Raises
    ------
    InputError
        The longest cap is as long as the meridian or longer: the plain film's
        (where the continuation from the plain film starts) or the solved one.
    ConvergenceError
        Newton did not converge, also by continuation in the caps' weight.
    """
    from .design import solve_design  # the plain film's shape starts this one

    start = time.perf_counter()
    plain = solve_design(sigma, mesh=mesh if isinstance(mesh, MeshSpec) else _BASE)
    l_guess = plain.length
    if weight.longest_cap >= l_guess:
        # No phase below the cap: and a solve started beyond it may land on a
        # far-off branch that no continuation from the plain film reaches.
        _too_long(weight, l_guess)
    fixed = isinstance(mesh, PhaseLayout)
    layout = mesh if fixed else layout_for(mesh, phase_bounds(weight, l_guess))
    bounds = phase_bounds(weight, l_guess)
    p = plain.sample(layout.mesh(bounds).point_t() * plain.length)
    guess = np.concatenate((np.vstack((p.theta, p.Q, p.r, p.z)).T.ravel(), [l_guess]))
    sol, ok, iters, res, steps = _solve_with_continuation(layout, sigma, weight, guess)
    if ok and not fixed:
        new = layout_for(mesh, phase_bounds(weight, float(sol[-1])))
        if new != layout:
            # Redraw the phases for the edges where they ended up, and re-solve there.
            old_mesh = layout.mesh(phase_bounds(weight, float(sol[-1])))
            x = old_mesh.evaluate(sol[:-1].reshape(-1, N_STATES).T,
                                  new.mesh(phase_bounds(weight, float(sol[-1]))).point_t())
            sol2, ok2, iters, res = _solve(new, sigma, weight, np.concatenate(
                (x.T.ravel(), [sol[-1]])))
            if ok2:
                layout, sol = new, sol2
            else:
                ok = False
    length = float(sol[-1])
    if ok and weight.longest_cap >= length:
        _too_long(weight, length)
    if not ok:
        raise ConvergenceError(
            f"design shape for sigma = {sigma:g} with caps and tapes did not converge",
            {"iterations": iters, "residual": res, "continuation_steps": steps})
    x = sol[:-1].reshape(-1, N_STATES).T
    spec = PhasedMeshSpec(layout, tuple(phase_bounds(weight, length).tolist()))
    diag = SolverDiagnostics("collocation-newton-phased", 0, "converged", iters, res,
                             continuation_steps=steps, seconds=time.perf_counter() - start)
    return DesignShape.converged(diag, sigma=sigma, tau=1.0, a=0.0, length=length,
                                 mesh_spec=spec, states=x, design_radius=x[2], weight=weight)


class CapTooLongError(InputError):
    """The longest cap reaches the base: ``length`` is the meridian it must stay below."""

    def __init__(self, message: str, length: float) -> None:
        super().__init__(message)
        self.length = length


def _too_long(weight: WeightModel, length: float) -> None:
    raise CapTooLongError(f"cap length = {weight.longest_cap:.6g} is out of range; allowed "
                          f"(0, {length:.6g}) (the meridian length, units of lambda)", length)


#: The base mesh behind a phase layout given directly (only its plain start shape).
_BASE = MeshSpec(20, 4, 0.25, 1.0, 1.0)


def _solve(layout: PhaseLayout, sigma: float, weight: WeightModel,
           guess: np.ndarray) -> tuple[np.ndarray, bool, int, float]:
    systems = layout.systems()
    params = np.concatenate(([lam_from_sigma(sigma)], weight_parameters(weight)))
    sol, ok, iters, res = solve(systems.design, systems.design_residual, guess, params)
    x = sol[:-1].reshape(-1, N_STATES).T
    # The bottom phase must keep a positive length: l beyond the longest cap.
    ok = ok and is_natural(x, 0.0, -1e-10) and sol[-1] > weight.longest_cap
    return sol, ok, iters, res


def _solve_with_continuation(layout: PhaseLayout, sigma: float, weight: WeightModel,
                             guess: np.ndarray) -> tuple[np.ndarray, bool, int, float, int]:
    """Newton at full weight; else continuation in the weight scale from 0 with step halving."""
    sol, ok, iters, res = _solve(layout, sigma, weight, guess)
    if ok:
        return sol, ok, iters, res, 0
    alpha, step, steps = 0.0, 0.25, 0
    sol, ok, iters, res = _solve(layout, sigma, weight.scaled(0.0), guess)
    while ok and alpha < 1.0 and steps < 200:
        nxt = min(1.0, alpha + step)
        cand, ok_n, iters, res = _solve(layout, sigma, weight.scaled(nxt), sol)
        steps += 1
        if ok_n:
            alpha, sol, step = nxt, cand, step * 1.5
        elif step < 1e-4:
            ok = False
        else:
            step *= 0.5
    return sol, ok and alpha == 1.0, iters, res, steps
