"""The film lobe between two load tapes: its radius of normal curvature across the gore.

The derivation: docs/stress.md#the-lobe-between-two-tapes.

At a station of radius ``r`` and tangent angle ``theta`` the two tapes
bounding a gore lie on the parallel circle, a chord ``c_h = 2*r*sin(beta)``
apart (``beta = pi/N``). The film between them, of finished width ``w`` (as
cut) stretched by its hoop strain ``eps_h = N_h/(E_f*t)``, bulges along the
surface normal as a circular arc of radius ``R_n`` over the chord, in the
normal plane through the chord, subtending ``2*alpha``: ``c_h = 2*R_n*sin(alpha)``.

A panel lying on the surface of revolution follows the parallel circle
(length ``2*beta*r``); in the normal plane it is the arc of the surface's own
normal radius ``r/cos(theta)`` over the chord, of length
``L_s = 2*(r/cos(theta))*asin(sin(beta)*cos(theta))``; the rest of its length
is its excursion along the meridian, which the tapes' positions fix. Film
beyond (or short of) the parallel arc goes into the normal bulge:

    2*R_n*alpha = L_s + w*(1 + eps_h) - 2*beta*r,     N_h = p_lobe*R_n

with ``p_lobe = (1 - phi)*q`` the normal load the lobe carries. So an
unstretched arc-width panel on the float shape (``w = 2*beta*r``) has exactly
``R_n = r/cos(theta)``. With ``eps_h = K*R_n``, ``K = p_lobe/(E_f*t)`` and
``R_n = c_h/(2*sin(alpha))``, one equation in ``alpha`` remains per station:

    f(alpha) = c_h*alpha - w_e*sin(alpha) - w*K*c_h/2 = 0,
    w_e = L_s + w - 2*beta*r,

convex on [0, pi/2] with f(0) <= 0, so it has at most one root there; Newton's
method started at pi/2 (where f > 0 when there is a root) falls monotonically
onto it. Where ``f(pi/2) <= 0`` the panel holds more film than a semicircle
over the chord: the excess folds, ``alpha = pi/2`` and ``R_n = c_h/2``.
"""

from __future__ import annotations

import numpy as np

#: Newton iterations at most; from pi/2 the iterates fall monotonically and
#: converge quadratically once near the root (fewer than 60 even for a 1e-6 rad lobe).
_ITERATIONS = 200
#: Relative step at which the iteration stops (the error is then its square).
_TOLERANCE = 1e-13


def _alpha_minus_sin(a: np.ndarray) -> np.ndarray:
    """``a - sin(a)`` without the cancellation of the difference for small ``a``."""
    a2 = a * a
    series = a * a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0 * (1.0 - a2 / 72.0 * (
        1.0 - a2 / 110.0))))
    out: np.ndarray = np.where(a < 0.1, series, a - np.sin(a))
    return out


def lobe_half_angle(chord: np.ndarray, free_length: np.ndarray,
                    shift: np.ndarray) -> np.ndarray:
    """Half the angle ``alpha`` (rad) a lobe subtends, in [0, pi/2].

    The root of ``chord*alpha - free_length*sin(alpha) - shift`` (see the module).

    Parameters
    ----------
    chord : ndarray
        Tape-to-tape chord ``c_h``, m (> 0).
    free_length : ndarray
        ``w_e``: the film length the normal bulge has before stretching, m (> 0).
    shift : ndarray
        ``w*K*c_h/2`` (m, >= 0): the stretch term.

    Returns
    -------
    ndarray
        ``alpha``; pi/2 where the film is longer than a semicircle over the
        chord (folded); 0 where the lobe is flat (no more film than the chord,
        no stretch).
    """
    c, w, shift = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in
                                        (chord, free_length, shift)))
    half_pi = 0.5 * np.pi
    folded = _f(c, w, shift, np.full(c.shape, half_pi)) <= 0.0
    flat = ~folded & (shift <= 0.0) & (w <= c)
    a = np.where(flat, 0.0, half_pi)
    todo = np.flatnonzero(~folded & ~flat)
    # Start at the root of the cubic that bounds f from above (a - sin a <= a^3/6): f is
    # <= 0 there, so the first Newton step of the convex f lands right of the root and
    # the rest fall monotonically onto it (a few steps instead of some 20 from pi/2).
    a[todo] = np.minimum(_cubic_root(c[todo], w[todo], shift[todo]), half_pi)
    for _ in range(_ITERATIONS):
        if todo.size == 0:
            break
        at, ct, wt = a[todo], c[todo], w[todo]
        new = np.clip(at - _f(ct, wt, shift[todo], at) / (ct - wt * np.cos(at)), 0.0, half_pi)
        a[todo] = new
        todo = todo[np.abs(new - at) > _TOLERANCE * new]
    return a


def _cubic_root(c: np.ndarray, w: np.ndarray, shift: np.ndarray) -> np.ndarray:
    """The largest real root of ``w*a^3/6 + (c - w)*a - shift = 0`` (Cardano, or the
    trigonometric form when it has three real roots)."""
    p = 6.0 * (c - w) / w
    q = 6.0 * shift / w
    disc = (q / 2.0) ** 2 + (p / 3.0) ** 3
    with np.errstate(invalid="ignore", divide="ignore"):
        root = np.sqrt(np.maximum(disc, 0.0))
        one = np.cbrt(q / 2.0 + root) + np.cbrt(q / 2.0 - root)
        m = np.sqrt(np.maximum(-p / 3.0, 0.0))
        arg = np.clip(q / (2.0 * np.where(m > 0.0, m, 1.0) ** 3), -1.0, 1.0)
        three = 2.0 * m * np.cos(np.arccos(arg) / 3.0)
    out: np.ndarray = np.where(disc >= 0.0, one, three)
    return out


def _f(c: np.ndarray, w: np.ndarray, shift: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The lobe equation ``c*a - w*sin(a) - shift``, as ``(c - w)*a + w*(a - sin a) - shift``."""
    out: np.ndarray = (c - w) * a + w * _alpha_minus_sin(a) - shift
    return out


def lobe_radius(r: np.ndarray, theta: np.ndarray, width: np.ndarray, n_tapes: int,
                lobe_load: np.ndarray, modulus: float | np.ndarray,
                thickness: np.ndarray) -> np.ndarray:
    """The lobe's radius of normal curvature across the gore, ``R_n``, m.

    Parameters
    ----------
    r : ndarray
        Radius of the station (the tapes lie on its parallel circle), m (> 0).
    theta : ndarray
        Tangent angle from the axis, rad.
    width : ndarray
        Finished film width between two tapes (the gore width as cut), m.
    n_tapes : int
        Number of tapes N (>= 3), one per gore seam.
    lobe_load : ndarray
        Normal load the lobe carries, ``(1 - phi)*q``, Pa; where it is <= 0
        the lobe has no stretch (and no hoop stress, :func:`envelope.stress.film_stress_hoop`).
    modulus : float or ndarray
        Film Young's modulus E_f, Pa (> 0; ``inf`` for an inextensible film), one
        for all stations or one per station.
    thickness : ndarray
        Film thickness t, m (> 0).

    Returns
    -------
    ndarray
        ``R_n = c_h/(2*sin(alpha))``; ``inf`` for a flat unstretched panel.
    """
    r = np.asarray(r, dtype=float)
    beta = np.pi / n_tapes
    chord = 2.0 * r * np.sin(beta)
    x = np.sin(beta) * np.cos(np.asarray(theta, dtype=float))
    surface = chord * _asin_over(x)  # L_s, the surface's own normal arc over the chord
    width = np.asarray(width, dtype=float)
    free = surface + width - 2.0 * beta * r
    load = np.maximum(np.asarray(lobe_load, dtype=float), 0.0)
    shift = width * load / (modulus * np.asarray(thickness, dtype=float)) * chord / 2.0
    alpha = lobe_half_angle(chord, free, shift)
    with np.errstate(divide="ignore"):
        out: np.ndarray = chord / (2.0 * np.sin(alpha))
    return out


def _asin_over(x: np.ndarray) -> np.ndarray:
    """``asin(x)/x``, 1 at x = 0 (a flat top: theta = -pi/2)."""
    x2 = x * x
    series = 1.0 + x2 / 6.0 * (1.0 + 0.45 * x2 * (1.0 + x2 * 25.0 / 42.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        out: np.ndarray = np.where(np.abs(x) < 1e-3, series,
                                   np.arcsin(x) / np.where(x == 0.0, 1.0, x))
    return out


__all__ = ["lobe_half_angle", "lobe_radius"]
