"""Reproduce the Sigma = 0.4 ascent table (Baginski, Williams and Collier, 1998).

Partially inflated shapes of the Sigma = 0.4 balloon at volume ratios
tau = V_design / V from 1.0 to 1.5: base angle theta0 and the height a of the
base above the zero-pressure level. Run: ``python examples/ascent_table.py``.
"""

from __future__ import annotations

import math

from envelope.ascent import solve_ascent_series
from envelope.design import solve_design


def ascent_table(sigma: float = 0.4, taus: list[float] | None = None) -> list[dict[str, float]]:
    """Rows of tau, theta0 (deg), a, volume and height, solved as one sweep."""
    taus = taus or [1.0, 1.1, 1.2, 1.3, 1.4, 1.5]
    design = solve_design(sigma)
    return [{"tau": s.tau, "theta0_deg": math.degrees(s.theta0), "a": s.a, "volume": s.volume,
             "height": s.height} for s in solve_ascent_series(design, taus)]


def main() -> None:
    print(f"Sigma = 0.4, meridian length l = {solve_design(0.4).length:.4f}")
    print(f"{'tau':>5} {'theta0 (deg)':>13} {'a':>8} {'volume':>9} {'height':>8}")
    for r in ascent_table():
        print(f"{r['tau']:5.2f} {r['theta0_deg']:13.3f} {r['a']:8.3f} {r['volume']:9.4f}"
              f" {r['height']:8.4f}")


if __name__ == "__main__":
    main()
