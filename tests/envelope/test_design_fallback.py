"""The design solver's fallback, continuation in Sigma from 0, finds the same shape."""

from __future__ import annotations

import envelope.design as design


def test_continuation_in_sigma_when_the_direct_solve_fails(monkeypatch):
    direct = design.solve_design(2.5)
    real = design._solve_from
    calls = {"n": 0}

    def first_fails(systems, sigma, guess):
        calls["n"] += 1
        sol, ok, iters, res = real(systems, sigma, guess)
        return sol, ok and calls["n"] > 1, iters, res

    monkeypatch.setattr(design, "_solve_from", first_fails)
    fallback = design.solve_design(2.5)
    assert fallback.diagnostics.continuation_steps > 1
    assert abs(fallback.theta0 - direct.theta0) < 1e-10
    assert abs(fallback.length - direct.length) < 1e-9
    assert abs(fallback.force_balance_error) < 1e-8 * (1 + fallback.lam * fallback.design_area)
