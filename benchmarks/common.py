"""Timing, table and environment helpers shared by the benchmarks."""

from __future__ import annotations

import datetime as _dt
import math
import os
import platform
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Timing:
    """Wall times of repeated calls, in seconds.

    Attributes
    ----------
    times : tuple of float
        One entry per call.
    result : object
        What the last call returned.
    """

    times: tuple[float, ...]
    result: Any = None

    @property
    def median(self) -> float:
        return statistics.median(self.times)

    @property
    def min(self) -> float:
        return min(self.times)

    @property
    def median_ms(self) -> float:
        return 1e3 * self.median


def time_call(fn: Callable[[], Any], repeat: int = 1) -> Timing:
    """Call ``fn`` ``repeat`` times, timing each call with ``time.perf_counter``.

    Parameters
    ----------
    fn : callable
        Called with no arguments.
    repeat : int
        Number of calls (at least 1).

    Returns
    -------
    Timing
    """
    times = []
    result = None
    for _ in range(max(1, int(repeat))):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return Timing(tuple(times), result)


def median(values: Sequence[float]) -> float:
    """Median of the finite values (NaN if there are none)."""
    finite = [v for v in values if math.isfinite(v)]
    return statistics.median(finite) if finite else math.nan


def ratio(baseline: float, ours: float) -> float:
    """``baseline / ours``, NaN when either is missing or ours is 0."""
    if not (math.isfinite(baseline) and math.isfinite(ours)) or ours == 0.0:
        return math.nan
    return baseline / ours


def fmt(value: Any, digits: int = 3) -> str:
    """Format a table cell: floats to ``digits`` significant figures, NaN as '-'."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if not math.isfinite(value):
            return "-"
        if value != 0.0 and (abs(value) < 1e-3 or abs(value) >= 1e7):
            return f"{value:.{max(digits - 1, 0)}e}"
        if abs(value) >= 10**digits:
            return f"{value:.0f}"
        return f"{value:.{digits}g}"
    return str(value)


def markdown_table(headers: Sequence[str], rows: Sequence[Sequence[Any]],
                   digits: int = 3) -> str:
    """A Markdown table with the columns right-aligned.

    Parameters
    ----------
    headers : sequence of str
    rows : sequence of sequences
        Cells, formatted by :func:`fmt`.
    digits : int
        Significant figures of float cells.

    Returns
    -------
    str
    """
    cells = [[fmt(c, digits) for c in row] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]
    lines = ["| " + " | ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True)) + " |",
             "|" + "|".join("-" * (w + 1) + ":" for w in widths) + "|"]
    lines += ["| " + " | ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) + " |"
              for r in cells]
    return "\n".join(lines)


def load_average() -> tuple[float, float, float] | None:
    """The 1, 5 and 15 minute load averages, or None where unavailable."""
    try:
        return os.getloadavg()
    except (AttributeError, OSError):
        return None


def environment() -> dict[str, Any]:
    """Versions, CPU count, load and date of this run."""
    import casadi
    import numpy
    import scipy

    return {
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "casadi": casadi.__version__,
        "cpus": os.cpu_count(),
        "machine": platform.machine(),
        "load": load_average(),
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
    }


def environment_line(env: dict[str, Any] | None = None) -> str:
    """One line describing the environment, for the top of a report."""
    env = env or environment()
    load = env.get("load")
    load_txt = "n/a" if load is None else " ".join(f"{x:.2f}" for x in load)
    return (f"python {env['python']}, numpy {env['numpy']}, scipy {env['scipy']}, "
            f"casadi {env['casadi']}, {env['cpus']} CPUs ({env['machine']}), "
            f"load {load_txt}, {env['date']}")
