"""An independent U.S. Standard Atmosphere 1976 (0-86 km) for the planning tests.

Written from the standard's defining constants and layer table (NOAA-S/T
76-1562, Part 1): geopotential layers with linear molecular-scale temperature,
hydrostatic pressure, ideal-gas density. Below 80 km the molecular-scale and
kinetic temperatures are equal. Shares no code with ``fluids`` or the
toolkit; tests/envelope/test_planning.py checks it against the printed table.
"""

from __future__ import annotations

import math

R_STAR = 8.31432  # J/(mol K), the standard's gas constant
M0 = 28.9644e-3  # kg/mol, sea-level molar mass of air
G0 = 9.80665  # m/s^2
R0 = 6356766.0  # m, effective Earth radius for geopotential altitude
#: Layer bases (geopotential m) and molecular-scale temperature gradients (K/m).
HB = (0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0)
LB = (-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002)


def _step(t: float, p: float, lb: float, dh: float) -> tuple[float, float]:
    """Temperature and pressure ``dh`` above a point (t, p) of a layer of gradient lb."""
    if lb == 0.0:
        return t, p * math.exp(-G0 * M0 * dh / (R_STAR * t))
    t1 = t + lb * dh
    return t1, p * (t / t1) ** (G0 * M0 / (R_STAR * lb))


def _bases() -> list[tuple[float, float, float, float]]:
    t, p, out = 288.15, 101325.0, []
    for i, lb in enumerate(LB):
        out.append((HB[i], lb, t, p))
        t, p = _step(t, p, lb, HB[i + 1] - HB[i])
    return out


BASES = _bases()


def state(z: float) -> tuple[float, float, float]:
    """(temperature K, pressure Pa, density kg/m^3) at geometric altitude ``z`` m."""
    h = R0 * z / (R0 + z)
    hb, lb, tb, pb = [b for b in BASES if b[0] <= h][-1]
    t, p = _step(tb, pb, lb, h - hb)
    return t, p, p * M0 / (R_STAR * t)


def density(z: float) -> float:
    return state(z)[2]


def buoyancy(z: float, molar_mass_gas: float, superheat: float = 0.0) -> float:
    """Specific buoyancy g*(rho_air - rho_gas), gas at ambient pressure and T + superheat."""
    t, _, rho = state(z)
    return G0 * rho * (1.0 - molar_mass_gas / M0 * t / (t + superheat))
