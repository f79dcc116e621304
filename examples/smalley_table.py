"""Reproduce Smalley's table of fully inflated natural shapes, Sigma 0 to 1.

Smalley, "Determination of the shape of a free balloon", AFCRL-64-734 (1963):
base angle theta0 and meridian length l (units of lambda) for Sigma in steps
of 0.1. Run: ``python examples/smalley_table.py``.
"""

from __future__ import annotations

import math

from envelope.design import solve_design


def smalley_table(sigmas: list[float] | None = None) -> list[dict[str, float]]:
    """Rows of sigma, theta0 (deg), length, volume, area, height, r_max."""
    sigmas = sigmas or [round(0.1 * i, 1) for i in range(11)]
    rows = []
    for sigma in sigmas:
        d = solve_design(sigma)
        rows.append({"sigma": sigma, "theta0_deg": math.degrees(d.theta0), "length": d.length,
                     "volume": d.volume, "area": d.area, "height": d.height, "r_max": d.r_max})
    return rows


def main() -> None:
    print(f"{'Sigma':>6} {'theta0 (deg)':>13} {'length l':>10} {'volume':>10} {'area':>10}"
          f" {'height':>9} {'r_max':>8}")
    for r in smalley_table():
        print(f"{r['sigma']:6.1f} {r['theta0_deg']:13.3f} {r['length']:10.3f} {r['volume']:10.4f}"
              f" {r['area']:10.4f} {r['height']:9.4f} {r['r_max']:8.4f}")


if __name__ == "__main__":
    main()
