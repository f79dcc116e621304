"""Load tables of the envelope as built in CSV, JSON and Markdown: blank, never NaN."""

from __future__ import annotations

import csv
import io
import json
import math
from decimal import Decimal

import numpy as np

from export.tables import (
    BUILD_COLUMN_NAMES,
    COLUMN_NAMES,
    load_table_csv,
    load_tables_json,
    load_tables_markdown,
)
from tests.shapes import capped

HALF_ULP = 5e-7 * (1 + 1e-9)


def _no_nan(token: str) -> float:
    raise AssertionError(f"JSON holds {token}")


def test_csv_has_the_build_columns_and_blanks_where_undefined():
    _, _, design, tables = capped()
    for t in (design, *tables):
        text = load_table_csv(t)
        assert "nan" not in text.lower() and "inf" not in text.lower()
        rows = list(csv.reader(io.StringIO(text)))
        assert rows[0] == ["station", *COLUMN_NAMES.values(), *BUILD_COLUMN_NAMES.values()]
        for name, field in (("film_stress_meridional_Pa", "film_stress_meridional"),
                            ("film_stress_hoop_Pa", "film_stress_hoop"),
                            ("film_safety_factor", "film_safety_factor"),
                            ("film_temperature_K", "film_temperature"),
                            ("tape_load_N", "tape_load"),
                            ("tape_safety_factor", "tape_safety_factor"),
                            ("film_thickness_m", "film_thickness")):
            j = rows[0].index(name)
            values = getattr(t, field)
            for row, v in zip(rows[1:], values, strict=True):
                if math.isnan(v):
                    assert row[j] == ""
                else:
                    ulp = 5e-11 if name == "film_thickness_m" else HALF_ULP
                    # In exact decimals: parsing a 9-digit number back to a float
                    # alone costs up to 1.5e-8, a twentieth of the half unit.
                    assert abs(Decimal(row[j]) - Decimal(float(v))) <= Decimal(ulp) * (
                        1 + Decimal("1e-9")), (name, row[j], v)


def test_json_nulls_where_undefined_and_reloads_exactly():
    _, _, design, tables = capped()
    doc = json.loads(load_tables_json(design, tables), parse_constant=_no_nan)
    for obj, t in zip((doc["design"], *doc["ascent"]), (design, *tables), strict=True):
        for name in ("film_stress_meridional", "film_stress_hoop", "film_safety_factor"):
            stress = obj["columns"][f"{name}_Pa" if "stress" in name else name]
            expect = [None if math.isnan(v) else v for v in getattr(t, name).tolist()]
            assert stress == expect
            assert None in stress and stress.count(None) < len(stress)
        s = obj["summary"]
        assert s["max_film_stress_meridional_Pa"] == t.max_film_stress_meridional
        assert s["max_film_stress_hoop_Pa"] == t.max_film_stress_hoop
        assert s["min_film_safety_factor"] == t.min_film_safety_factor
        assert s["min_tape_safety_factor"] == t.min_tape_safety_factor
        assert np.isfinite(s["envelope_weight_N"])


def test_markdown_states_the_critical_figures():
    _, _, design, tables = capped()
    text = load_tables_markdown(design, tables)
    assert "Smallest tape safety factor" in text and "Largest film hoop stress" in text
    assert "Smallest film safety factor" in text and "Film temperature" in text
    assert "Min tape safety factor" in text  # a column of the ascent table
    assert "nan" not in text.lower()
