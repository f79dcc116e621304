"""The result of :func:`envelope.loads.load_table`: one shape's loads by station and in summary.

Its columns and summary keys: docs/outputs.md#load-tables; the stress columns of an
envelope as built: docs/stress.md.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from .errors import InputError
from .profile import readonly

#: Per-station columns of a :class:`LoadTable`, in table order.
COLUMN_FIELDS = ("s", "r", "z", "theta_deg", "Q", "tendon_load", "pressure", "gore_width")

#: Per-station columns of the envelope as built (docs/stress.md), present with a build
#: only: the tape load with tapes, its safety factor with a tape strength too, the
#: thickness always, the film stresses, temperature and safety factor with a film table.
BUILD_FIELDS = ("tape_load", "film_thickness", "film_stress_meridional", "film_stress_hoop",
                "film_temperature", "tape_safety_factor", "film_safety_factor")

#: Scalars of the envelope as built (None, and left out of the summary, when not defined).
_BUILD_SCALARS = ("envelope_weight", "tape_strength", "max_tape_load", "s_at_max_tape_load",
                  "min_tape_safety_factor", "s_at_min_tape_safety_factor", "film_temperature_K",
                  "film_modulus", "film_strength", "max_film_stress_meridional",
                  "s_at_max_film_stress_meridional", "max_film_stress_hoop",
                  "s_at_max_film_stress_hoop", "min_film_safety_factor",
                  "s_at_min_film_safety_factor")

@dataclass(frozen=True)
class LoadTable:
    """Loads on one shape of a sized balloon, by station and in summary, SI units.

    Attributes
    ----------
    altitude : float or None
        Geometric altitude of the shape, m; None for the design shape given
        without an altitude.
    sigma : float
        Shape factor Sigma of the balloon.
    tau : float
        Volume ratio ``V_design / V`` (1 at float).
    n_tendons : int
        Number of tendons N (one per gore seam).
    s, r, z : ndarray, shape (n,)
        Arc length from the base, radius and height above the base, m.
    theta_deg : ndarray, shape (n,)
        Tangent angle from the vertical axis, degrees (-90 at the apex).
    Q : ndarray, shape (n,)
        Meridional tension per radian of azimuth, N/rad (``Q * L``).
    tendon_load : ndarray, shape (n,)
        Load on each tendon, N (``2*pi*Q*L/N``).
    pressure : ndarray, shape (n,)
        Differential pressure (gas minus air), Pa.
    gore_width : ndarray, shape (n,)
        Finished gore width ``2*pi*r_d/N``, m (arc width).
    payload_weight : float
        L, N.
    length_scale : float
        lambda, m.
    specific_buoyancy : float
        b_d at float, N/m^3 (the lift gas gives ``tau*b_d`` at this altitude).
    theta0_deg : float
        Tangent angle at the base, degrees.
    a : float
        Height of the base above the zero-pressure level, nondimensional (<= 0).
    zero_pressure_level : float
        Height of the zero-pressure level above the base, m (``-a*lambda``).
    length : float
        Meridian length l, m.
    height, diameter : float
        Base to apex, and twice the largest radius, m.
    cross_section : float
        Largest cross-section ``pi*r_max**2``, m^2.
    volume : float
        Gas volume, m^3.
    area, design_area : float
        Surface area of this shape and of the design shape, m^2.
    gross_lift : float
        ``tau*b_d*V``, N; equals ``payload_weight + film_weight`` for a plain film,
        ``payload_weight + envelope_weight`` with a build.
    film_weight : float
        Film weight ``areal_density*g*design_area``, N (the gore film alone with a build).
    apex_pressure : float
        Differential pressure at the apex, Pa.
    tendon_load_base, tendon_load_apex, tendon_load_max : float
        Load on each tendon at the base, at the apex and the largest along
        the meridian (found on the solution polynomial, not only at stations), N.
    s_at_max, z_at_max : float
        Arc length and height of the largest tendon load, m. When Q is
        constant (Sigma = 0) the location is not meaningful.
    base_vertical_force : float
        ``N * tendon_load_base * cos(theta0)``, N: the payload weight.
    tape_load : ndarray or None
        Force in each tape, its own share ``(1 - phi)*T/N`` of the ring force, N (with tapes).
    film_thickness : ndarray or None
        Gore film plus the caps that lie there, m (with a build).
    film_stress_meridional, film_stress_hoop : ndarray or None
        The film's meridional stress ``phi*T/(c*t)`` and its hoop stress in the lobes
        between the tapes, Pa (with a film table); NaN inside the fittings.
    film_temperature : ndarray or None
        K, the same at every station of one shape (with a film table).
    tape_safety_factor : ndarray or None
        Tape strength over ``tape_load`` (with tapes and a tape strength).
    film_safety_factor : ndarray or None
        Film strength at its temperature over the larger of the two film stresses
        (with a film table); NaN inside the fittings.
    envelope_weight : float or None
        Gore film, caps and tapes, N (with a build): ``gross_lift - payload_weight``.
    tape_strength : float or None
        N.
    max_tape_load, s_at_max_tape_load : float or None
        The largest tape load along the meridian (on the solution polynomials), N, and
        its arc length, m; ``min_tape_safety_factor`` (strength over it) is there too.
    min_tape_safety_factor, s_at_min_tape_safety_factor : float or None
    film_temperature_K, film_modulus, film_strength : float or None
        The film's temperature (K), modulus and strength at it (Pa).
    max_film_stress_meridional, s_at_max_film_stress_meridional : float or None
    max_film_stress_hoop, s_at_max_film_stress_hoop : float or None
        The largest film stresses along the meridian (found on the solution
        polynomials, between the stations too), Pa, and where, m.
    min_film_safety_factor, s_at_min_film_safety_factor : float or None
        Film strength over the larger of the two largest stresses, and where, m.
    stress_assumptions : tuple of str
        What the stress figures assumed where data were missing (empty if nothing).
    """

    altitude: float | None
    sigma: float
    tau: float
    n_tendons: int
    s: np.ndarray
    r: np.ndarray
    z: np.ndarray
    theta_deg: np.ndarray
    Q: np.ndarray
    tendon_load: np.ndarray
    pressure: np.ndarray
    gore_width: np.ndarray
    payload_weight: float
    length_scale: float
    specific_buoyancy: float
    theta0_deg: float
    a: float
    zero_pressure_level: float
    length: float
    height: float
    diameter: float
    cross_section: float
    volume: float
    area: float
    design_area: float
    gross_lift: float
    film_weight: float
    apex_pressure: float
    tendon_load_base: float
    tendon_load_apex: float
    tendon_load_max: float
    s_at_max: float
    z_at_max: float
    base_vertical_force: float
    tape_load: np.ndarray | None = None
    film_thickness: np.ndarray | None = None
    film_stress_meridional: np.ndarray | None = None
    film_stress_hoop: np.ndarray | None = None
    film_temperature: np.ndarray | None = None
    tape_safety_factor: np.ndarray | None = None
    film_safety_factor: np.ndarray | None = None
    envelope_weight: float | None = None
    tape_strength: float | None = None
    max_tape_load: float | None = None
    s_at_max_tape_load: float | None = None
    min_tape_safety_factor: float | None = None
    s_at_min_tape_safety_factor: float | None = None
    film_temperature_K: float | None = None
    film_modulus: float | None = None
    film_strength: float | None = None
    max_film_stress_meridional: float | None = None
    s_at_max_film_stress_meridional: float | None = None
    max_film_stress_hoop: float | None = None
    s_at_max_film_stress_hoop: float | None = None
    min_film_safety_factor: float | None = None
    s_at_min_film_safety_factor: float | None = None
    stress_assumptions: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        n = np.shape(self.s)
        for name in COLUMN_FIELDS + BUILD_FIELDS:
            if name in BUILD_FIELDS and getattr(self, name) is None:
                continue
            arr = readonly(getattr(self, name))
            if arr.ndim != 1 or arr.shape != n:
                raise InputError(f"LoadTable.{name} must be 1-D of shape {n}, got {arr.shape}")
            object.__setattr__(self, name, arr)

    @property
    def n_stations(self) -> int:
        """Number of stations, base to apex."""
        return int(self.s.shape[0])

    @property
    def is_design(self) -> bool:
        """True for the fully inflated shape (tau = 1)."""
        return self.tau == 1.0 and self.a == 0.0

    @property
    def apex_tension_total(self) -> float:
        """Meridional tension at the apex summed over all tendons, ``2*pi*Q_apex*L``, N.

        The load the apex fitting carries from the tendons.
        """
        return self.n_tendons * self.tendon_load_apex

    @property
    def column_fields(self) -> tuple[str, ...]:
        """Names of the per-station columns this table has, in table order."""
        return COLUMN_FIELDS + tuple(f for f in BUILD_FIELDS if getattr(self, f) is not None)

    def columns(self) -> dict[str, np.ndarray]:
        """The per-station arrays by field name, in table order."""
        return {name: getattr(self, name) for name in self.column_fields}

    def summary(self) -> dict[str, Any]:
        """Every scalar, in a fixed order, keys with units (plain Python numbers)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            if f.name in COLUMN_FIELDS or f.name in BUILD_FIELDS or f.name == "stress_assumptions":
                continue
            v = getattr(self, f.name)
            if f.name in _BUILD_SCALARS and v is None:
                continue
            plain = v if v is None or isinstance(v, int) else float(v)
            out[_SUMMARY_KEYS.get(f.name, f.name)] = plain
        out["apex_tension_total_N"] = float(self.apex_tension_total)
        out["n_stations"] = self.n_stations
        return out


#: Unit suffix of each summary key ("" for a nondimensional figure or a count).
_UNITS = {"altitude": "m", "payload_weight": "N", "length_scale": "m",
          "specific_buoyancy": "N_m3", "zero_pressure_level": "m", "length": "m",
          "height": "m", "diameter": "m", "cross_section": "m2", "volume": "m3", "area": "m2",
          "design_area": "m2", "gross_lift": "N", "film_weight": "N", "apex_pressure": "Pa",
          "tendon_load_base": "N", "tendon_load_apex": "N", "tendon_load_max": "N",
          "s_at_max": "m", "z_at_max": "m", "base_vertical_force": "N",
          "envelope_weight": "N", "tape_strength": "N", "max_tape_load": "N",
          "s_at_max_tape_load": "m", "s_at_min_tape_safety_factor": "m", "film_modulus": "Pa",
          "film_strength": "Pa", "max_film_stress_meridional": "Pa",
          "s_at_max_film_stress_meridional": "m", "max_film_stress_hoop": "Pa",
          "s_at_max_film_stress_hoop": "m", "s_at_min_film_safety_factor": "m"}
_SUMMARY_KEYS = {k: f"{k}_{u}" for k, u in _UNITS.items()} | {
    "s_at_max": "s_at_max_tendon_load_m", "z_at_max": "z_at_max_tendon_load_m"}


__all__ = ["BUILD_FIELDS", "COLUMN_FIELDS", "LoadTable"]
