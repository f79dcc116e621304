"""Flight-planning products of a job: ``performance.csv``, ``performance.png``, ``ascent.png``.

CSV as in :mod:`export.tables`: a header with the units in the column names,
one row per load, ``\\n`` line ends, byte-for-byte deterministic; numbers
with 10 significant digits (the specific buoyancy spans four decades).
Figures are drawn headless and returned as PNG bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from envelope.planning import FreeLift, PerformanceChart
from envelope.sizing import AscentState
from export.tables import csv_text

if TYPE_CHECKING:
    from export.plots import Formats

#: Columns of ``performance.csv``: what a flight planner reads off the chart.
PERFORMANCE_COLUMNS = ("payload_kg", "float_altitude_m", "total_mass_kg", "gross_lift_N",
                       "specific_buoyancy_N_m3", "float_pressure_Pa", "float_gas_mass_kg",
                       "launch_gas_mass_kg", "design")


def performance_csv(chart: PerformanceChart) -> str:
    """The performance chart as CSV, one row per suspended load (``design`` = 1 on the design)."""
    cols = (chart.payload, chart.altitude, chart.total_mass, chart.gross_lift,
            chart.specific_buoyancy, chart.air_pressure, chart.gas_mass, chart.launch_gas_mass)
    design = chart.design_index
    rows = [[f"{float(c[i]):.10g}" for c in cols] + ["1" if i == design else "0"]
            for i in range(chart.payload.size)]
    return csv_text(PERFORMANCE_COLUMNS, rows)


def performance_png(chart: PerformanceChart, title: str = "", fmt: Formats = "png") -> Any:
    """Float altitude against suspended load (log scale), the design point marked.

    ``fmt="svg"`` gives the same figure as SVG (for ``report.html``); a tuple of
    formats, one bytes per format from the one figure (:func:`export.plots._png`).
    """
    from matplotlib.figure import Figure  # matplotlib: only for the figures

    from export.plots import _margins, _plain_log_ticks, _png
    fig = Figure(figsize=(7.2, 4.8))
    ax = fig.add_subplot()
    ax.semilogx(chart.payload, chart.altitude / 1000.0, color="#0033cc", lw=1.4, marker=".",
                label=f"b(h) V = (m + m_envelope) g, V = {chart.volume:,.0f} m^3")
    i = chart.design_index
    ax.plot(chart.payload[i], chart.altitude[i] / 1000.0, "o", ms=8, mfc="none",
            color="#d00000", mew=1.6,
            label=f"design: {chart.payload[i]:g} kg at {chart.altitude[i] / 1000:.2f} km")
    ax.axhline(chart.launch_altitude / 1000.0, color="0.5", lw=0.6, ls=":",
               label="launch site")
    _plain_log_ticks(ax.xaxis)
    ax.set_xlabel("suspended load m (kg)")
    ax.set_ylabel("float altitude (km)")
    name = f": {title}" if title else ""
    ceiling = (f"; stops at the model's ceiling, {chart.ceiling / 1000:g} km"
               if chart.ceiling is not None else "")
    ax.set_title(f"Performance chart{name} (envelope {chart.envelope_mass:,.1f} kg, "
                 f"{chart.gas}{ceiling})", parse_math=False)  # the name is plain text
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    _margins(fig, 0.85, 0.2, 0.6, 0.4)
    return _png(fig, fmt)


def ascent_png(states: Sequence[AscentState], lift: FreeLift, fmt: Formats = "png") -> Any:
    """Gas volume against altitude, the full and float altitudes marked (PNG or SVG)."""
    from matplotlib.figure import Figure

    from export.plots import _margins, _plain_log_ticks, _png
    fig = Figure(figsize=(7.2, 4.4))
    ax = fig.add_subplot()
    h = np.array([s.altitude for s in states])
    v_design = states[-1].balloon.volume
    ratio = np.array([s.volume / v_design for s in states])
    if h[0] < lift.full_altitude < h[-1]:
        # The gas fills the design volume exactly at h_full: a corner of the curve.
        k = int(np.searchsorted(h, lift.full_altitude))
        h, ratio = np.insert(h, k, lift.full_altitude), np.insert(ratio, k, 1.0)
    h = h / 1000.0
    ax.plot(ratio, h, color="#0033cc", marker=".", label="gas volume / design volume = 1/tau")
    ax.axhline(lift.full_altitude / 1000.0, color="#d00000", lw=1.0, ls="--",
               label=f"full at {lift.full_altitude / 1000:.2f} km (free lift {lift.free_lift:g})")
    ax.axhline(h[-1], color="0.3", lw=0.8, ls=":", label=f"float {h[-1]:.2f} km")
    ax.set_xscale("log")
    _plain_log_ticks(ax.xaxis)
    ax.set_xlabel("V / V_design")
    ax.set_ylabel("altitude (km)")
    ax.set_title("Ascent: the gas bubble fills the design volume at the full altitude")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7, loc="upper left")
    _margins(fig, 0.85, 0.2, 0.6, 0.4)
    return _png(fig, fmt)


__all__ = ["PERFORMANCE_COLUMNS", "ascent_png", "performance_csv", "performance_png"]
