"""The design check: the worst tape and film figures over the flight against required factors.

The model: docs/stress.md#design-check. :func:`design_figures` reads the load
tables of one balloon (the float shape and every ascent altitude,
:func:`envelope.loads.load_tables`) and returns what a summary reports: the
mass breakdown, the smallest safety factors and the largest film stresses
with the altitude and arc length where they occur, and each criterion of
:class:`DesignCriteria` with its worst value and PASS/FAIL.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .errors import InputError
from .loads import LoadTable
from .sizing import SizedBalloon
from .validate import check_real
from .worst import WorstFigures

#: The criteria a design is checked against: (name, the LoadTable scalar and its arc length).
CRITERIA = {"tape_safety_factor": ("min_tape_safety_factor", "s_at_min_tape_safety_factor"),
            "film_safety_factor": ("min_film_safety_factor", "s_at_min_film_safety_factor")}

#: Largest required safety factor accepted (a larger one is almost surely a typing error).
FACTOR_MAX = 100.0


@dataclass(frozen=True)
class DesignCriteria:
    """Required smallest safety factors; None: not checked.

    Attributes
    ----------
    tape_safety_factor : float or None
        Tape strength over the tape's own load, in [1, 100].
    film_safety_factor : float or None
        Film strength at its temperature over the larger principal film stress, in [1, 100].
    """

    tape_safety_factor: float | None = None
    film_safety_factor: float | None = None

    def __post_init__(self) -> None:
        for name in CRITERIA:
            v = getattr(self, name)
            if v is not None:
                object.__setattr__(self, name, check_real(name, v, 1.0, FACTOR_MAX))


def _extreme(tables: Sequence[LoadTable | WorstFigures], value: str, where: str,
             smallest: bool) -> tuple[float | None, float | None, float | None]:
    """The smallest (or largest) ``value`` over ``tables``: (value, altitude, s)."""
    have = [t for t in tables if getattr(t, value) is not None
            and math.isfinite(getattr(t, value))]
    if not have:
        return None, None, None
    pick = min if smallest else max
    t = pick(have, key=lambda x: getattr(x, value))
    return float(getattr(t, value)), t.altitude, float(getattr(t, where))


def design_figures(balloon: SizedBalloon, tables: Sequence[LoadTable | WorstFigures],
                   criteria: DesignCriteria | None = None) -> dict[str, Any]:
    """Mass breakdown, worst stress figures over the flight and the design check.

    Parameters
    ----------
    balloon : SizedBalloon
        With a build.
    tables : sequence of LoadTable or WorstFigures
        One per shape (the float shape and every ascent altitude) of ``balloon``: the
        load tables or their worst figures (:func:`envelope.worst.worst_figures`).
    criteria : DesignCriteria, optional
        The required factors; none checked by default.

    Returns
    -------
    dict
        ``film_mass_kg``, ``cap_mass_kg``, ``cap_masses_kg``, ``tape_mass_kg``, ``seam_mass_kg``,
        ``envelope_mass_kg``, ``film_thickness_m``, ``tape_strength_N``;
        ``min_tape_safety_factor``, ``min_film_safety_factor``,
        ``max_film_stress_meridional_Pa``, ``max_film_stress_hoop_Pa``, each with
        ``_altitude_m`` and ``_s_m`` (None where not defined);
        ``min_tape_safety_factor_tape_load_N`` (the tape load there);
        ``design_check`` = {criterion: {"required", "value", "pass",
        "altitude_m", "s_m"}} and ``design_check_pass`` (True only if every
        criterion given passes); ``stress_assumptions`` (what was assumed
        where data were missing, in words).
    """
    if not isinstance(balloon, SizedBalloon):
        raise InputError(f"balloon must be a SizedBalloon, got {type(balloon).__name__}")
    criteria = DesignCriteria() if criteria is None else criteria
    if not isinstance(criteria, DesignCriteria):
        raise InputError(f"criteria must be a DesignCriteria, got {type(criteria).__name__}")
    b = balloon.build
    out: dict[str, Any] = {
        "film_mass_kg": balloon.film_mass,
        "cap_mass_kg": balloon.cap_mass,
        "cap_masses_kg": list(balloon.cap_masses),
        "tape_mass_kg": balloon.tape_mass,
        "seam_mass_kg": balloon.seam_mass,
        "envelope_mass_kg": balloon.envelope_mass,
        "film_thickness_m": balloon.film_thickness,
        "tape_strength_N": b.tape_strength if b is not None else None,
    }
    figures = (("min_tape_safety_factor", "s_at_min_tape_safety_factor", True),
               ("min_film_safety_factor", "s_at_min_film_safety_factor", True),
               ("max_film_stress_meridional", "s_at_max_film_stress_meridional", False),
               ("max_film_stress_hoop", "s_at_max_film_stress_hoop", False))
    found = {}
    for value, where, smallest in figures:
        v, h, s = _extreme(tables, value, where, smallest)
        key = value + ("_Pa" if value.startswith("max_") else "")
        out |= {key: v, f"{key}_altitude_m": h, f"{key}_s_m": s}
        found[value] = (v, h, s)
    low = found["min_tape_safety_factor"]
    tape_load = None
    if low[0] is not None and b is not None:
        # A tape safety factor is computed only with a tape strength.
        assert b.tape_strength is not None
        tape_load = b.tape_strength / low[0]
    out["min_tape_safety_factor_tape_load_N"] = tape_load
    check: dict[str, dict[str, Any]] = {}
    for name, (value, _) in CRITERIA.items():
        required = getattr(criteria, name)
        if required is None:
            continue
        v, h, s = found[value]
        check[name] = {"required": required, "value": v, "pass": v is not None and v >= required,
                       "altitude_m": h, "s_m": s}
    out["design_check"] = check
    out["design_check_pass"] = all(c["pass"] for c in check.values())
    notes: list[str] = []
    for t in tables:
        notes += [n for n in t.stress_assumptions if n not in notes]
    out["stress_assumptions"] = notes
    return out


__all__ = ["CRITERIA", "DesignCriteria", "design_figures"]
