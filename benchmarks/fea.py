"""Benchmark: the FE check at several mesh densities and stiffnesses (docs/fea.md's studies).

For ``examples/capped.toml``'s balloon and the same balloon without caps and
tapes, at each density ``ACROSSxALONG`` (``ACROSSxALONG:G`` with the rows graded
near the fittings, ``--grading G``) and each stiffness factor (film modulus and
tape stiffness both scaled: the film's share phi is unchanged) it runs ccx once
and prints ccx's wall time (the machine may be busy), the worst relative
differences over the middle 80% of the meridian, the support's reaction, the
figures at mid-meridian and the largest stresses; ``--stations`` prints every
station. The defaults are the deck's: the film table's modulus at the float air
temperature and ``tapes.stiffness``. Needs ``ccx`` on PATH.

Usage::

    python -m benchmarks.fea [--density 2x16 4x24 4x48 6x32:3] [--stiffer 1 5] [--stations]
"""

from __future__ import annotations

import argparse
import shutil
import sys

import numpy as np

from balloon.fea import FeaComparison, fea_check, float_film_modulus
from balloon.mission import load_mission
from balloon.pipeline import cut_mission_gores, size_mission
from envelope.errors import ConvergenceError
from tests.helpers import EXAMPLES


def _cases():
    m = load_mission(EXAMPLES / "capped.toml")
    yield "capped", m
    yield "tapeless", m.model_copy(update={"caps": (), "tapes": None})


def _density(text: str) -> tuple[int, int, float | None]:
    mesh, _, grading = text.partition(":")
    across, along = (int(x) for x in mesh.split("x"))
    return across, along, float(grading) if grading else None


def _summary(c: FeaComparison, s_mid: float) -> str:
    i = int(np.argmin(np.abs(c.s - s_mid)))
    peaks = c.peaks()
    return (f"  at s = {c.s[i]:.1f} m: tape {c.tape_force_fe[i]:.1f} / {c.tape_force_model[i]:.1f}"
            f" N, film meridional {c.film_meridional_fe[i] / 1e6:.3f} / "
            f"{c.film_meridional_model[i] / 1e6:.3f} MPa, hoop {c.film_hoop_fe[i] / 1e6:.3f} / "
            f"{c.film_hoop_model[i] / 1e6:.3f} MPa, bulge {1e3 * c.lobe_bulge_fe[i]:.1f} mm, "
            f"seams {1e3 * c.seam_radial_fe[i]:.0f} mm radially (FE / model)\n"
            f"  largest, middle 80%: tape {peaks['tape_force'][0]:.1f} / "
            f"{peaks['tape_force'][1]:.1f} N, film principal {peaks['film_stress'][0] / 1e6:.3f}"
            f" / {peaks['film_stress'][1] / 1e6:.3f} MPa")


def _stations(c: FeaComparison) -> None:
    for i in range(c.s.size):
        mid = "mid" if c.middle[i] else "   "
        print(f"  s {c.s[i]:7.2f} {mid}  F {c.tape_force_fe[i]:8.2f} {c.tape_force_model[i]:8.2f}"
              f"  sm {c.film_meridional_fe[i] / 1e6:7.3f} {c.film_meridional_model[i] / 1e6:7.3f}"
              f"  sh {c.film_hoop_fe[i] / 1e6:7.3f} {c.film_hoop_model[i] / 1e6:7.3f} MPa"
              f"  strain tape {c.tape_strain_fe[i]:.5f} film {c.film_strain_fe[i]:.5f}"
              f" model {c.strain_model[i]:.5f}  bulge {1e3 * c.lobe_bulge_fe[i]:6.1f} mm")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--density", nargs="+", default=["2x16", "4x24"])
    p.add_argument("--stiffer", nargs="+", type=float, default=[1.0],
                   help="factors on the film modulus and the tape stiffness")
    p.add_argument("--case", choices=("capped", "tapeless"), nargs="+",
                   default=["capped", "tapeless"])
    p.add_argument("--timeout", type=float, default=3600.0)
    p.add_argument("--stations", action="store_true")
    args = p.parse_args(argv)
    if shutil.which("ccx") is None:
        print("ccx (CalculiX) is not on PATH: nothing to run", file=sys.stderr)
        return 1
    for name, mission in _cases():
        if name not in args.case:
            continue
        b = size_mission(mission)
        g = cut_mission_gores(mission, b)
        e_film = float_film_modulus(b)
        for k in args.stiffer:
            ea = None if mission.tapes is None else k * mission.tapes.stiffness
            for d in args.density:
                across, along, grading = _density(d)
                label = f"{name} {d} x{k:g} (E = {k * e_film:.3g} Pa, EA = {ea} N)"
                try:
                    out = fea_check(b, g, film_modulus=k * e_film, tape_stiffness=ea,
                                    across=across, along=along, grading=grading,
                                    timeout=args.timeout)
                except ConvergenceError as exc:
                    print(f"{label}: did not converge: {str(exc)[:160]}")
                    continue
                c = out.comparison
                assert c is not None
                print(f"{label}: {out.message}; reaction {100 * c.reaction:.2f}% of L/N")
                print(_summary(c, 0.52 * b.meridian_length))
                if args.stations:
                    _stations(c)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
