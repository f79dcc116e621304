"""Benchmark: the load tables of one sweep case against the case's own solves (issue 24).

One case as ``balloon sweep`` runs it: the capped example's envelope (two caps,
tapes with a stiffness, the film table) at its float, 24 ascent altitudes and
90 gores. In the same run it times (median of ``repeat``):

- the solves: :func:`envelope.sizing.size_balloon` and
  :func:`envelope.sizing.ascent_states` (warm: the CasADi systems are built by
  an untimed first call);
- the load tables: :func:`envelope.loads.load_tables` on those states, with the
  stress model of docs/stress.md and each figure's worst value found on the
  polynomials (what ``balloon design`` tabulates);
- the worst figures alone: :func:`envelope.worst.worst_figures`, what a sweep
  row reads of the tables (the same search, without the tables' other columns).

The ratios to the solves are the figures (issue 24 asked a whole case to be at
most 2x its solves; before the stress rewrite the tables alone were 3.7x). The
states are solved afresh for each timed call (untimed), so that nothing cached on
a shape (its polynomials, its largest radius) is counted only once.

Usage::

    python -m benchmarks.loads [--repeat N] [--out benchmarks/loads_results.md]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from balloon.atomic import write_text
from envelope.build import EnvelopeBuild
from envelope.film import FilmTable
from envelope.loads import load_tables
from envelope.sizing import ascent_states, size_balloon
from envelope.worst import worst_figures

from .common import environment_line, markdown_table, time_call

N_GORES = 90
ALTITUDES = np.linspace(0.0, 37_200.0, 24)
BUILD = EnvelopeBuild(caps=((45.0, 0.0189), (25.0, 0.0189)), tape_linear_density=0.006,
                      tape_strength=1800.0, n_tapes=N_GORES, tape_stiffness=6.0e4,
                      film_table=FilmTable(((200.0, 1.2e9, 3.5e7), (240.0, 6.0e8, 2.2e7),
                                            (295.0, 2.0e8, 1.0e7))))
KW = dict(n_tendons=N_GORES, stations=101, base_fitting_radius=0.3, apex_fitting_radius=0.6)


def _solve():
    b = size_balloon(2500.0, 0.0189, float_altitude=37_200.0, build=BUILD)
    return b, ascent_states(b, ALTITUDES)


def _fresh(fn: Any, repeat: int) -> float:
    """Median seconds of ``fn(balloon, states)`` on freshly solved states (solves untimed)."""
    times = []
    for _ in range(repeat):
        b, states = _solve()
        t = time.perf_counter()
        fn(b, states)
        times.append(time.perf_counter() - t)
    return float(np.median(times))


def run(repeat: int = 5) -> dict[str, Any]:
    b, states = _solve()  # untimed: builds the CasADi systems
    load_tables(b, states, **KW)
    solves = time_call(_solve, repeat)
    tables = _fresh(lambda b, st: load_tables(b, st, **KW), repeat)
    worst = _fresh(lambda b, st: worst_figures(b, st, **KW), repeat)
    return {"solves_s": solves.median, "tables_s": tables, "worst_s": worst,
            "ratio": tables / solves.median, "worst_ratio": worst / solves.median,
            "shapes": len(states)}


def report(r: dict[str, Any]) -> str:
    rows = [["solves (size + 24 ascent shapes)", f"{1e3 * r['solves_s']:.1f}", "1.00"],
            ["load tables (stress, worst values)", f"{1e3 * r['tables_s']:.1f}",
             f"{r['ratio']:.2f}"],
            ["worst figures alone (a sweep row)", f"{1e3 * r['worst_s']:.1f}",
             f"{r['worst_ratio']:.2f}"]]
    return "\n".join([
        "# Load tables against the solves of one sweep case", "",
        environment_line(), "",
        markdown_table(["step", "median (ms)", "x solves"], rows), "",
        f"{r['shapes']} shapes, {1e3 * r['tables_s'] / r['shapes']:.2f} ms of tables per shape.",
        ""])


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--out", type=Path, default=None)
    args = p.parse_args(argv)
    r = run(args.repeat)
    text = report(r)
    print(text)
    if args.out is not None:
        write_text(args.out, text)
    return r


if __name__ == "__main__":
    main()
