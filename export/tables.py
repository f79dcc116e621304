"""Load tables as CSV, JSON and Markdown: text first, then atomic writes.

What they hold: docs/outputs.md#load-tables.

CSV (one file per shape): a header row with the units in the column names,
then one row per station, comma separated, ``\\n`` line ends, every value
with 6 decimals (1 um, 1 uN, 1 uPa, 1e-6 degree), ``-0.000000`` written as
``0.000000``; byte-for-byte deterministic. Columns: ``station`` (1-based),
``s_m, r_m, z_m, theta_deg, Q_N_per_rad, tendon_load_N, pressure_Pa,
gore_width_m``; with an envelope build (docs/model.md#caps-and-tapes,
docs/stress.md) also ``tape_load_N`` (the tape's own share, with tapes),
``film_thickness_m``, ``film_stress_meridional_Pa``, ``film_stress_hoop_Pa``,
``film_temperature_K`` (with a film table), ``tape_safety_factor`` (with a
tape strength) and ``film_safety_factor`` (with a film table); the thickness,
of order 1e-5 m, with 10 decimals (0.1 nm). A value that is not defined there
(the film stresses where r is below the fitting radius) is an empty field,
never NaN.

JSON (all shapes of one balloon)::

    {"format": "balloon-load-tables", "version": 1,
     "design": {"summary": {...}, "columns": {"s_m": [...], ...}},
     "ascent": [{"summary": {...}, "columns": {...}}, ...]}

``summary`` holds :meth:`envelope.loads.LoadTable.summary` (keys with units,
in a fixed order), ``columns`` the CSV columns without ``station``
(undefined values are ``null``). Floats
are plain JSON numbers at full precision (Python's shortest round-trip
form); NaN, infinities and a missing altitude are ``null``.

Markdown: a summary table per shape and a compact ascent table (one row per
altitude), for people.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from envelope.errors import InputError
from envelope.loads import BUILD_FIELDS, COLUMN_FIELDS, LoadTable
from envelope.scales import no_negative_zero
from envelope.sizing import AscentState
from export.text import csv_cell, markdown_text

#: CSV/JSON column name (with unit) of each LoadTable column, in table order.
COLUMN_NAMES = dict(zip(COLUMN_FIELDS, ("s_m", "r_m", "z_m", "theta_deg", "Q_N_per_rad",
                                        "tendon_load_N", "pressure_Pa", "gore_width_m"),
                        strict=True))

#: Column names of the envelope-as-built columns (present with a build only).
BUILD_COLUMN_NAMES = dict(zip(BUILD_FIELDS, (
    "tape_load_N", "film_thickness_m", "film_stress_meridional_Pa", "film_stress_hoop_Pa",
    "film_temperature_K", "tape_safety_factor", "film_safety_factor"), strict=True))

#: Columns of the ascent CSV, from :meth:`envelope.sizing.AscentState.summary`.
ASCENT_COLUMNS = ("altitude_m", "tau", "theta0_deg", "zero_pressure_level_m", "height_m",
                  "diameter_m", "cross_section_m2", "volume_m3", "apex_pressure_Pa")

DECIMALS = 6

#: Markdown summary rows: (summary key, label, unit).
_MD_ROWS = (
    ("altitude_m", "Altitude", "m"), ("tau", "Volume ratio tau", ""),
    ("theta0_deg", "Base angle theta0", "deg"), ("a", "Base above zero-pressure level a", ""),
    ("zero_pressure_level_m", "Zero-pressure level above base", "m"),
    ("length_m", "Meridian length l", "m"), ("height_m", "Height", "m"),
    ("diameter_m", "Diameter", "m"), ("cross_section_m2", "Largest cross-section", "m^2"),
    ("volume_m3", "Volume", "m^3"), ("area_m2", "Surface area", "m^2"),
    ("gross_lift_N", "Gross lift", "N"), ("apex_pressure_Pa", "Apex pressure", "Pa"),
    ("n_tendons", "Tendons", ""), ("tendon_load_base_N", "Tendon load at base", "N"),
    ("tendon_load_apex_N", "Tendon load at apex", "N"),
    ("tendon_load_max_N", "Max tendon load", "N"),
    ("s_at_max_tendon_load_m", "Max tendon load at arc length s", "m"),
    ("z_at_max_tendon_load_m", "Max tendon load at height z", "m"),
    ("apex_tension_total_N", "Apex tension, all tendons", "N"),
    ("base_vertical_force_N", "Vertical tendon force at base", "N"),
    ("payload_weight_N", "Payload weight", "N"),
)

#: Markdown summary rows of the envelope as built, shown when the table has them.
_MD_BUILD_ROWS = (
    ("envelope_weight_N", "Envelope weight (film, caps, tapes)", "N"),
    ("tape_strength_N", "Tape strength", "N"),
    ("max_tape_load_N", "Largest tape load", "N"),
    ("s_at_max_tape_load_m", "Largest tape load at s", "m"),
    ("min_tape_safety_factor", "Smallest tape safety factor", ""),
    ("s_at_min_tape_safety_factor_m", "Smallest tape safety factor at s", "m"),
    ("film_temperature_K", "Film temperature", "K"),
    ("film_modulus_Pa", "Film modulus at that temperature", "Pa"),
    ("film_strength_Pa", "Film strength at that temperature", "Pa"),
    ("max_film_stress_meridional_Pa", "Largest film meridional stress", "Pa"),
    ("s_at_max_film_stress_meridional_m", "Largest film meridional stress at s", "m"),
    ("max_film_stress_hoop_Pa", "Largest film hoop stress", "Pa"),
    ("s_at_max_film_stress_hoop_m", "Largest film hoop stress at s", "m"),
    ("min_film_safety_factor", "Smallest film safety factor", ""),
    ("s_at_min_film_safety_factor_m", "Smallest film safety factor at s", "m"),
)


def _check_table(table: object, what: str = "table") -> LoadTable:
    if not isinstance(table, LoadTable):
        raise InputError(f"{what} is not a LoadTable (got {type(table).__name__})")
    return table


#: Decimals of the columns that need more than DECIMALS.
_COLUMN_DECIMALS = {"film_thickness": 10}


def _fixed(x: float | None, decimals: int = DECIMALS) -> str:
    if x is None or not math.isfinite(x):
        return ""  # undefined there (film stress inside a fitting): an empty field
    text = f"{x:.{decimals}f}"
    return text[1:] if text.startswith("-") and not text.strip("-0.") else text


def csv_text(header: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    """CSV text: the header, then the rows, ``\\n`` line ends (the one CSV writer of the
    package)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([csv_cell(h) for h in header])
    writer.writerows([csv_cell(c) for c in row] for row in rows)
    return out.getvalue()


def load_table_csv(table: LoadTable) -> str:
    """Serialise one load table to CSV text (see the module docstring).

    Parameters
    ----------
    table : LoadTable

    Returns
    -------
    str
        Header row plus ``table.n_stations`` rows.

    Raises
    ------
    InputError
        If ``table`` is not a :class:`LoadTable`.
    """
    header, rows = load_table_cells(table)
    return csv_text(header, rows)


def _fixed_column(values: np.ndarray, decimals: int) -> list[str]:
    """:func:`_fixed` of every value of a column: one format call per value, the
    non-finite values and the few that could read ``-0.000`` checked apart."""
    x = np.asarray(values, dtype=np.float64)
    out = list(map(f"{{:.{decimals}f}}".format, x.tolist()))
    with np.errstate(invalid="ignore"):
        odd = ~np.isfinite(x) | (np.signbit(x) & (x > -(10.0 ** -decimals)))
    for i in np.flatnonzero(odd).tolist():
        out[i] = _fixed(float(x[i]), decimals)
    return out


def load_table_cells(table: LoadTable) -> tuple[list[str], list[list[str]]]:
    """The CSV header and rows of one load table, as text (:func:`load_table_csv`'s cells;
    ``report.html`` shows the same numbers)."""
    t = _check_table(table)
    cols = [_fixed_column(getattr(t, f), _COLUMN_DECIMALS.get(f, DECIMALS))
            for f in t.column_fields]
    stations = [str(i + 1) for i in range(t.n_stations)]
    rows = [list(r) for r in zip(stations, *cols, strict=True)]
    return ["station", *(_name(f) for f in t.column_fields)], rows


def _name(field: str) -> str:
    return COLUMN_NAMES.get(field) or BUILD_COLUMN_NAMES[field]


def ascent_table_csv(states: Sequence[AscentState]) -> str:
    """The ascent by altitude as CSV text: one row per state, :data:`ASCENT_COLUMNS`.

    Parameters
    ----------
    states : sequence of AscentState
        From :func:`envelope.sizing.ascent_states`, in the order given.

    Raises
    ------
    InputError
        If an item is not an :class:`AscentState`.
    """
    rows = []
    for i, st in enumerate(states):
        if not isinstance(st, AscentState):
            raise InputError(f"states[{i}] is not an AscentState (got {type(st).__name__})")
        summary = st.summary()
        rows.append([_fixed(summary[k]) for k in ASCENT_COLUMNS])
    return csv_text(ASCENT_COLUMNS, rows)


def _plain(v: Any) -> Any:
    if v is None or isinstance(v, (bool, int, str)):
        return v
    x = float(v)
    return no_negative_zero(x) if math.isfinite(x) else None


def _table_object(t: LoadTable) -> dict[str, Any]:
    return {
        "summary": {k: _plain(v) for k, v in t.summary().items()},
        "columns": {_name(f): [_plain(x) for x in getattr(t, f).tolist()]
                    for f in t.column_fields},
    }


def load_tables_json(design_table: LoadTable, ascent_tables: Sequence[LoadTable] = ()) -> str:
    """Serialise the design table and the ascent tables to one JSON document.

    Parameters
    ----------
    design_table : LoadTable
        The design (float) shape.
    ascent_tables : sequence of LoadTable
        The ascent shapes, in the order given (may be empty).

    Returns
    -------
    str
        Indented JSON ending in a newline, keys in a fixed order, no NaN.
    """
    doc = {
        "format": "balloon-load-tables",
        "version": 1,
        "design": _table_object(_check_table(design_table, "design_table")),
        "ascent": [_table_object(_check_table(t, f"ascent_tables[{i}]"))
                   for i, t in enumerate(ascent_tables)],
    }
    return json.dumps(doc, indent=2, allow_nan=False) + "\n"


def _md_number(v: Any) -> str:
    """A number for people: 5 significant figures, whole numbers for large values."""
    if v is None:
        return "-"
    if isinstance(v, int):
        return str(v)
    x = float(v)
    if not math.isfinite(x):
        return "-"
    if x == 0.0:
        return "0"
    if abs(x) < 1e-3:
        return f"{x:.3e}"
    digits = math.floor(math.log10(abs(x))) + 1
    text = f"{x:.{min(max(0, 5 - digits), 6)}f}"
    return "0" if not text.strip("-0.") else text


def _md_table(header: Sequence[str], rows: list[list[str]], align: str = "") -> list[str]:
    """Rows of a pipe table; ``align`` has one ``l`` or ``r`` per column (default: l, r, r...)."""
    align = align or "l" + "r" * (len(header) - 1)
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---:" if c == "r" else "---" for c in align) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def _heading(t: LoadTable) -> str:
    if t.altitude is None:
        return "Design shape (float)"
    kind = "design shape, float" if t.is_design else f"tau = {_md_number(t.tau)}"
    return f"Altitude {_md_number(t.altitude)} m ({kind})"


def load_tables_markdown(design_table: LoadTable, ascent_tables: Sequence[LoadTable] = (),
                         *, title: str = "Load tables") -> str:
    """A Markdown report: the ascent at a glance, then a summary table per shape.

    Parameters
    ----------
    design_table : LoadTable
        The design (float) shape.
    ascent_tables : sequence of LoadTable
        The ascent shapes; the compact ascent table is left out when empty.
    title : str
        Top-level heading.

    Returns
    -------
    str
    """
    design = _check_table(design_table, "design_table")
    ascent = [_check_table(t, f"ascent_tables[{i}]") for i, t in enumerate(ascent_tables)]
    s = design.summary()
    lines = [f"# {markdown_text(title)}", "",
             f"Sigma = {_md_number(s['sigma'])}, payload weight {_md_number(s['payload_weight_N'])}"
             f" N, lambda = {_md_number(s['length_scale_m'])} m, b_d = "
             f"{_md_number(s['specific_buoyancy_N_m3'])} N/m^3, {design.n_tendons} tendons "
             "(one per gore seam). Tendon load = 2*pi*Q/N; pressure = tau*b_d*(z - z0), "
             "negative below the zero-pressure level.", ""]
    if ascent:
        header = ("Altitude (m)", "tau", "theta0 (deg)", "Zero-pressure level (m)",
                  "Height (m)", "Diameter (m)", "Cross-section (m^2)", "Apex pressure (Pa)",
                  "Max tendon load (N)", "at s (m)", "at z (m)")
        keys = ("altitude_m", "tau", "theta0_deg", "zero_pressure_level_m", "height_m",
                "diameter_m", "cross_section_m2", "apex_pressure_Pa", "tendon_load_max_N",
                "s_at_max_tendon_load_m", "z_at_max_tendon_load_m")
        extra = [(k, h) for k, h in (("min_tape_safety_factor", "Min tape safety factor"),
                                     ("film_temperature_K", "Film temperature (K)"),
                                     ("max_film_stress_meridional_Pa",
                                      "Max film meridional stress (Pa)"),
                                     ("max_film_stress_hoop_Pa", "Max film hoop stress (Pa)"),
                                     ("min_film_safety_factor", "Min film safety factor"))
                 if k in s]
        rows = [[_md_number(ts[k]) for k in (*keys, *(k for k, _ in extra))]
                for ts in (t.summary() for t in ascent)]
        lines += ["## Ascent", "", *_md_table((*header, *(h for _, h in extra)), rows), ""]
    for t in (design, *ascent):
        ts = t.summary()
        rows = [[label, _md_number(ts[k]), unit] for k, label, unit in _MD_ROWS]
        rows += [[label, _md_number(ts[k]), unit] for k, label, unit in _MD_BUILD_ROWS
                 if k in ts]
        lines += [f"## {_heading(t)}", "",
                  *_md_table(("Quantity", "Value", "Unit"), rows, "lrl"), ""]
    return "\n".join(lines)


__all__ = ["ASCENT_COLUMNS", "BUILD_COLUMN_NAMES", "COLUMN_NAMES", "ascent_table_csv",
           "load_table_cells", "load_table_csv", "load_tables_json", "load_tables_markdown",]
