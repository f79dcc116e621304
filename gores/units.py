"""Units for people: SI, or U.S. customary beside SI, converted by pint (no hand factors).

The toolkit computes in SI; this module only formats. ``"SI"`` prints
metres, kilograms, micrometres; ``"US"`` prints feet and inches, pounds,
mils and MCF (thousand cubic feet) first, the SI value after it. Every
figure is printed finely enough to convert back to the SI value within
0.1 mm (lengths: 0.001 in = 0.0254 mm, or 0.0001 ft = 0.03 mm).
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import TYPE_CHECKING

from envelope.errors import InputError

if TYPE_CHECKING:
    import pint

UNIT_SYSTEMS = ("SI", "US")


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry[float]:
    """The one pint registry (building one takes ~0.1 s, importing pint ~0.3 s: only for
    U.S. units, so an SI job never imports it)."""
    import pint

    return pint.UnitRegistry()


def check_units(units: object) -> str:
    """Return ``units`` if it is one of :data:`UNIT_SYSTEMS`, else raise InputError."""
    if units not in UNIT_SYSTEMS:
        raise InputError(f"units = {units!r} is not a unit system; allowed values "
                         f"{UNIT_SYSTEMS}", key="units")
    return str(units)


def convert(value: float, unit: str, to: str) -> float:
    """``value`` in ``unit`` expressed in ``to`` (pint unit names, e.g. ``"m"``, ``"ft"``)."""
    return float(registry().Quantity(value, unit).to(to).magnitude)


def feet_inches(x_m: float) -> str:
    """A length as feet and decimal inches: ``12' 3.125"`` (0.001 in), from metres."""
    inches = round(convert(x_m, "m", "inch"), 3)
    sign = "-" if inches < 0 else ""
    feet, rest = divmod(abs(inches), 12.0)
    rest = round(rest, 3)
    if rest >= 12.0:  # 11.9996 in rounds up to the next foot
        feet, rest = feet + 1, 0.0
    return f"{sign}{int(feet)}' {rest:.3f}\""


_FT_IN = re.compile(r"^(-?)(\d+)' (\d+\.\d+)\"$")


def parse_feet_inches(text: str) -> float:
    """Metres from a :func:`feet_inches` string (the inverse, for readers and tests)."""
    m = _FT_IN.match(text.strip())
    if m is None:
        raise InputError(f"{text!r} is not a feet-inches length like 12' 3.125\"")
    inches = 12.0 * int(m.group(2)) + float(m.group(3))
    return convert(-inches if m.group(1) else inches, "inch", "m")


def length(x_m: float, units: str, digits: int = 3) -> str:
    """A length for a title block: ``173.552 m``, or ``569' 4.715" (173.552 m)``."""
    si = f"{x_m:.{digits}f} m"
    return si if units == "SI" else f"{feet_inches(x_m)} ({si})"


def small_length(x_m: float, units: str) -> str:
    """A short length (an allowance): ``12.0 mm``, or ``0.472 in (12.0 mm)``."""
    si = f"{x_m * 1000.0:.1f} mm"
    return si if units == "SI" else f"{convert(x_m, 'm', 'inch'):.3f} in ({si})"


def station_label(x_m: float, units: str) -> str:
    """A station's label: metres with 3 decimals, or feet and inches."""
    return f"{x_m:.3f}" if units == "SI" else feet_inches(x_m)


def thickness(t_m: float, units: str) -> str:
    """Film thickness: ``20.5 um``, or ``0.807 mil (20.5 um)``."""
    si = f"{t_m * 1e6:.1f} um"
    return si if units == "SI" else f"{convert(t_m, 'm', 'thou'):.3f} mil ({si})"


def areal_density(rho: float, units: str) -> str:
    """Areal density: ``18.90 g/m2``, or ``0.0619 oz/yd2 (18.90 g/m2)`` (no caret: DXF)."""
    si = f"{rho * 1000.0:.2f} g/m2"
    return si if units == "SI" else f"{convert(rho, 'kg/m**2', 'oz/yd**2'):.4f} oz/yd2 ({si})"


def mass(m_kg: float, units: str) -> str:
    """A mass: ``914.2 kg``, or ``2015.5 lb (914.2 kg)``."""
    si = f"{m_kg:.1f} kg"
    return si if units == "SI" else f"{convert(m_kg, 'kg', 'lb'):.1f} lb ({si})"


def volume(v_m3: float, units: str) -> str:
    """A volume: ``1.2e+06 m3``, or ``42.4 MCF (1.2e+06 m3)`` (MCF = 1000 ft3)."""
    si = f"{v_m3:.6g} m3"
    return si if units == "SI" else f"{convert(v_m3, 'm**3', 'ft**3') / 1000.0:.6g} MCF ({si})"


#: Columns the cut lists add in U.S. units: (suffix of the SI column, pint unit, suffix, digits).
US_COLUMNS = {"_m": ("ft", "_ft", 5), "_kg": ("lb", "_lb", 6), "_m2": ("ft**2", "_ft2", 6),
              "_kg_m": ("lb/ft", "_lb_ft", 8)}
